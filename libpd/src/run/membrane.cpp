#include "pd/membrane.hpp"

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
  const SolverPoints& P = sim.points();
  double volume = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (sim.body_kind()[P.body[i]] == BodyKind::platen) continue;
    volume += P.volume[i];
    for (int c = 0; c < 3; ++c) centre_[c] += P.volume[i] * P.x[3 * i + c];
  }
  if (!(volume > 0)) throw geom::InputError("membrane: the sample has no points");
  for (double& c : centre_) c /= volume;
  double virial = 0;  // Σ h_i² N_i·r⊥_i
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
    radial_moment_ += P.volume[i] * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const double* N = &P.normal[3 * i];
    if (!P.surface[i] || std::abs(N[0] * n_[0] + N[1] * n_[1] + N[2] * n_[2]) >= opt.max_axis_cosine) continue;
    points_.push_back(static_cast<std::uint32_t>(i));
    area_.push_back(P.spacing[i] * P.spacing[i]);
    virial += area_.back() * (N[0] * r[0] + N[1] * r[1] + N[2] * r[2]);
  }
  if (points_.empty() || !(virial > 0))
    throw geom::InputError("membrane: the sample has no lateral surface points with outward normals "
                           "(/points/surface, /points/normal): re-run cement");
  const double scale = 2.0 * volume / virial;
  for (double& a : area_) a *= scale;
  normals_.assign(3 * points_.size(), 0.0);
}

void Membrane::add_forces(const Simulation& sim, const ForceEvaluation& ev, std::span<double> f) {
  const double p = pressure(ev.time);
  if (p == 0) return;
  const SolverPoints& P = sim.points();
  const Bonds& B = sim.bonds();
  const std::vector<double>& u = sim.state().u;
  // The current normals from each point's intact bonds (Nanson's formula, exact for affine
  // motion; surface_normals.hpp).
  std::vector<std::uint64_t> offset{0};
  std::vector<std::uint32_t> neighbor;
  for (std::uint32_t i : points_) {
    neighbor.insert(neighbor.end(), B.neighbor.begin() + static_cast<std::ptrdiff_t>(B.offset[i]),
                    B.neighbor.begin() + static_cast<std::ptrdiff_t>(B.offset[i] + B.intact_count[i]));
    offset.push_back(neighbor.size());
  }
  std::vector<double> y(P.x.size());
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = P.x[k] + u[k];
  const NormalRequest request{points_, offset, neighbor};
  current_normals(P.x, y, P.volume, P.normal, NormalMethod::deformed_reference, request, normals_);
  const std::size_t M = points_.size();
#pragma omp parallel for schedule(static) if (M >= detail::kParallelMinPoints)
  for (std::size_t k = 0; k < M; ++k) {
    const std::uint32_t i = points_[k];
    const double* n = &normals_[3 * k];
    // A point whose normal is lost (all bonds broken) keeps its reference one.
    if (n[0] == 0 && n[1] == 0 && n[2] == 0) n = &P.normal[3 * i];
    const std::array<double, 3> F = membrane_force(p, area_[k], n);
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
