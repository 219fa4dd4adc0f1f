#pragma once
/// @file platens.hpp
/// Displacement-controlled loading platens (DESIGN.md §3.5, issue "pdsolve" item 4).
#include <array>
#include <cstddef>
#include <vector>

#include "pd/external_force.hpp"
#include "pd/model.hpp"
#include "pd/subdomain.hpp"

namespace pd {

/// Axial forces on the platens at the last evaluation.
struct PlatenReading {
  double bottom_force = 0;  ///< axial reaction of the bottom platen, compression > 0 [N]
  double top_force = 0;     ///< axial reaction of the top platen, compression > 0 [N]
  std::size_t contacts = 0; ///< points in contact with either platen
  /// contacts of points that were not contact candidates (farther than the horizon from a
  /// platen at the start), whose penalty the stable step did not include; 0 in a sound run
  std::size_t unexpected_contacts = 0;
};

/// A loading boundary for uniaxial compression along an axis: what UniaxialTest needs.
/// RigidPlatens implements it; deformable PD platens (a later issue) will too.
class LoadingBoundary : public ExternalForce {
 public:
  virtual PlatenReading reading() const = 0;         ///< at the last add_forces
  virtual double approach(double time) const = 0;    ///< platen approach at t [m]
  virtual double initial_height() const = 0;         ///< H₀ [m]
  virtual double area() const = 0;                   ///< loaded cross-section π D²/4 [m²]
  virtual double ramp_time() const = 0;              ///< end of the speed ramp [s]
};

struct RigidPlatenOptions {
  std::array<double, 3> axis{0, 0, 1};  ///< loading axis (normalised internally)
  double bottom = 0;    ///< height of the bottom platen face along the axis, axis·x [m]
  double top = 0;       ///< height of the top platen face at t = 0 [m]; H₀ = top − bottom
  double diameter = 0;  ///< sample diameter D for the stress σ = F/(π D²/4) [m]
  /// Area the stress divides the mean platen force by [m²] (pd::loaded_area: π D t/2 for a
  /// Brazilian disc); 0: π D²/4.
  double area = 0;
  double strain_rate = 0.01;  ///< ε̇ [1/s]: the top platen moves down at v = ε̇ H₀
  /// Length of the half-cosine speed ramp [s]: v(t) = v₀ (1 − cos(π t/t_r))/2 for t < t_r,
  /// then v₀ (no velocity jump, so no shock wave). < 0: 10 longitudinal transit times
  /// 10 H₀ sqrt(ρ/E) of the stiffest sample material (negligible at the paper's ε̇ = 0.01/s).
  double ramp_time = -1;
  double friction = 0.5;  ///< Coulomb μ between platen and sample; 0: frictionless
  /// Penalty factor α: point i in contact feels k_i = α E_i h_i²/max(r_i, h_i/2) [N/m] per
  /// unit overlap (E_i its material's modulus, h_i = V_i^(1/3), r_i its radius), the stiffness of the
  /// column of material of cross-section h_i² between the point and the platen face. With
  /// α = 1 the overlap under a stress σ equals that column's shortening σ r/E, so the platen
  /// approach measures the sample's strain without the bias of contact at the point radius
  /// (the half-cells behind the end points would otherwise act rigid: strain too small by
  /// 2r/H₀). The penalty enters the stable step of the contact candidates (lattice: about
  /// 1/1.2 of the step without it).
  double penalty_factor = 1.0;
};

/// Options for the platens of a sample (DESIGN §2 /sample: axis, platen heights, diameter).
/// @throws geom::InputError if the sample has no rigid platens or a zero height or diameter
RigidPlatenOptions rigid_platen_options(const SampleInfo& sample);

/// Two rigid planes normal to the axis: the bottom one fixed, the top one moving towards it.
/// A sample point (any body that is not a platen) is in contact when its distance to a plane
/// is below its radius r; the overlap δ_n = r − distance gives the normal force k δ_n.
/// Friction is Coulomb's law regularised by an elastic stick spring of the same stiffness
/// (stick–slip, DESIGN §3.4): the tangential force follows −k Δu_t while it is below μ F_n
/// and slides at μ F_n otherwise; the spring force per point is the history.
class RigidPlatens final : public LoadingBoundary {
 public:
  /// @param[in] sim  the simulation the platens act on (points and materials)
  /// @param[in] opt  geometry, loading and contact options
  /// @throws geom::InputError for a bad axis, height, diameter, ε̇, μ or α
  RigidPlatens(const Simulation& sim, const RigidPlatenOptions& opt);

  void add_forces(const Simulation& sim, const ForceEvaluation& ev, std::span<double> f) override;
  void add_stiffness(const Simulation& sim, std::span<double> kappa) const override;
  std::span<double> history() override { return tangential_; }

  PlatenReading reading() const override { return reading_; }
  double approach(double time) const override;
  double initial_height() const override { return height_; }
  double area() const override;
  double ramp_time() const override { return ramp_; }
  /// Speed of the top platen towards the bottom at t [m/s].
  double speed(double time) const;
  const RigidPlatenOptions& options() const { return opt_; }

 private:
  // The reading of a distributed run: owned contacts summed on rank 0 in global order.
  PlatenReading distributed_reading(Subdomain& sub) const;

  RigidPlatenOptions opt_;
  std::array<double, 3> n_{};   // unit axis
  double height_ = 0;           // H₀
  double v0_ = 0;               // ε̇ H₀
  double ramp_ = 0;             // t_r
  std::vector<double> k_;       // #N penalty stiffness [N/m]; 0 for platen bodies
  std::vector<std::uint8_t> candidate_;  // #N counted in the stable step
  std::vector<double> tangential_;       // #N×3 stick-spring force [N], the history
  std::vector<double> normal_;           // #N signed axial contact force [N] (+: bottom)
  PlatenReading reading_;
};

}  // namespace pd
