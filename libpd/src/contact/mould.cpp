#include "pd/mould.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "geom/error.hpp"
#include "pd/contact_law.hpp"
#include "parallel.hpp"

namespace pd {

namespace {

// One wall or floor contact of a point: normal force along −n (n: out of the mould), a stick
// spring t in the tangent plane, capped by μN (pd/contact_law.hpp). Adds the force on the
// point to out.
void surface_contact(double g, const double n[3], const double* v, double k, double m, const MouldContactOptions& opt,
                     double dt, double* t, double* out) {
  const double vn = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];  // > 0: into the wall
  const double N = contact_law::damped_normal_force(k * g, opt.damping_ratio, m * k, vn);
  if (dt > 0) contact_law::stick_slip(t, n, v, vn, k, dt, opt.friction * N);
  for (int q = 0; q < 3; ++q) out[q] += -N * n[q] + t[q];
}

}  // namespace

MouldContact::MouldContact(const Mould& mould, const MouldContactOptions& opt, std::span<const double> stiffness,
                           std::span<const double> mass)
    : mould_(mould), opt_(opt), k_(stiffness.begin(), stiffness.end()), m_(mass.begin(), mass.end()) {
  if (!(mould.diameter > 0) || !std::isfinite(mould.diameter))
    throw geom::InputError("mould: diameter " + std::to_string(mould.diameter) + " m must be positive");
  if (!std::isfinite(mould.floor_z)) throw geom::InputError("mould: the floor height must be finite");
  if (!(opt.friction >= 0) || !std::isfinite(opt.friction))
    throw geom::InputError("mould: friction coefficient " + std::to_string(opt.friction) + " must be ≥ 0");
  if (!(opt.damping_ratio >= 0 && opt.damping_ratio < 1))
    throw geom::InputError("mould: damping ratio " + std::to_string(opt.damping_ratio) + " must be in [0, 1)");
  if (k_.size() != m_.size()) throw geom::InputError("mould: stiffness and mass arrays differ in length");
  for (std::size_t i = 0; i < k_.size(); ++i)
    if (!(k_[i] >= 0) || !std::isfinite(k_[i]) || !(m_[i] >= 0) || !std::isfinite(m_[i]))
      throw geom::InputError("mould: point " + std::to_string(i) + " has stiffness " + std::to_string(k_[i]) +
                             " N/m and mass " + std::to_string(m_[i]) + " kg; both must be finite and ≥ 0");
  force_.assign(3 * k_.size(), 0.0);
  springs_.assign(6 * k_.size(), 0.0);
  overlap_.assign(k_.size(), 0.0);
}

void MouldContact::evaluate(std::span<const double> y, std::span<const double> v, std::span<const double> radius,
                            double dt) {
  evaluate_points(y, v, radius, dt, nullptr, k_.size());
}

void MouldContact::evaluate(std::span<const double> y, std::span<const double> v, std::span<const double> radius,
                            double dt, std::span<const std::uint32_t> candidates) {
  evaluate_points(y, v, radius, dt, candidates.data(), candidates.size());
}

void MouldContact::evaluate_points(std::span<const double> y, std::span<const double> v,
                                   std::span<const double> radius, double dt, const std::uint32_t* list,
                                   std::size_t count) {
  const std::size_t n = k_.size();
  if (y.size() != 3 * n || v.size() != 3 * n || radius.size() != n)
    throw geom::InputError("mould: evaluated with " + std::to_string(y.size() / 3) + " points, built for " +
                           std::to_string(n));
  // The points loaded last time start clear: their force goes, and their springs unless they
  // are evaluated again below (there a spring goes where its contact has; a point in touch
  // keeps its spring: clearing it here made the friction a one-step viscous force, k v_t Δt,
  // that held nothing at rest).
  std::vector<std::uint8_t> listed;
  if (list && dt > 0) {
    listed.assign(n, 0);
    for (std::size_t u = 0; u < count; ++u) listed[list[u]] = 1;
  }
  for (std::uint32_t i : loaded_) {
    force_[3 * i] = force_[3 * i + 1] = force_[3 * i + 2] = 0;
    overlap_[i] = 0;
    if (dt > 0 && list && !listed[i])
      for (int q = 0; q < 6; ++q) springs_[6 * i + q] = 0;
  }
  const double R = 0.5 * mould_.diameter;
#pragma omp parallel for schedule(static) if (count >= detail::kParallelMinPoints)
  for (std::size_t u = 0; u < count; ++u) {
    const std::size_t i = list ? list[u] : u;
    double* f = &force_[3 * i];
    double* t = &springs_[6 * i];
    f[0] = f[1] = f[2] = 0;
    overlap_[i] = 0;
    if (k_[i] == 0) continue;
    const double* yi = &y[3 * i];
    const double rho = std::sqrt(yi[0] * yi[0] + yi[1] * yi[1]);
    const double g_wall = rho + radius[i] - R;
    if (g_wall > 0 && rho > 0) {
      const double nw[3] = {yi[0] / rho, yi[1] / rho, 0};
      surface_contact(g_wall, nw, &v[3 * i], k_[i], m_[i], opt_, dt, t, f);
      overlap_[i] = g_wall;
    } else if (dt > 0 && (t[0] != 0 || t[1] != 0 || t[2] != 0)) {
      t[0] = t[1] = t[2] = 0;
    }
    const double g_floor = mould_.floor_z + radius[i] - yi[2];
    if (g_floor > 0) {
      const double nf[3] = {0, 0, -1};
      surface_contact(g_floor, nf, &v[3 * i], k_[i], m_[i], opt_, dt, t + 3, f);
      overlap_[i] = std::max(overlap_[i], g_floor);
    } else if (dt > 0 && (t[3] != 0 || t[4] != 0 || t[5] != 0)) {
      t[3] = t[4] = t[5] = 0;
    }
  }
  loaded_.clear();
  max_overlap_ = 0;
  for (std::size_t u = 0; u < count; ++u) {
    const std::size_t i = list ? list[u] : u;
    if (force_[3 * i] != 0 || force_[3 * i + 1] != 0 || force_[3 * i + 2] != 0) {
      loaded_.push_back(static_cast<std::uint32_t>(i));
      max_overlap_ = std::max(max_overlap_, overlap_[i]);
    }
  }
}

}  // namespace pd
