#pragma once
/// @file membrane.hpp
/// The confining membrane of a triaxial test (DESIGN.md §3.5, issue #23 item 2): a follower
/// pressure on the lateral surface of the sample.
#include <array>
#include <cstdint>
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
  /// A surface point is on the lateral surface when its reference normal N has |N·axis| below
  /// this: the end faces (|N·axis| ≈ 1) and the rims (≈ 0.7) touch the platens, which load them.
  double max_axis_cosine = 0.5;
};

/// A membrane on the lateral surface: every sample point (not a platen body) flagged surface
/// whose reference normal is within acos(max_axis_cosine) of radial carries −p(t) A_i n_i,
/// with n_i its current normal (Nanson's formula on its bonded family, the contact's
/// NormalMethod::deformed_reference, so the pressure follows the deforming surface) and A_i
/// its share of the surface. A_i = c h_i² (h = V^(1/3), the lattice cell's face) with one
/// factor c for the sample, chosen so that Σ A_i N_i·r⊥_i = 2 V (r⊥ the point's distance
/// vector from the axis, V the sample's volume): the divergence theorem for the lateral
/// surface of a body whose ends are normal to the axis (∮ N·r⊥ dA = ∫ ∇·r⊥ dV = 2V, the ends
/// adding nothing). The membrane's forces then give the sample a mean lateral stress of
/// exactly p (their virial), whatever the staircase of the lattice or the roughness of the
/// grains. The reference area is kept: its change, O(strain), is neglected.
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
};

}  // namespace pd
