#pragma once
/// @file mould_force.hpp
/// The packing mould (mould.hpp) as an external force of a PD Simulation: the surface points
/// of every body against the rigid wall and floor.
#include <span>

#include "pd/external_force.hpp"
#include "pd/mould.hpp"

namespace pd {

class Simulation;

class MouldForce final : public ExternalForce {
 public:
  /// Penalty k_i = E_i h_i²/r_i per surface point (E of its material, h = V^(1/3), r its
  /// radius): the stiffness of the column of material of cross-section h² between the point
  /// and the wall, as RigidPlatens uses (platens.hpp); the dashpot works on the point's own
  /// mass ρV. Interior points never touch.
  /// @param[in] sim    the simulation (its points and materials, internal order)
  /// @param[in] mould  geometry
  /// @param[in] opt    friction and damping
  /// @throws geom::InputError as MouldContact
  MouldForce(const Simulation& sim, const Mould& mould, const MouldContactOptions& opt);

  void add_forces(const Simulation& sim, const ForceEvaluation& ev, std::span<double> f) override;
  /// 2 k_i/V_i for the surface points (wall and floor at once).
  void add_stiffness(const Simulation& sim, std::span<double> kappa) const override;
  std::span<double> history() override { return contact_.history(); }
  /// The mould contact (its forces per point in the simulation's internal order).
  const MouldContact& contact() const { return contact_; }

 private:
  MouldContact contact_;
  std::vector<double> y_;  // #N×3 current positions
};

}  // namespace pd
