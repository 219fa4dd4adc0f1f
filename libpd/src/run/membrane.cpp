#include "pd/membrane.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "format_number.hpp"
#include "geom/error.hpp"
#include "parallel.hpp"
#include "pd/contact.hpp"
#include "pd/simulation.hpp"
#include "pd/surface_normals.hpp"

namespace pd {

using detail::num;

double confining_pressure_at(double t, double pressure, double ramp_time) {
  if (t <= 0) return ramp_time > 0 ? 0.0 : pressure;
  if (t >= ramp_time) return pressure;
  return 0.5 * pressure * (1.0 - std::cos(std::numbers::pi * t / ramp_time));
}

Membrane::Membrane(const Simulation& sim, const MembraneOptions& opt) : opt_(opt) {
  if (!(opt.pressure >= 0) || !std::isfinite(opt.pressure))
    throw geom::InputError("membrane: confining pressure " + num(opt.pressure) + " Pa must be ≥ 0 and finite");
  if (!(opt.ramp_time >= 0) || !std::isfinite(opt.ramp_time))
    throw geom::InputError("membrane: pressure ramp time " + num(opt.ramp_time) + " s must be ≥ 0 and finite");
  if (sim.subdomain())
    throw geom::InputError("membrane: a confining pressure runs on one process only (run pdsolve without mpirun, "
                           "or with one rank)");
  const double len = std::hypot(opt.axis[0], opt.axis[1], opt.axis[2]);
  if (!(len > 0) || !std::isfinite(len)) throw geom::InputError("membrane: the axis must be a finite non-zero vector");
  for (int c = 0; c < 3; ++c) n_[c] = opt.axis[c] / len;
  if (!(opt.radius >= 0) || !std::isfinite(opt.radius))
    throw geom::InputError("membrane: the sample's radius " + num(opt.radius) + " m must be ≥ 0 and finite");
  const SolverPoints& P = sim.points();
  double volume = 0;
  std::array<double, 3> centroid{0, 0, 0};
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (sim.body_kind()[P.body[i]] == BodyKind::platen) continue;
    volume += P.volume[i];
    for (int c = 0; c < 3; ++c) centroid[c] += P.volume[i] * P.x[3 * i + c];
  }
  if (!(volume > 0)) throw geom::InputError("membrane: the sample has no points");
  for (int c = 0; c < 3; ++c) centre_[c] = std::isnan(opt.centre[0]) ? centroid[c] / volume : opt.centre[c];
  // r⊥ of every sample point, and the cylinder's radius.
  double outermost = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (sim.body_kind()[P.body[i]] == BodyKind::platen) continue;
    double r[3], along = 0;
    for (int c = 0; c < 3; ++c) {
      r[c] = P.x[3 * i + c] - centre_[c];
      along += r[c] * n_[c];
    }
    for (int c = 0; c < 3; ++c) r[c] -= along * n_[c];
    sample_.push_back(static_cast<std::uint32_t>(i));
    radial_.insert(radial_.end(), r, r + 3);
    const double rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    radial_moment_ += P.volume[i] * rr;
    outermost = std::max(outermost, std::sqrt(rr) + 0.5 * P.spacing[i]);
  }
  const double R = opt.radius > 0 ? opt.radius : outermost;
  // The rim: the points within a spacing of the cylinder, the cylinder's outward normal r̂ their
  // reference normal.
  radial_normal_.assign(3 * P.size(), 0.0);
  std::vector<double> rim_radius;  // |r⊥| of points_
  for (std::size_t k = 0; k < sample_.size(); ++k) {
    const std::uint32_t i = sample_[k];
    const double* r = &radial_[3 * k];
    const double len = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    if (!(len >= R - P.spacing[i]) || !(len > 0)) continue;
    points_.push_back(i);
    rim_radius.push_back(len);
    for (int c = 0; c < 3; ++c) radial_normal_[3 * i + c] = r[c] / len;
  }
  // Of those, the points whose bonded family fixes a deformation gradient (Nanson's normal
  // exists): a point of a grain's sliver cut to one or two points by the sample's cylinder has
  // none, and a pressure on it, held only by contacts, would drive it through the sample. Such
  // debris carries no membrane load.
  const std::vector<std::uint32_t> rim = points_;
  const std::vector<std::uint8_t> fixed = gradient_normals(sim, P.x, normals_);
  points_.clear();
  double virial = 0;  // Σ V_i N_i·r⊥_i
  for (std::size_t k = 0; k < rim.size(); ++k) {
    const std::uint32_t i = rim[k];
    if (!fixed[k]) {
      for (int c = 0; c < 3; ++c) radial_normal_[3 * i + c] = 0;
      continue;
    }
    points_.push_back(i);
    // ∝ V_i, not h_i²: the force density p A_i/V_i is then the same on every loaded point.
    // With h_i², a point cut to a sliver of its cell (a grain's or the cement's rim) got
    // h_i³/V_i times its neighbours' and a finer-spaced cement fleck (h 0.5 mm in a 2 mm
    // sample, a family too small for the horizon) 4 times.
    area_.push_back(P.volume[i]);
    virial += area_.back() * rim_radius[k];  // N_i·r⊥_i = |r⊥_i|: N_i = r̂_i
  }
  if (points_.empty() || !(virial > 0))
    throw geom::InputError("membrane: no bonded sample point lies within a spacing of the cylinder of radius " +
                           num(R) + " m about the axis: is /sample@diameter the sample's?");
  const double scale = 2.0 * volume / virial;
  for (double& a : area_) a *= scale;
}

