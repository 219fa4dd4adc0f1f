#pragma once
/// @file loading.hpp
/// Uniaxial compression run: steps, measurements and stopping rules (DESIGN.md §3.5, §3.6).
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>

#include "pd/extensometer.hpp"
#include "pd/platens.hpp"
#include "pd/simulation.hpp"

namespace pd {

/// One row of the history (DESIGN §2 /history).
struct Measurement {
  std::uint64_t step = 0;
  double time = 0;            ///< [s]
  double strain = 0;          ///< platen approach / H₀ [-]
  /// Extensometer strain over the middle half (extensometer.hpp), compression > 0 [-];
  /// NaN without an extensometer (UniaxialTest::set_extensometer)
  double strain_extensometer = std::numeric_limits<double>::quiet_NaN();
  double stress = 0;          ///< mean platen reaction / (π D²/4), compression > 0 [Pa]
  double top_force = 0;       ///< [N]
  double bottom_force = 0;    ///< [N]
  double kinetic_energy = 0;  ///< [J]
  double elastic_energy = 0;  ///< [J] (NaN when not computed, see UniaxialOptions::history_every)
  std::size_t broken_bonds = 0;
  std::size_t contacts = 0;   ///< points touching a platen
};

struct UniaxialOptions {
  double max_strain = 0.01;       ///< stop when the strain reaches this (--max-strain)
  std::uint64_t max_steps = 0;    ///< stop after this many steps in all; 0: no limit (--steps)
  /// Stop after the peak once σ < stop_after_peak × peak (--stop-after-peak); 0: never. The
  /// rule waits for damage (a broken bond) and for the end of the speed ramp, so elastic
  /// oscillations at the start cannot trigger it.
  double stop_after_peak = 0.7;
  /// The observer sees every history_every-th step (and the last). The elastic energy of
  /// those steps is summed inside their force pass (Simulation::set_energy_schedule); only a
  /// last step off the schedule costs one extra bond pass.
  std::uint64_t history_every = 10;
};

/// Why a run stopped.
enum class StopReason { max_strain, max_steps, post_peak, observer };
const char* to_string(StopReason r);

/// Peak tracking; part of a checkpoint.
struct UniaxialState {
  double peak_stress = 0;         ///< [Pa]
  double peak_strain = 0;         ///< strain at the peak [-]
  std::uint64_t peak_step = 0;
};

/// Drives a Simulation loaded by a LoadingBoundary until a stopping rule fires.
class UniaxialTest {
 public:
  /// Adds `boundary` to the simulation's external forces.
  UniaxialTest(Simulation& sim, std::shared_ptr<LoadingBoundary> boundary,
               const UniaxialOptions& options = {});

  /// Steps until max strain, max steps, post-peak drop, or a callback returns false.
  /// @param observer    called with the measurement every history_every steps and at the end;
  ///                    empty: none
  /// @param after_step  called after every step that did not end the run, after the observer,
  ///                    with the step count, so that frames and checkpoints can keep their own
  ///                    intervals whatever the history's; empty: none
  StopReason run(const std::function<bool(const Measurement&)>& observer = {},
                 const std::function<bool(std::uint64_t)>& after_step = {});

  /// Quasi-static loading by load steps (pdsolve --integrator adr): step k moves the platens
  /// to the approach k · strain_increment · H₀ (the boundary's time for it, found by
  /// bisection of approach(t)), relaxes the sample (Simulation::relax), breaks the bonds past
  /// s_c and relaxes again until none breaks (at most max_break_cycles times), then measures.
  /// The stopping rules are those of run() (max_steps counts relaxation iterations; the
  /// post-peak rule needs a broken bond, not the ramp's end); the observer sees every
  /// load step k that is a multiple of history_every, and the last; after_step sees every
  /// load step that did not end the run, with k. Continues after the load step of the current
  /// state (a restart).
  StopReason run_relaxation(const RelaxationOptions& relaxation,
                            const std::function<bool(const Measurement&)>& observer = {},
                            const std::function<bool(std::uint64_t)>& after_step = {});
  /// Totals of run_relaxation so far (this object).
  const RelaxationTotals& relaxation_totals() const { return totals_; }

  /// The measurement at the current state.
  /// @param with_elastic_energy  false: skip the extra bond pass (elastic_energy = NaN)
  Measurement measure(bool with_elastic_energy = true) const;

  const UniaxialState& state() const { return state_; }
  void restore(const UniaxialState& s) { state_ = s; }
  const UniaxialOptions& options() const { return options_; }
  /// Changes the stopping rules and the observer cadence (e.g. for a restart); the state
  /// (peak) is kept. @throws geom::InputError as the constructor
  void set_options(const UniaxialOptions& options);
  LoadingBoundary& boundary() const { return *boundary_; }
  /// Measures the extensometer strain too (Measurement::strain_extensometer); null: not.
  void set_extensometer(std::shared_ptr<const Extensometer> extensometer) { extensometer_ = std::move(extensometer); }

 private:
  Simulation& sim_;
  std::shared_ptr<LoadingBoundary> boundary_;
  std::shared_ptr<const Extensometer> extensometer_;
  // Tracks the peak and applies the stopping rules after a step or load step.
  bool stop_now(StopReason& reason, bool after_ramp);

  UniaxialOptions options_;
  UniaxialState state_;
  RelaxationTotals totals_;
};

}  // namespace pd
