#pragma once
/// @file body_platens.hpp
/// Deformable loading platens (paper §5.1, DESIGN.md §3.5): two PD bodies of a stiff material
/// whose outer faces move rigidly (bottom fixed, top towards it at v = ε̇ H₀ after a smooth
/// ramp), loading the sample through the touch-aware contact.
#include <array>
#include <memory>
#include <vector>

#include "pd/contact_force.hpp"
#include "pd/platens.hpp"
#include "pd/prescribed_motion.hpp"

namespace pd {

class Simulation;
class Subdomain;

struct BodyPlatenOptions {
  std::array<double, 3> axis{0, 0, 1};  ///< loading axis (normalised internally)
  int bottom_body = -1;                 ///< body index of the bottom platen
  int top_body = -1;                    ///< body index of the top platen
  double height = 0;                    ///< H₀ of the sample [m] (strain = approach/H₀)
  double diameter = 0;                  ///< sample diameter D for σ = F/(π D²/4) [m]
  /// Area the stress divides the mean platen force by [m²] (pd::loaded_area: π D t/2 for a
  /// Brazilian disc); 0: π D²/4.
  double area = 0;
  double strain_rate = 0.01;            ///< ε̇ [1/s]: the top grip moves at v = ε̇ H₀
  /// Half-cosine speed ramp [s] (as RigidPlatenOptions); < 0: 10 transit times 10 H₀ sqrt(ρ/E)
  /// of the stiffest sample material.
  double ramp_time = -1;
  /// Grip: the points of a platen within this distance (along the axis) of its outermost
  /// point, whose motion is prescribed. 0: half a point spacing, i.e. the outer point layer.
  double grip_depth = 0;
};

/// Options for the platens of a sample built with platen mode "body" (DESIGN §2 /sample).
/// @throws geom::InputError if the sample has no platen bodies, or a zero height or diameter
BodyPlatenOptions body_platen_options(const SampleInfo& sample);

/// The loading boundary of deformable platens. It owns the contact of the whole model (the
/// platens touch the sample through it) and prescribes the motion of the two grips. The
/// reaction of each platen is the axial contact force on it: F_bottom = −e·Σ_bottom f,
/// F_top = e·Σ_top f (compression > 0). The strain is the grips' approach over H₀, so it
/// includes the (small) shortening of the platens themselves.
class BodyPlatens final : public LoadingBoundary {
 public:
  /// Registers the grips' motions with `sim`.
  /// @param[in,out] sim      the simulation (its platen bodies, materials)
  /// @param[in]     opt      geometry and loading
  /// @param[in]     contact  the contact of the model (evaluated by this boundary)
  /// @throws geom::InputError for a bad axis, body, height, diameter, ε̇ or an empty grip
  BodyPlatens(Simulation& sim, const BodyPlatenOptions& opt, std::shared_ptr<ContactForce> contact);

  void add_forces(const Simulation& sim, const ForceEvaluation& ev, std::span<double> f) override;
  void add_stiffness(const Simulation& sim, std::span<double> kappa) const override;
  bool bounds_step_when_engaged() const override { return contact_->bounds_step_when_engaged(); }
  void add_engaged_stiffness(const Simulation& sim, std::span<double> kappa,
                             std::vector<std::uint32_t>& points) const override {
    contact_->add_engaged_stiffness(sim, kappa, points);
  }
  std::span<double> history() override { return contact_->history(); }

  PlatenReading reading() const override { return reading_; }
  double approach(double time) const override { return ramp_.distance(time); }
  double initial_height() const override { return opt_.height; }
  double area() const override;
  double ramp_time() const override { return ramp_.ramp_time; }
  void change_speed(double time, double factor, double duration) override;
  double transit_time() const override { return transit_; }
  /// Speed of the top grip towards the bottom at t [m/s].
  double speed(double time) const { return ramp_.velocity(time); }
  const BodyPlatenOptions& options() const { return opt_; }
  /// Grip points (internal order) of the bottom (0) and top (1) platen.
  std::span<const std::uint32_t> grip(int k) const { return grips_[k]->points(); }
  const ContactForce& contact() const { return *contact_; }

 private:
  // The reading of a distributed run, summed in the single process's order (collective).
  PlatenReading distributed_reading(const Simulation& sim, Subdomain& sub) const;

  BodyPlatenOptions opt_;
  std::array<double, 3> n_{};
  SpeedRamp ramp_;
  double transit_ = 0;  // H₀/c of the stiffest sample material
  std::shared_ptr<ContactForce> contact_;
  std::array<std::shared_ptr<PrescribedMotion>, 2> grips_;
  PlatenReading reading_;
};

}  // namespace pd
