#pragma once
/// @file dynamic_relaxation.hpp
/// Adaptive dynamic relaxation (ADR, Kilic & Madenci 2010, Theor. Appl. Fract. Mech. 53:194):
/// the quasi-static path of `pdsolve --integrator adr` (docs/solver.md §5). The options and
/// what one relaxation did; the iteration itself is Simulation::relax, the load steps
/// UniaxialTest::run_relaxation.
#include <cstdint>

namespace pd {

/// Options of the quasi-static path. Stored in a run's options (and so in its checkpoints).
struct RelaxationOptions {
  /// Platen approach per load step, as strain [-]. At each step the sample is relaxed to
  /// equilibrium, bonds past s_c break, and it is relaxed again until none breaks.
  double strain_increment = 5e-5;
  /// Converged when the out-of-balance force ‖Σ (f_int + f_ext) V‖₂ is at most this fraction of
  /// the internal one ‖Σ f_int V‖₂ (both over the free points) [-].
  double tolerance = 1e-4;
  /// Iterations per relaxation at most; a relaxation that reaches it ends unconverged (counted
  /// in RelaxationResult and the run's summary) and the load step goes on.
  std::uint64_t max_iterations = 5000;
  /// Relax–break cycles per load step at most (an unstable crack may need many).
  std::uint32_t max_break_cycles = 100;
  /// Fictitious density λ_i = k_i / (2 safety²) with the unit fictitious step (k_i: the point's
  /// bond and external stiffness density of the stable step, DESIGN §3.5): the explicit
  /// stability bound of Kilic & Madenci's eq. (λ_ii ≥ ¼ Δt² Σ_j |K_ij|), with the same safety
  /// margin as the explicit step. In (0, 1].
  double safety_factor = 0.7;
  /// Also break bonds past s_c inside the relaxation iterations (Kilic & Madenci's own
  /// scheme: the fictitious dynamics then carries a crack on as explicit dynamics does) rather
  /// than only between relaxations. docs/solver.md §5 compares the two.
  bool break_in_iterations = false;
};

/// What one relaxation did.
struct RelaxationResult {
  std::uint64_t iterations = 0;  ///< ADR iterations (one force evaluation each)
  bool converged = false;        ///< residual below the tolerance
  double residual = 0;           ///< final ‖residual‖ / ‖internal force‖ [-]
};

/// Totals of a quasi-static run (UniaxialTest::run_relaxation).
struct RelaxationTotals {
  std::uint64_t load_steps = 0;    ///< load steps done
  std::uint64_t relaxations = 0;   ///< relaxations (≥ 1 per load step, 1 more per break cycle)
  std::uint64_t unconverged = 0;   ///< relaxations that hit max_iterations
  std::uint64_t break_cycles = 0;  ///< relax–break cycles that broke bonds
  std::uint64_t capped_steps = 0;  ///< load steps that hit max_break_cycles
};

}  // namespace pd
