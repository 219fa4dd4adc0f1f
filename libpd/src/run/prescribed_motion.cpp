#include "pd/prescribed_motion.hpp"

#include <cmath>
#include <numbers>

#include "geom/error.hpp"

namespace pd {

namespace {

void check_ramp(const SpeedRamp& r) {
  if (!(r.ramp_time >= 0) || !std::isfinite(r.ramp_time) || !std::isfinite(r.speed))
    throw geom::InputError("prescribed motion: the speed must be finite and the ramp time ≥ 0");
  if (!(r.change_time >= 0) || !std::isfinite(r.change_time) || !std::isfinite(r.final_speed) ||
      std::isnan(r.change_start))
    throw geom::InputError("prescribed motion: the change of speed needs a finite final speed and a time ≥ 0");
}

}  // namespace

PrescribedMotion::PrescribedMotion(std::vector<std::uint32_t> points, std::array<double, 3> direction, SpeedRamp ramp)
    : points_(std::move(points)), ramp_(ramp) {
  check_ramp(ramp);
  const double len = std::sqrt(direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2]);
  if (ramp.speed != 0 && (!(len > 0) || !std::isfinite(len)))
    throw geom::InputError("prescribed motion: the direction must be a finite non-zero vector");
  for (int c = 0; c < 3; ++c) e_[c] = len > 0 ? direction[c] / len : 0.0;
}

std::array<double, 3> PrescribedMotion::displacement(double t) const {
  const double d = ramp_.distance(t);
  return {d * e_[0], d * e_[1], d * e_[2]};
}

std::array<double, 3> PrescribedMotion::velocity(double t) const {
  const double v = ramp_.velocity(t);
  return {v * e_[0], v * e_[1], v * e_[2]};
}

void PrescribedMotion::set_ramp(const SpeedRamp& ramp) {
  check_ramp(ramp);
  ramp_ = ramp;
}

}  // namespace pd
