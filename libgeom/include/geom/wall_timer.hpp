#pragma once
/// @file wall_timer.hpp
/// The one wall-clock timer of the project (libgeom, libpd and the tools): setup, loop, output,
/// phase and communication times, the cement steps' times and the wall-clock checkpoints. Only
/// recorded and reported, never read by the physics, so the results do not depend on it. The
/// steady clock: a change of the system time does not move it.
#include <chrono>

namespace geom {

/// Seconds since construction or the last restart().
class WallTimer {
 public:
  WallTimer() : t0_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  void restart() { t0_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point t0_;
};

/// Adds the wall time since its construction to a total [s] when it goes out of scope (a phase
/// of the step, an MPI exchange).
class PhaseTimer {
 public:
  explicit PhaseTimer(double& total) : total_(total) {}
  ~PhaseTimer() { total_ += timer_.seconds(); }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  double& total_;
  WallTimer timer_;
};

}  // namespace geom
