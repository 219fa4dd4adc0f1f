#include "pd/platens.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "geom/error.hpp"
#include "parallel.hpp"
#include "pd/simulation.hpp"
#include "format_number.hpp"
#include "pd/membrane.hpp"

namespace pd {

namespace {

using detail::num;

}  // namespace

RigidPlatenOptions rigid_platen_options(const SampleInfo& s) {
  if (s.platen_mode != "rigid")
    throw geom::InputError("sample: platen mode is '" + s.platen_mode +
                           "', rigid platens need 'rigid' (run cement with rigid platens)");
  RigidPlatenOptions o;
  o.axis = s.axis;
  o.bottom = s.platen_bottom;
  o.top = s.platen_top;
  o.diameter = s.diameter;
  o.area = loaded_area(s);
  if (!(o.top > o.bottom))
    throw geom::InputError("sample: top platen at " + num(o.top) + " m is not above the bottom one at " +
                           num(o.bottom) + " m");
  if (!(o.diameter > 0))
    throw geom::InputError("sample: diameter " + num(o.diameter) + " m must be positive");
  return o;
}

RigidPlatens::RigidPlatens(const Simulation& sim, const RigidPlatenOptions& opt) : opt_(opt) {
  const double len = std::sqrt(opt.axis[0] * opt.axis[0] + opt.axis[1] * opt.axis[1] + opt.axis[2] * opt.axis[2]);
  if (!(len > 0) || !std::isfinite(len))
    throw geom::InputError("platens: the loading axis must be a finite non-zero vector");
  for (int c = 0; c < 3; ++c) n_[c] = opt.axis[c] / len;
  if (!std::isfinite(opt.bottom) || !std::isfinite(opt.top) || !(opt.top > opt.bottom))
    throw geom::InputError("platens: top face " + num(opt.top) + " m must lie above the bottom face " +
                           num(opt.bottom) + " m");
  if (!(opt.diameter > 0) || !std::isfinite(opt.diameter))
    throw geom::InputError("platens: sample diameter " + num(opt.diameter) + " m must be positive");
  if (!(opt.strain_rate >= 0) || !std::isfinite(opt.strain_rate))
    throw geom::InputError("platens: strain rate " + num(opt.strain_rate) +
                           " 1/s must be ≥ 0 and finite (the paper: 0.01)");
  if (!(opt.friction >= 0) || !std::isfinite(opt.friction))
    throw geom::InputError("platens: friction coefficient " + num(opt.friction) +
                           " must be ≥ 0 and finite (0 = frictionless, the paper 0.5)");
  if (!(opt.penalty_factor > 0) || !std::isfinite(opt.penalty_factor))
    throw geom::InputError("platens: penalty factor " + num(opt.penalty_factor) + " must be positive");
  if (!std::isfinite(opt.ramp_time))
    throw geom::InputError("platens: ramp time must be finite (< 0 = automatic)");
  height_ = opt.top - opt.bottom;
  ramp_.speed = opt.strain_rate * height_;

  const SolverPoints& P = sim.points();
  const std::size_t N = P.size();
  for (std::size_t i = 0; i < N; ++i)
    if (!(P.radius[i] > 0) || !std::isfinite(P.radius[i]))
      throw geom::InputError("platens: point " + std::to_string(P.input_index[i]) + " has radius " +
                             num(P.radius[i]) + " m; contact needs positive radii");
  k_.assign(N, 0.0);
  candidate_.assign(N, 0);
  tangential_.assign(3 * N, 0.0);
  normal_.assign(N, 0.0);
  double c_max = 0, e_max = 0;
  for (std::size_t i = 0; i < N; ++i) {
    if (sim.body_kind()[P.body[i]] == BodyKind::platen) continue;
    // The column's length is the point radius, but not less than half the spacing: tet points
    // of boundary slivers have insphere radii far below their spacing (0.04 mm at h = 0.9 mm
    // on a NIST particle), and E h²/r would then cut the stable step 17-fold for nothing.
    const double column = std::max(P.radius[i], 0.5 * P.spacing[i]);
    k_[i] = opt.penalty_factor * P.youngs_modulus[i] * P.spacing[i] * P.spacing[i] / column;
    c_max = std::max(c_max, std::sqrt(P.youngs_modulus[i] / P.density[i]));
    e_max = std::max(e_max, P.youngs_modulus[i]);
    double s = 0;
    for (int c = 0; c < 3; ++c) s += n_[c] * P.x[3 * i + c];
    const double gap = std::min(s - opt.bottom, opt.top - s) - P.radius[i];
    candidate_[i] = gap < sim.horizon() ? 1 : 0;
  }
  // The stiffest material of the whole model, not only of this rank's points.
  if (Subdomain* sub = sim.subdomain()) c_max = sub->max(c_max);
  transit_ = c_max > 0 ? height_ / c_max : 0.0;
  ramp_.ramp_time = opt.ramp_time >= 0 ? opt.ramp_time : (c_max > 0 ? 10.0 * height_ / c_max : 0.0);
  if (opt.isotropic.pressure != 0 && sim.subdomain())
    throw geom::InputError("platens: a confining pressure runs on one process only (run pdsolve without mpirun)");
  if (opt.isotropic.pressure != 0) setup_stage(c_max > 0 ? height_ / c_max : 0.0, e_max);
}

void RigidPlatens::setup_stage(double transit, double modulus) {
  const IsotropicStage& st = opt_.isotropic;
  if (!(st.pressure > 0) || !std::isfinite(st.pressure))
    throw geom::InputError("platens: confining pressure " + num(st.pressure) + " Pa must be ≥ 0 and finite");
  if (!std::isfinite(st.ramp_time) || !std::isfinite(st.hold_time) || !std::isfinite(st.servo_time))
    throw geom::InputError("platens: the isotropic stage's times must be finite (< 0 = automatic)");
  confining_ramp_ = st.ramp_time >= 0 ? st.ramp_time : 20.0 * transit;
  stage_end_ = confining_ramp_ + (st.hold_time >= 0 ? st.hold_time : confining_ramp_);
  servo_tau_ = st.servo_time > 0 ? st.servo_time : 2.0 * transit;
  servo_modulus_ = modulus;
  if (!(servo_tau_ > 0) || !(servo_modulus_ > 0))
    throw geom::InputError("platens: the isotropic stage needs a sample of positive stiffness");
  tangential_.push_back(0.0);  // the servo's offset
}

double RigidPlatens::confining_pressure(double t) const {
  return confining_pressure_at(t, opt_.isotropic.pressure, confining_ramp_);
}

PlatenReading RigidPlatens::distributed_reading(Subdomain& sub) const {
  // The owned points in contact, gathered on rank 0 and summed there in the global point
  // order: the serial run's sum whatever the rank count.
  const auto owned = sub.owned();
  std::vector<std::uint32_t> touching;
  std::vector<double> rows;
  for (std::size_t i = 0; i < normal_.size(); ++i) {
    if (normal_[i] == 0 || !owned[i]) continue;
    touching.push_back(static_cast<std::uint32_t>(i));
    rows.push_back(normal_[i]);
    rows.push_back(candidate_[i] ? 1.0 : 0.0);
  }
  const GatheredRows all = sub.gather_rows(touching, rows, 2);
  double r[4] = {0, 0, 0, 0};  // bottom, top, contacts, unexpected
  for (std::size_t k = 0; k < all.global.size(); ++k) {
    const double n = all.values[2 * k];
    if (n > 0)
      r[0] += n;
    else
      r[1] -= n;
    r[2] += 1;
    if (all.values[2 * k + 1] == 0) r[3] += 1;
  }
  sub.broadcast(r);
  PlatenReading out;
  out.bottom_force = r[0];
  out.top_force = r[1];
  out.contacts = static_cast<std::size_t>(r[2]);
  out.unexpected_contacts = static_cast<std::size_t>(r[3]);
  return out;
}

double RigidPlatens::area() const {
  return opt_.area > 0 ? opt_.area : 0.25 * std::numbers::pi * opt_.diameter * opt_.diameter;
}

double RigidPlatens::speed(double t) const { return ramp_.velocity(t - stage_end_); }

double RigidPlatens::approach(double t) const {
  if (stage_end_ == 0) return loading_approach(t);
  return tangential_.back() + loading_approach(t - stage_end_);
}

double RigidPlatens::loading_approach(double t) const { return ramp_.distance(t); }

void RigidPlatens::change_speed(double time, double factor, double duration) {
  ramp_.change_speed(time - stage_end_, factor, duration);
}

void RigidPlatens::add_stiffness(const Simulation& sim, std::span<double> kappa) const {
  const SolverPoints& P = sim.points();
  for (std::size_t i = 0; i < P.size(); ++i)
    if (candidate_[i]) kappa[i] += k_[i] / P.volume[i];
}

void RigidPlatens::add_forces(const Simulation& sim, const ForceEvaluation& ev, std::span<double> f) {
  const SolverPoints& P = sim.points();
  const std::vector<double>& u = sim.state().u;
  const std::vector<double>& v = sim.state().v;
  const std::size_t N = P.size();
  const double top_now = opt_.top - approach(ev.time);
  const double mu = opt_.friction;
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i) {
    double* ft = &tangential_[3 * i];
    normal_[i] = 0;
    if (k_[i] == 0) continue;
    double s = 0;
    for (int c = 0; c < 3; ++c) s += n_[c] * (P.x[3 * i + c] + u[3 * i + c]);
    const double r = P.radius[i];
    double overlap = 0, sign = 0;  // sign: direction of the normal force along the axis
    if (s - opt_.bottom < r) {
      overlap = r - (s - opt_.bottom);
      sign = 1;
    } else if (top_now - s < r) {
      overlap = r - (top_now - s);
      sign = -1;
    }
    if (sign == 0) {
      ft[0] = ft[1] = ft[2] = 0;
      continue;
    }
    const double fn = k_[i] * overlap;
    normal_[i] = sign * fn;
    if (mu > 0 && ev.dt > 0) {
      // Stick spring on the tangential slip increment Δu_t = (v dt)_t (the platens move only
      // along the axis), capped by Coulomb's μ F_n. A re-evaluation of the same configuration
      // (dt = 0, e.g. after a restart) applies the stored spring force unchanged: capping it
      // again would move it by rounding and break bit-identical restarts.
      double du[3], dn = 0;
      for (int c = 0; c < 3; ++c) {
        du[c] = v[3 * i + c] * ev.dt;
        dn += du[c] * n_[c];
      }
      double ft2 = 0;
      for (int c = 0; c < 3; ++c) {
        ft[c] -= k_[i] * (du[c] - dn * n_[c]);
        ft2 += ft[c] * ft[c];
      }
      const double cap = mu * fn;
      if (ft2 > cap * cap) {
        const double scale = cap / std::sqrt(ft2);
        for (int c = 0; c < 3; ++c) ft[c] *= scale;
      }
    } else if (mu == 0) {
      ft[0] = ft[1] = ft[2] = 0;
    }
    for (int c = 0; c < 3; ++c) f[3 * i + c] += (sign * fn * n_[c] + ft[c]) / P.volume[i];
  }
  if (Subdomain* sub = sim.subdomain()) {
    reading_ = distributed_reading(*sub);
    return;
  }
  // Reactions summed in point order: the same whatever the thread count.
  PlatenReading r;
  for (std::size_t i = 0; i < N; ++i) {
    if (normal_[i] == 0) continue;
    if (normal_[i] > 0)
      r.bottom_force += normal_[i];
    else
      r.top_force -= normal_[i];
    ++r.contacts;
    if (!candidate_[i]) ++r.unexpected_contacts;
  }
  reading_ = r;
  // The isotropic stage: the servo moves the top platen to hold σ₁ at p(t), σ₁ the mean of
  // the two reactions as /history/stress has it (on a rough lateral surface the membrane's
  // forces have a net axial part, so the top's own reaction differs from it). Frozen
  // afterwards.
  if (stage_end_ > 0 && ev.dt > 0 && ev.time < stage_end_) {
    const double error = confining_pressure(ev.time) - 0.5 * (r.top_force + r.bottom_force) / area();
    tangential_.back() += servo_increment(error, height_, servo_modulus_, servo_tau_, ev.dt);
  }
}

}  // namespace pd
