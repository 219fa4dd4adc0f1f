#include "pd/frame_schedule.hpp"

#include "geom/error.hpp"

namespace pd {

FrameSchedule::FrameSchedule(std::uint64_t every, std::uint64_t first)
    : interval_(every > 0 ? every : first), adaptive_(every == 0) {
  if (interval_ == 0) throw geom::InputError("frame schedule: the first interval must be at least 1 step");
}

std::vector<std::size_t> FrameSchedule::add(std::uint64_t clock) {
  if (!adaptive_) return {};
  if (!due(clock) || (!clocks_.empty() && clock <= clocks_.back()))
    throw geom::InputError("frame schedule: a frame at step " + std::to_string(clock) +
                           " is not due (interval " + std::to_string(interval_) + ", last frame at " +
                           (clocks_.empty() ? std::string("none") : std::to_string(clocks_.back())) + ")");
  clocks_.push_back(clock);
  // 2K intervals (2K + 1 frames from step 0): keep the even multiples, K + 1 frames, the
  // newest among them.
  if (clocks_.size() < 2 * kMinIntervals + 1) return {};
  interval_ *= 2;
  std::vector<std::size_t> drop;
  std::vector<std::uint64_t> kept;
  for (std::size_t k = 0; k < clocks_.size(); ++k) {
    if (clocks_[k] % interval_ == 0)
      kept.push_back(clocks_[k]);
    else
      drop.push_back(k);
  }
  clocks_ = std::move(kept);
  return drop;
}

void FrameSchedule::restore(std::uint64_t interval, std::vector<std::uint64_t> clocks, const std::string& file) {
  auto bad = [&](const std::string& why) {
    return geom::InputError(file + ": the checkpoint's frame schedule " + why +
                            " (written by another pdcgm version, or damaged)");
  };
  if (!adaptive_) throw bad("is adaptive, but the run's --output-every is fixed");
  if (interval == 0) throw bad("has an interval of 0 steps");
  if (clocks.size() > 2 * kMinIntervals) throw bad("holds " + std::to_string(clocks.size()) + " frames");
  for (std::size_t k = 0; k < clocks.size(); ++k)
    if (clocks[k] != k * interval)
      throw bad("has a frame at step " + std::to_string(clocks[k]) + " where " + std::to_string(k * interval) +
                " was due");
  interval_ = interval;
  clocks_ = std::move(clocks);
}

}  // namespace pd
