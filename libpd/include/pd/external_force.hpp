#pragma once
/// @file external_force.hpp
/// The hook through which contact, platens and body forces add to the PD force once per step.
#include <cstdint>
#include <span>
#include <vector>

namespace pd {

class Simulation;

/// When an external force is evaluated.
struct ForceEvaluation {
  double time = 0;  ///< t of the configuration [s]
  /// Time since the previous evaluation [s]: Δt inside a step, 0 when the same configuration
  /// is evaluated again (history-dependent forces such as friction springs must then not
  /// advance their history).
  double dt = 0;
};

/// A force density added to the PD internal force. The simulation calls `add_forces` once
/// per step, after the drift: state().u holds u(t+Δt) and state().v the half-step velocity
/// v(t+Δt/2) = (u(t+Δt) − u(t))/Δt. All arrays are in the simulation's internal point order.
class ExternalForce {
 public:
  virtual ~ExternalForce() = default;

  /// Adds this force's density to f.
  /// @param[in]     sim  the simulation (positions, velocities, points, bonds)
  /// @param[in]     ev   time of the configuration and time since the last evaluation
  /// @param[in,out] f    #N×3 force density [N/m³]; add, do not overwrite
  virtual void add_forces(const Simulation& sim, const ForceEvaluation& ev, std::span<double> f) = 0;

  /// Adds to kappa an upper bound of the stiffness this force can give each point, per unit
  /// volume and unit displacement [N/m⁴], so that the stable step accounts for it
  /// (DESIGN §3.5). Called once, before the first step.
  /// @param[in]     sim    the simulation
  /// @param[in,out] kappa  #N stiffness densities [N/m⁴]
  virtual void add_stiffness(const Simulation& sim, std::span<double> kappa) const {}

  /// Whether add_stiffness's springs tie each point to a prescribed body (a rigid platen:
  /// the force depends on that point's own displacement only), not to another point. The
  /// measured step bound then counts κ/ρ for them on the stiffness's diagonal, not a pair
  /// spring's 2κ/ρ (BondStepBound::measured); the PD estimate treats both as pairs.
  virtual bool springs_to_ground() const { return false; }

  /// Whether add_engaged_stiffness, not add_stiffness, bounds the time step of this force's
  /// stiffness: the simulation then lowers Δt whenever the springs engaged at a step need it
  /// (ContactStepBound::measured).
  virtual bool bounds_step_when_engaged() const { return false; }

  /// Adds to kappa the stiffness densities [N/m⁴] of the force's springs engaged at its last
  /// evaluation (Gershgorin row halves, as add_stiffness). Called after every evaluation when
  /// bounds_step_when_engaged().
  /// @param[in]     sim     the simulation
  /// @param[in,out] kappa   #N, zero where `points` does not name a point
  /// @param[in,out] points  a point whose κ was zero and becomes non-zero is appended
  virtual void add_engaged_stiffness(const Simulation& sim, std::span<double> kappa,
                                     std::vector<std::uint32_t>& points) const {}

  /// The force's evolving state (e.g. friction springs), so that a checkpoint can save and
  /// restore it exactly; empty when the force has none. Its size is fixed at construction.
  virtual std::span<double> history() { return {}; }
};

}  // namespace pd
