#pragma once
/// @file prescribed_motion.hpp
/// A translation imposed on a set of points (the grips of deformable platens, supports),
/// enforced by Simulation::step (DESIGN.md §3.5).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace pd {

/// Constant speed after a half-cosine start: v(t) = v₀ (1 − cos(π t/t_r))/2 for t < t_r, then
/// v₀ (no velocity jump, so no shock wave; the same ramp as RigidPlatens).
struct SpeedRamp {
  double speed = 0;      ///< v₀ [m/s]
  double ramp_time = 0;  ///< t_r [s], ≥ 0
  double velocity(double t) const;  ///< v(t) [m/s]
  double distance(double t) const;  ///< ∫₀ᵗ v [m]
};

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

 private:
  std::vector<std::uint32_t> points_;
  std::array<double, 3> e_{};
  SpeedRamp ramp_;
};

}  // namespace pd
