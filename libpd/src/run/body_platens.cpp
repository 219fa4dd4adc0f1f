#include "pd/body_platens.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "geom/error.hpp"
#include "pd/simulation.hpp"
#include "pd/subdomain.hpp"
#include "format_number.hpp"

namespace pd {

namespace {

using detail::num;

}  // namespace

BodyPlatenOptions body_platen_options(const SampleInfo& s) {
  if (s.platen_mode != "body")
    throw geom::InputError("sample: platen mode is '" + s.platen_mode +
                           "', deformable platens need 'body' (run cement with --platens body)");
  BodyPlatenOptions o;
  o.axis = s.axis;
  o.bottom_body = s.platen_bodies[0];
  o.top_body = s.platen_bodies[1];
  o.height = s.height;
  o.diameter = s.diameter;
  o.area = loaded_area(s);
  if (!(o.height > 0)) throw geom::InputError("sample: height " + num(o.height) + " m must be positive");
  if (!(o.diameter > 0)) throw geom::InputError("sample: diameter " + num(o.diameter) + " m must be positive");
  return o;
}

BodyPlatens::BodyPlatens(Simulation& sim, const BodyPlatenOptions& opt, std::shared_ptr<ContactForce> contact)
    : opt_(opt), contact_(std::move(contact)) {
  const double len = std::sqrt(opt.axis[0] * opt.axis[0] + opt.axis[1] * opt.axis[1] + opt.axis[2] * opt.axis[2]);
  if (!(len > 0) || !std::isfinite(len))
    throw geom::InputError("platens: the loading axis must be a finite non-zero vector");
  for (int c = 0; c < 3; ++c) n_[c] = opt.axis[c] / len;
  const auto B = static_cast<int>(sim.body_kind().size());
  for (int b : {opt.bottom_body, opt.top_body})
    if (b < 0 || b >= B || sim.body_kind()[b] != BodyKind::platen)
      throw geom::InputError("platens: body " + std::to_string(b) + " is not a platen body of the model");
  if (opt.bottom_body == opt.top_body) throw geom::InputError("platens: bottom and top are the same body");
  if (!(opt.height > 0) || !std::isfinite(opt.height))
    throw geom::InputError("platens: sample height " + num(opt.height) + " m must be positive");
  if (!(opt.diameter > 0) || !std::isfinite(opt.diameter))
    throw geom::InputError("platens: sample diameter " + num(opt.diameter) + " m must be positive");
  if (!(opt.strain_rate >= 0) || !std::isfinite(opt.strain_rate))
    throw geom::InputError("platens: strain rate " + num(opt.strain_rate) + " 1/s must be ≥ 0 and finite");
  if (!std::isfinite(opt.ramp_time) || !(opt.grip_depth >= 0) || !std::isfinite(opt.grip_depth))
    throw geom::InputError("platens: ramp time and grip depth must be finite (grip depth ≥ 0)");
  if (!contact_) throw geom::InputError("platens: no contact model given");

  const SolverPoints& P = sim.points();
  Subdomain* sub = sim.subdomain();
  double c_max = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (sim.body_kind()[P.body[i]] != BodyKind::platen)
      c_max = std::max(c_max, std::sqrt(P.youngs_modulus[i] / P.density[i]));
  // The whole model's, not only this rank's points.
  if (sub) c_max = sub->max(c_max);
  ramp_.speed = opt.strain_rate * opt.height;
  transit_ = c_max > 0 ? opt.height / c_max : 0.0;
  ramp_.ramp_time = opt.ramp_time >= 0 ? opt.ramp_time : (c_max > 0 ? 10.0 * opt.height / c_max : 0.0);

  // Grips: the outer layer of each platen (the bottom one's lowest points, the top one's
  // highest), found along the axis.
  for (int k = 0; k < 2; ++k) {
    const int b = k == 0 ? opt.bottom_body : opt.top_body;
    const double sign = k == 0 ? -1.0 : 1.0;  // outward along the axis
    double outer = -INFINITY;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.body[i] == b) {
        double s = 0;
        for (int c = 0; c < 3; ++c) s += n_[c] * P.x[3 * i + c];
        outer = std::max(outer, sign * s);
      }
    if (sub) outer = sub->max(outer);
    std::vector<std::uint32_t> pts;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.body[i] == b) {
        double s = 0;
        for (int c = 0; c < 3; ++c) s += n_[c] * P.x[3 * i + c];
        const double depth = opt.grip_depth > 0 ? opt.grip_depth : 0.5 * P.spacing[i];
        if (outer - sign * s < depth) pts.push_back(static_cast<std::uint32_t>(i));
      }
    const bool none = sub ? sub->sum(pts.size()) == 0 : pts.empty();
    if (none) throw geom::InputError("platens: platen body " + std::to_string(b) + " has no points");
    SpeedRamp r = k == 0 ? SpeedRamp{0.0, ramp_.ramp_time} : ramp_;
    const std::array<double, 3> down{-n_[0], -n_[1], -n_[2]};
    grips_[k] = std::make_shared<PrescribedMotion>(std::move(pts), down, r);
    sim.add_prescribed_motion(grips_[k]);
  }
}

