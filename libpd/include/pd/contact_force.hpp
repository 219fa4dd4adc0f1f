#pragma once
/// @file contact_force.hpp
/// The touch-aware contact (contact.hpp) as an external force of a Simulation: contact between
/// every pair of distinct bodies that share no intact bond, and repulsion across broken bonds
/// inside a body (DESIGN.md §3.4).
#include <memory>
#include <span>
#include <vector>

#include "pd/contact.hpp"
#include "pd/external_force.hpp"
#include "pd/surface_normals.hpp"

namespace pd {

class Simulation;

class ContactForce final : public ExternalForce {
 public:
  /// @param[in] sim      the simulation (points, bodies, bonds; body pairs that hold bonds at
  ///                     the start are the only ones whose point pairs are checked for bonds)
  /// @param[in] opt      contact parameters; δ of c = 18 s/(π δ⁴) is the simulation's horizon
  /// @param[in] normals  how the current normals are found
  /// @throws geom::InputError for bad parameters or points
  explicit ContactForce(const Simulation& sim, const ContactOptions& opt = {},
                        NormalMethod normals = NormalMethod::deformed_reference);

  void add_forces(const Simulation& sim, const ForceEvaluation& ev, std::span<double> f) override;
  /// The contact's stiffness estimate for every point (TouchAwareContact::add_stiffness).
  void add_stiffness(const Simulation& sim, std::span<double> kappa) const override;
  /// ContactOptions::step_bound is `measured`.
  bool bounds_step_when_engaged() const override;
  /// The engaged contacts' stiffness (TouchAwareContact::add_engaged_stiffness).
  void add_engaged_stiffness(const Simulation& sim, std::span<double> kappa,
                             std::vector<std::uint32_t>& points) const override;
  /// The friction springs (TouchAwareContact::history): #N × 2 × 4 doubles.
  std::span<double> history() override { return model_.history(); }

  const TouchAwareContact& model() const { return model_; }
  /// #N×3 contact force per point at the last evaluation [N], internal order.
  std::span<const double> force() const { return model_.force(); }
  /// #B×3 contact force per body [N].
  std::span<const double> body_force() const { return model_.body_force(); }

 private:
  ContactPoints points(const Simulation& sim) const;
  ContactPoints reference_points(const Simulation& sim) const;
  ContactFamilies families(const Simulation& sim) const;

  std::vector<int> bond_pairs_;    // #P×2 body pairs joined by bonds at the start
  std::vector<double> radius_;     // #N contact radii (touch_free_radii, or the points' radii)
  TouchAwareContact model_;
  NormalMethod normals_;
  std::vector<double> y_;          // #N×3 current positions
};

}  // namespace pd
