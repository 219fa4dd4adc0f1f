#pragma once
/// @file platens.hpp
/// Displacement-controlled loading platens (DESIGN.md §3.5, issue "pdsolve" item 4).
#include <array>
#include <cstddef>
#include <vector>

#include "pd/external_force.hpp"
#include "pd/model.hpp"
#include "pd/prescribed_motion.hpp"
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
  /// The lateral stress σ₃ at t [Pa] (a triaxial run's confining pressure); 0: uniaxial.
  virtual double confining_pressure(double time) const { return 0; }
  /// The rate schedule's slow-down (pd/loading.hpp RateSchedule): from `time` on, the loading
  /// speed goes from its value then to `factor` × the full speed along a half-cosine of
  /// `duration` [s] (SpeedRamp's change of speed).
  virtual void change_speed(double time, double factor, double duration) = 0;
  /// The longitudinal wave's transit time H₀ sqrt(ρ/E) of the stiffest sample material [s].
  virtual double transit_time() const = 0;
};

/// The isotropic stage of a triaxial test (pd/membrane.hpp): while the membrane's pressure
/// ramps up to p and is held, the top platen is servo-controlled to keep σ₁ = p; then it
/// moves at the strain rate.
struct IsotropicStage {
  double pressure = 0;   ///< p [Pa]; 0: no stage (uniaxial)
  /// t_p of confining_pressure_at [s]; < 0: 20 longitudinal transit times 20 H₀ sqrt(ρ/E)
  double ramp_time = -1;
  /// Hold at p after the ramp [s]; < 0: t_p (10 servo time constants: σ₁ within e⁻¹⁰ of p)
  double hold_time = -1;
  /// τ of the servo [s]; < 0: 2 transit times (above the round trip of a wave, so the loop,
  /// an integral control with that delay, does not ring)
  double servo_time = -1;
};

/// The servo's platen motion over dt [m] (DESIGN §3.5): d(offset)/dt = (p − σ₁) H₀/(E τ),
/// which closes the stress error of a sample of modulus E in τ (a softer sample: in τ E/E_s).
/// @param[in] error   p − σ₁ [Pa], σ₁ the mean platen stress
/// @param[in] height  H₀ [m]
/// @param[in] modulus E of the stiffest sample material [Pa]
/// @param[in] tau     τ [s]
/// @param[in] dt      Δt [s]
inline double servo_increment(double error, double height, double modulus, double tau, double dt) {
  return dt * error * height / (modulus * tau);
}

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
  IsotropicStage isotropic;  ///< a triaxial run's first stage; none by default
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
  bool springs_to_ground() const override { return true; }  ///< the platens are rigid and prescribed
  std::span<double> history() override { return tangential_; }

  PlatenReading reading() const override { return reading_; }
  double approach(double time) const override;
  double initial_height() const override { return height_; }
  double area() const override;
  double ramp_time() const override { return stage_end_ + ramp_.ramp_time; }
  double confining_pressure(double time) const override;
  void change_speed(double time, double factor, double duration) override;
  double transit_time() const override { return transit_; }
  /// End of the isotropic stage [s]: the axial loading starts then (0 without a stage).
  double stage_end() const { return stage_end_; }
  /// t_p of the confining pressure's ramp [s] (0 without a stage).
  double confining_ramp_time() const { return confining_ramp_; }
  /// Speed of the top platen towards the bottom at t [m/s].
  double speed(double time) const;
  const RigidPlatenOptions& options() const { return opt_; }

 private:
  // The reading of a distributed run: owned contacts summed on rank 0 in global order.
  PlatenReading distributed_reading(Subdomain& sub) const;
  // The uniaxial approach of the strain-rate loading t after it starts.
  double loading_approach(double t) const;
  // Resolves the stage's defaults from the transit time H₀/c.
  void setup_stage(double transit, double modulus);

  RigidPlatenOptions opt_;
  std::array<double, 3> n_{};   // unit axis
  double height_ = 0;           // H₀
  double transit_ = 0;          // H₀/c of the stiffest material
  SpeedRamp ramp_;              // the axial loading's speed (v₀ = ε̇ H₀, t_r) from the stage's end
  std::vector<double> k_;       // #N penalty stiffness [N/m]; 0 for platen bodies
  std::vector<std::uint8_t> candidate_;  // #N counted in the stable step
  // #N×3 stick-spring force [N], the history; with an isotropic stage one more value: the
  // servo's platen offset [m]
  std::vector<double> tangential_;
  double stage_end_ = 0, confining_ramp_ = 0, servo_tau_ = 0, servo_modulus_ = 0;
  std::vector<double> normal_;           // #N signed axial contact force [N] (+: bottom)
  PlatenReading reading_;
};

}  // namespace pd
