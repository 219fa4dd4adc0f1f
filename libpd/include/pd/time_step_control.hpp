#pragma once
/// @file time_step_control.hpp
/// The time-step controller of a Simulation (DESIGN §3.5, docs/solver.md §5): Δt from the
/// stable estimate of the bonds and the external forces' springs, its lowering by the springs
/// the contacts engage, and the selective mass scaling that raises the inertia ρ' of the
/// points that would hold Δt below a target, up to a cap on the added mass.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

namespace pd {

class ExternalForce;
class Simulation;
struct SolverState;

/// measure(κ): ω_max² [1/s²] of M⁻¹K of the bonds plus diag(2κ_i/ρ_i), #N κ [N/m⁴] or empty
/// (Simulation::bond_frequency_squared).
using BondSpectrum = std::function<double(std::span<const double> kappa)>;

class TimeStepControl {
 public:
  /// Before the first fix(): Δt not set, ρ' = ρ.
  /// @param[in] density  #N ρ of the points [kg/m³]
  void reset_inertia(std::span<const double> density) { inertia_.assign(density.begin(), density.end()); }

  /// Fixes Δt once, before the first step (a no-op afterwards): safety × the stable step of
  /// the bonds (their stable-step bulk moduli K) and of the forces' springs, or the options'
  /// explicit Δt, or the mass scaling's target with the inertia it needs (collective under MPI).
  /// @param[in] sim     the Simulation (options, points, bonds, subdomain, model's mass)
  /// @param[in] forces  its external forces, in the order added
  /// @param[in] stable_bulk_modulus #N K of the stable step (with the surface correction) [Pa]
  /// @param[in] measure  empty: the bonds' PD estimate; else (BondStepBound::measured)
  ///            measure(κ) = ω_max² [1/s²] of M⁻¹K of the bonds plus diag(2κ_i/ρ_i) (κ empty:
  ///            the bonds alone), and the stable step is 2/ω_max of the bonds with the forces'
  ///            static springs; engaged springs then lower it to the larger of the estimate's
  ///            per-point bound and 2/sqrt(ω_max² + max 2κ_engaged/ρ) (Weyl's inequality: a
  ///            rigorous bound of the sum's top eigenvalue)
  /// @throws geom::InputError when no finite Δt results, or the mass scaling's target needs
  ///         more than its cap
  void fix(const Simulation& sim, std::span<const std::shared_ptr<ExternalForce>> forces,
           std::span<const double> stable_bulk_modulus, const BondSpectrum& measure = {});
  /// Lowers Δt to safety × min over the engaged points of sqrt(2ρ'/(k + κ_engaged)), where
  /// forces bound the step by their engaged springs (with measured bonds: or Weyl's bound, if
  /// larger; see fix); t then counts from the current step.
  /// With mass scaling, the points that need it get heavier first (their momentum kept: v and
  /// a of the last evaluation scale by ρ/ρ'), and only those the cap keeps light bound Δt.
  /// @param[in]     sim     the Simulation, evaluated at `state`
  /// @param[in]     forces  its external forces
  /// @param[in,out] state   its state: v and a of the points made heavier
  void adapt(const Simulation& sim, std::span<const std::shared_ptr<ExternalForce>> forces, SolverState& state);
  /// Continues from a checkpoint's Δt, where it last changed, and its inertia (empty: keep ρ').
  void restore(double dt, double time_base, std::uint64_t step_base, std::span<const double> inertia,
               double added_mass);

  bool fixed() const { return fixed_; }
  /// Whether forces bound Δt by their engaged springs (adapt lowers it).
  bool adaptive() const { return adaptive_; }
  double time_step() const { return dt_; }               ///< Δt of the next step [s]
  double initial_time_step() const { return dt_initial_; }  ///< Δt of the first step [s]
  double stable_time_step() const { return stable_dt_; }  ///< the estimate before the safety factor [s]
  double bonds_only_time_step() const { return stable_dt_bonds_; }  ///< the bonds' alone [s]
  std::uint64_t changes() const { return changes_; }  ///< how often adapt lowered Δt
  /// The LPS diagonal's limit min_i 2 sqrt(ρ_i/λ_i) [s] (lps_diagonal_stiffness.hpp): any
  /// step above it is unstable (an eigenvalue of the whole stiffness is ≥ λ_i/ρ_i).
  double lps_limit() const { return lps_limit_; }
  /// Points stepped above safety × their own limit by the PD estimate's Δt, over all ranks
  /// (after fix): points of families too small for the horizon, which may diverge once
  /// disturbed. SolverOptions::lps_step_limit caps Δt for them.
  std::uint64_t stiff_points() const { return stiff_points_; }
  /// t and the step count where Δt last changed: t = time_base + (step − step_base)·Δt.
  double time_base() const { return time_base_; }
  std::uint64_t step_base() const { return step_base_; }
  /// #N the external forces' stiffness densities of the stable step [N/m⁵] (after fix).
  std::span<const double> kappa_external() const { return kappa_external_; }
  /// #N ρ' [kg/m³]: ρ, or more at the mass-scaled points.
  const std::vector<double>& inertia() const { return inertia_; }
  double added_mass() const { return mass_added_; }  ///< Σ (ρ' − ρ) V so far [kg]

 private:
  // min over the points engaged at the last evaluation of sqrt(2ρ'/(k + κ_engaged)) [s]; with
  // `scale`, first raises ρ' of those that need it while the cap allows (momentum kept), and
  // leaves the others out.
  double engaged_step_limit(const Simulation& sim, std::span<const std::shared_ptr<ExternalForce>> forces,
                            SolverState& state, bool scale);
  // Measured bonds: the step of ω_max² plus the springs' ω² = 4/springs_only², springs_only
  // the springs' own sqrt(2ρ/κ) bound [s] (+∞: none).
  double springs_bound(double springs_only) const;
  // s_m, at most the solver's safety factor.
  double scaled_safety(const Simulation& sim) const;
  // Before the first step: ρ' of the points whose static springs need more than the target
  // Δt allows; @return the target. @throws geom::InputError beyond the cap
  double scale_static_masses(const Simulation& sim, std::span<const double> k_static);
  // Makes the points of `heavier` (rows of index, ρ' needed, mass added, their step bound)
  // heavier while the cap allows, in ascending point order; returns the bound of those it
  // leaves (collective under MPI).
  double spend_mass_cap(const Simulation& sim, SolverState& state, std::vector<double> heavier);

  double stable_dt_ = 0;
  double stable_dt_bonds_ = 0;  // bonds alone (bonds_only_time_step)
  double omega2_static_ = 0;    // > 0: the measured ω_max² of bonds and static springs (fix)
  double dt_ = 0;
  double dt_initial_ = 0;
  bool fixed_ = false;
  // Engaged-spring bound (adapt): k_static_ = bonds' + add_stiffness's κ per point.
  bool adaptive_ = false;
  std::vector<double> k_static_, kappa_engaged_;
  std::vector<std::uint32_t> engaged_points_;
  std::vector<double> kappa_external_;  // #N external stiffness densities of the stable step
  // #N ρ' (= ρ unless mass-scaled), Σ (ρ' − ρ) V so far, and the cap on it [kg].
  std::vector<double> inertia_;
  double mass_added_ = 0;
  double mass_cap_ = 0;
  double time_base_ = 0;
  std::uint64_t step_base_ = 0;
  std::uint64_t changes_ = 0;
  std::uint64_t stiff_points_ = 0;
  double lps_limit_ = 0;
};

}  // namespace pd