std::vector<std::uint8_t> Membrane::gradient_normals(const Simulation& sim, std::span<const double> y,
                                                     std::vector<double>& normals) const {
  const SolverPoints& P = sim.points();
  const Bonds& B = sim.bonds();
  std::vector<std::uint64_t> offset{0};
  std::vector<std::uint32_t> neighbor;
  for (std::uint32_t i : points_) {
    neighbor.insert(neighbor.end(), B.neighbor.begin() + static_cast<std::ptrdiff_t>(B.offset[i]),
                    B.neighbor.begin() + static_cast<std::ptrdiff_t>(B.offset[i] + B.intact_count[i]));
    offset.push_back(neighbor.size());
  }
  normals.assign(3 * points_.size(), 0.0);
  std::vector<std::uint8_t> fixed(points_.size(), 0);
  const NormalRequest request{points_, offset, neighbor};
  current_normals(P.x, y, P.volume, radial_normal_, NormalMethod::deformed_reference, request, normals, fixed);
  return fixed;
}

void Membrane::add_forces(const Simulation& sim, const ForceEvaluation& ev, std::span<double> f) {
  const double p = pressure(ev.time);
  if (p == 0) return;
  const SolverPoints& P = sim.points();
  const std::vector<double>& u = sim.state().u;
  // The current normals from each point's intact bonds (Nanson's formula, exact for affine
  // motion; surface_normals.hpp).
  std::vector<double> y(P.x.size());
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = P.x[k] + u[k];
  const std::vector<std::uint8_t> fixed = gradient_normals(sim, y, normals_);
  const std::size_t M = points_.size();
#pragma omp parallel for schedule(static) if (M >= detail::kParallelMinPoints)
  for (std::size_t k = 0; k < M; ++k) {
    // A point whose broken bonds no longer fix its gradient has come loose: unloaded, as the
    // debris above (its share of the pressure is lost, a fraction of a per cent per point).
    if (!fixed[k]) continue;
    const std::uint32_t i = points_[k];
    // The sleeve spans the pores: it follows a point inward only as far as it can sag into a
    // pore of one spacing, h/4. A point pressed farther (a grain's fragment on a thin cement
    // neck, swung into the pore behind it) has left the membrane and is unloaded; loaded
    // all the way, such fragments crossed their pores in the stage's milliseconds and were
    // thrown off at 15–28 m/s (docs/validation.md §9).
    const double* N = &radial_normal_[3 * i];
    const double* ui = &u[3 * i];
    if (-(ui[0] * N[0] + ui[1] * N[1] + ui[2] * N[2]) > kMaxSag * P.spacing[i]) continue;
    const std::array<double, 3> F = membrane_force(p, area_[k], &normals_[3 * k]);
    for (int c = 0; c < 3; ++c) f[3 * i + c] += F[c] / P.volume[i];
  }
}

double Membrane::lateral_strain(const Simulation& sim) const {
  const std::vector<double>& u = sim.state().u;
  const std::vector<double>& V = sim.points().volume;
  double sum = 0;
  for (std::size_t k = 0; k < sample_.size(); ++k) {
    const double* r = &radial_[3 * k];
    const double* ui = &u[3 * sample_[k]];
    sum += V[sample_[k]] * (ui[0] * r[0] + ui[1] * r[1] + ui[2] * r[2]);
  }
  return -sum / radial_moment_;
}

}  // namespace pd
