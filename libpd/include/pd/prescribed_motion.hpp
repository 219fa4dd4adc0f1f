#pragma once
/// @file prescribed_motion.hpp
/// A translation imposed on a set of points (the grips of deformable platens, supports),
/// enforced by Simulation::step (DESIGN.md §3.5).
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

namespace pd {

/// Constant speed after a half-cosine start: v(t) = v₀ (1 − cos(π t/t_r))/2 for t < t_r, then
/// v₀ (no velocity jump, so no shock wave; the same ramp as RigidPlatens). Optionally one later
/// change of speed along a half-cosine too (the rate schedule, pd/loading.hpp): from t_c on,
/// v = v_c + (v_f − v_c)(1 − cos(π (t − t_c)/t_d))/2 for t − t_c < t_d, then v_f, with
/// v_c = v(t_c) of the start.
struct SpeedRamp {
  double speed = 0;      ///< v₀ [m/s]
  double ramp_time = 0;  ///< t_r [s], ≥ 0
  double change_start = std::numeric_limits<double>::infinity();  ///< t_c [s]; ∞: no change
  double change_time = 0;   ///< t_d [s], ≥ 0
  double final_speed = 0;   ///< v_f [m/s]
  double velocity(double t) const;  ///< v(t) [m/s]
  double distance(double t) const;  ///< ∫₀ᵗ v [m]
  /// Sets the change of speed: from t_c = `start` to `factor` × v₀ over t_d = `duration`.
  void change_speed(double start, double factor, double duration) {
    change_start = start;
    change_time = duration;
    final_speed = factor * speed;
  }
};

namespace detail {

// The start: v₀ (1 − cos(π t/t_r))/2, then v₀. Inline, as the platens' forces were written
// with it: where a caller subtracts the distance, the compiler fuses the two alike.
inline double start_velocity(double v0, double tr, double t) {
  if (t <= 0) return 0;
  if (t >= tr) return v0;
  return 0.5 * v0 * (1.0 - std::cos(std::numbers::pi * t / tr));
}

inline double start_distance(double v0, double tr, double t) {
  if (t <= 0) return 0;
  if (t >= tr) return v0 * (t - 0.5 * tr);
  // ∫ v: v₀ (t/2 − t_r/(2π) sin(π t/t_r)).
  return v0 * (0.5 * t - tr / (2.0 * std::numbers::pi) * std::sin(std::numbers::pi * t / tr));
}

}  // namespace detail

inline double SpeedRamp::velocity(double t) const {
  if (t <= change_start) return detail::start_velocity(speed, ramp_time, t);
  const double vc = detail::start_velocity(speed, ramp_time, change_start), tau = t - change_start;
  if (tau >= change_time) return final_speed;
  return vc + 0.5 * (final_speed - vc) * (1.0 - std::cos(std::numbers::pi * tau / change_time));
}

inline double SpeedRamp::distance(double t) const {
  if (t <= change_start) return detail::start_distance(speed, ramp_time, t);
  const double dc = detail::start_distance(speed, ramp_time, change_start);
  const double vc = detail::start_velocity(speed, ramp_time, change_start), tau = t - change_start;
  if (tau >= change_time) return dc + 0.5 * (vc + final_speed) * change_time + final_speed * (tau - change_time);
  // ∫ v: v_c τ + (v_f − v_c)(τ/2 − t_d/(2π) sin(π τ/t_d)).
  return dc + vc * tau +
         (final_speed - vc) *
             (0.5 * tau - change_time / (2.0 * std::numbers::pi) * std::sin(std::numbers::pi * tau / change_time));
}

/// Points whose displacement is prescribed: u(t) = d(t) e, v(t) = ḋ(t) e, d from a SpeedRamp
/// (speed 0: held fixed at u = 0).
class PrescribedMotion {
 public:
  /// @param[in] points     point indices in the simulation's internal order
  /// @param[in] direction  e, normalised here (ignored when the speed is 0)
  /// @param[in] ramp       d(t)
  /// @throws geom::InputError for a zero or non-finite direction with a non-zero speed, or a
  ///         negative ramp time
  PrescribedMotion(std::vector<std::uint32_t> points, std::array<double, 3> direction, SpeedRamp ramp);

  std::span<const std::uint32_t> points() const { return points_; }
  /// u(t) = d(t) e [m]
  std::array<double, 3> displacement(double t) const;
  /// v(t) = ḋ(t) e [m/s]
  std::array<double, 3> velocity(double t) const;
  const SpeedRamp& ramp() const { return ramp_; }
  /// Replaces d(t) (the rate schedule's change of speed); the points and direction stay.
  /// @throws geom::InputError as the constructor
  void set_ramp(const SpeedRamp& ramp);

 private:
  std::vector<std::uint32_t> points_;
  std::array<double, 3> e_{};
  SpeedRamp ramp_;
};

}  // namespace pd
