#pragma once
/// @file membrane.hpp
/// The confining membrane of a triaxial test (DESIGN.md §3.5, issue #23 item 2): a follower
/// pressure on the lateral surface of the sample.
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "pd/external_force.hpp"

namespace pd {

/// The confining pressure at t [Pa]: a half-cosine ramp from 0 to p over t_p, then p (no jump
/// in the load rate, so no shock wave): p(t) = p (1 − cos(π t/t_p))/2 for t < t_p.
/// @param[in] t          time [s]
/// @param[in] pressure   p [Pa]
/// @param[in] ramp_time  t_p [s]; 0: p from the start
double confining_pressure_at(double t, double pressure, double ramp_time);

/// The membrane force on one surface point [N] (DESIGN §3.5): F = −p A n, the pressure p on
/// the point's share A of the surface along its current outward unit normal n.
/// @param[in] pressure  p [Pa]
/// @param[in] area      A [m²]
/// @param[in] normal    n, unit, outward
inline std::array<double, 3> membrane_force(double pressure, double area, const double* normal) {
  const double s = -pressure * area;
  return {s * normal[0], s * normal[1], s * normal[2]};
}

struct MembraneOptions {
  std::array<double, 3> axis{0, 0, 1};  ///< the sample's axis (normalised internally)
  double pressure = 0;                  ///< p [Pa], ≥ 0
  double ramp_time = 0;                 ///< t_p of confining_pressure_at [s], ≥ 0
  /// The sample's radius R [m]: the membrane lies on the cylinder r⊥ = R about the axis
  /// through `centre` and loads the points within a spacing of it, r⊥_i ≥ R − h_i. 0: the
  /// outermost point's r⊥ + h/2 (a lattice cylinder's R).
  double radius = 0;
  /// A point of the axis [m]; NaN: the sample points' volume centroid.
  std::array<double, 3> centre{std::numeric_limits<double>::quiet_NaN(), 0, 0};
};

/// A membrane on the lateral surface of a cylindrical sample: every sample point (not a
/// platen body) within a spacing of the cylinder r⊥ = R carries −p(t) A_i n_i, with n_i its
/// current normal: Nanson's formula on its intact bonded family (the contact's
/// NormalMethod::deformed_reference) carrying the cylinder's outward radial normal N_i, so the
/// pressure follows the deforming surface. Not /points/surface: in a CGM sample that flags
/// every grain's surface, inside the sample too, which the membrane loaded as an internal
/// pressure (docs/validation.md §9). A_i = c V_i (so the force density p c is the same on
/// every loaded point: the pressure accelerates the surface layer as one and strains no family
/// by itself) with one factor c [1/m] for the
/// sample, chosen so that Σ A_i N_i·r⊥_i = 2 V (r⊥ the point's distance vector from the axis, V
/// the sample's volume): the divergence theorem for the lateral surface of a body whose ends
/// are normal to the axis (∮ N·r⊥ dA = ∫ ∇·r⊥ dV = 2V, the ends adding nothing). The
/// membrane's forces then give the sample a mean lateral stress of exactly p (their virial),
/// whatever the staircase of the lattice, the pores at the rim or the roughness of the grains.
/// The reference area is kept: its change, O(strain), is neglected.
/// Only points whose intact bonded family fixes a deformation gradient are loaded: a grain's
/// sliver of one or two points (cut by the sample's cylinder) or a point whose bonds have
/// broken is debris that a pressure would drive through the sample. And a point that has
/// moved inward by more than h/4 (a fragment pressed into the pore behind it) has left the
/// sleeve, which spans pores: unloaded while it is there.
/// Single process only (the constructor refuses a subdomain).
class Membrane final : public ExternalForce {
 public:
  /// @param[in] sim  the simulation (points, bonds, surface flags and normals)
  /// @param[in] opt  axis, pressure, ramp
  /// @throws geom::InputError for a bad pressure, ramp or axis, a distributed run, or a
  ///         sample without lateral surface points
  Membrane(const Simulation& sim, const MembraneOptions& opt);

  /// A pressure is not a spring: its only stiffness, the geometric p A/h of the turning
  /// normal, is below the bonds' by p/E and is left out of the stable step.
  void add_forces(const Simulation& sim, const ForceEvaluation& ev, std::span<double> f) override;

  /// p(t) [Pa].
  double pressure(double time) const { return confining_pressure_at(time, opt_.pressure, opt_.ramp_time); }
  /// The sample's lateral strain, compression > 0: the least-squares ε_r of u⊥ = ε_r r⊥ over
  /// all sample points, −Σ V_i u_i·r⊥_i / Σ V_i |r⊥_i|², summed in point order. Not the
  /// membrane points' own mean u_r/r: the pressure, applied as forces on the outermost layer,
  /// squeezes that layer by its own bonds' compliance, which put the lateral strain of a
  /// 10 mm cylinder at h = 1.25 mm 20 % high.
  double lateral_strain(const Simulation& sim) const;
  /// #M membrane points (internal order, ascending).
  const std::vector<std::uint32_t>& points() const { return points_; }
  /// #M their areas A_i [m²].
  const std::vector<double>& areas() const { return area_; }

 private:
  MembraneOptions opt_;
  std::array<double, 3> n_{};       // unit axis
  std::array<double, 3> centre_{};  // a point of the axis: the sample's centroid
  std::vector<std::uint32_t> points_;
  std::vector<double> area_;
  std::vector<std::uint32_t> sample_;  // the sample's points (not platens), ascending
  std::vector<double> radial_;      // #sample×3 reference r⊥
  double radial_moment_ = 0;        // Σ V |r⊥|² over the sample
  std::vector<double> normals_;     // #M×3 current normals, the last evaluation's
  std::vector<double> radial_normal_;  // #N×3 reference normals: r̂ on points_, 0 elsewhere

  // The deepest a loaded point may move inward, along its reference radial normal, as a
  // share of its spacing (the sleeve's sag into a pore).
  static constexpr double kMaxSag = 0.25;
  // Nanson's normals of points_ at positions y into normals (#M×3); 1 where the intact family
  // fixes a gradient (surface_normals.hpp's from_gradient).
  std::vector<std::uint8_t> gradient_normals(const Simulation& sim, std::span<const double> y,
                                             std::vector<double>& normals) const;
};

}  // namespace pd