void BodyPlatens::change_speed(double time, double factor, double duration) {
  ramp_.change_speed(time, factor, duration);
  grips_[1]->set_ramp(ramp_);  // the top grip; the bottom one stays at rest
}

double BodyPlatens::area() const {
  return opt_.area > 0 ? opt_.area : 0.25 * std::numbers::pi * opt_.diameter * opt_.diameter;
}

void BodyPlatens::add_stiffness(const Simulation& sim, std::span<double> kappa) const {
  contact_->add_stiffness(sim, kappa);
}

PlatenReading BodyPlatens::distributed_reading(const Simulation& sim, Subdomain& sub) const {
  // The owned points of the platens with a contact force, gathered on rank 0 and summed there
  // in the global point order, per platen: the single process's body sums.
  const auto owned = sub.owned();
  const auto& body = sim.points().body;
  const auto F = contact_->force();
  std::vector<std::uint32_t> loaded;  // ascending: loaded_points() is
  std::vector<double> rows;
  for (std::uint32_t i : contact_->model().loaded_points()) {
    if (!owned[i] || (body[i] != opt_.bottom_body && body[i] != opt_.top_body)) continue;
    loaded.push_back(i);
    rows.insert(rows.end(), {F[3 * i], F[3 * i + 1], F[3 * i + 2], body[i] == opt_.top_body ? 1.0 : 0.0});
  }
  const GatheredRows all = sub.gather_rows(loaded, rows, 4);
  double sum[2][3] = {{0, 0, 0}, {0, 0, 0}};
  for (std::size_t k = 0; k < all.global.size(); ++k) {
    const int top = all.values[4 * k + 3] > 0 ? 1 : 0;
    for (int c = 0; c < 3; ++c) sum[top][c] += all.values[4 * k + c];
  }
  std::uint64_t contacts = 0;
  for (const DirectContact& c : contact_->model().contacts())
    if (owned[c.point] && (c.body == opt_.bottom_body || c.body == opt_.top_body) &&
        sim.body_kind()[body[c.point]] != BodyKind::platen)
      ++contacts;
  double r[3] = {0, 0, static_cast<double>(sub.sum(contacts))};
  for (int k = 0; k < 2; ++k)
    for (int c = 0; c < 3; ++c) r[k] += n_[c] * sum[k][c];
  sub.broadcast(std::span<double>(r, 2));
  PlatenReading out;
  out.bottom_force = -r[0];
  out.top_force = r[1];
  out.contacts = static_cast<std::size_t>(r[2]);
  return out;
}

void BodyPlatens::add_forces(const Simulation& sim, const ForceEvaluation& ev, std::span<double> f) {
  contact_->add_forces(sim, ev, f);
  if (Subdomain* sub = sim.subdomain()) {
    reading_ = distributed_reading(sim, *sub);
    return;
  }
  const auto F = contact_->body_force();
  PlatenReading r;
  double axial[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const int b = k == 0 ? opt_.bottom_body : opt_.top_body;
    for (int c = 0; c < 3; ++c) axial[k] += n_[c] * F[3 * b + c];
  }
  r.bottom_force = -axial[0];
  r.top_force = axial[1];
  // Sample points touching a platen.
  const auto& body = sim.points().body;
  for (const DirectContact& c : contact_->model().contacts())
    if ((c.body == opt_.bottom_body || c.body == opt_.top_body) && sim.body_kind()[body[c.point]] != BodyKind::platen)
      ++r.contacts;
  reading_ = r;
}

}  // namespace pd
