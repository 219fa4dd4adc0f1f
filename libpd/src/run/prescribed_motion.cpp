#include "pd/prescribed_motion.hpp"

#include <cmath>
#include <numbers>

#include "geom/error.hpp"

namespace pd {

double SpeedRamp::velocity(double t) const {
  if (t <= 0) return 0;
  if (t >= ramp_time) return speed;
  return 0.5 * speed * (1.0 - std::cos(std::numbers::pi * t / ramp_time));
}

double SpeedRamp::distance(double t) const {
  if (t <= 0) return 0;
  if (t >= ramp_time) return speed * (t - 0.5 * ramp_time);
  // ∫ v: v₀ (t/2 − t_r/(2π) sin(π t/t_r)).
  return speed * (0.5 * t - ramp_time / (2.0 * std::numbers::pi) * std::sin(std::numbers::pi * t / ramp_time));
}

PrescribedMotion::PrescribedMotion(std::vector<std::uint32_t> points, std::array<double, 3> direction, SpeedRamp ramp)
    : points_(std::move(points)), ramp_(ramp) {
  if (!(ramp.ramp_time >= 0) || !std::isfinite(ramp.ramp_time) || !std::isfinite(ramp.speed))
    throw geom::InputError("prescribed motion: the speed must be finite and the ramp time ≥ 0");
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

}  // namespace pd
