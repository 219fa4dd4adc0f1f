#pragma once
/// @file frame_schedule.hpp
/// Which steps of a pdsolve run get an output frame (--output-every; docs/pdsolve.md,
/// *Frames*). A run rarely reaches its --max-strain: a CGM sample peaks near 0.1–0.3 % strain
/// and stops soon after, a tenth of the default 2 %. Frames spread over --max-strain would miss
/// the run; these are spread over whatever strain it reaches, which only its end knows.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pd {

/// Frames at the multiples of an interval of the run's clock (steps; adr: load steps).
///
/// * Fixed (`every` > 0): a frame every `every` steps, as many as the run takes.
/// * Adaptive (`every` = 0): the interval starts at `first`; whenever the frames span 2K
///   intervals, it doubles and the frames at odd multiples of the old interval are dropped
///   (the newest, an even multiple, stays). The kept frames are then 0, i, 2i, …, n·i with
///   K ≤ n < 2K (K + 1 to 2K frames, step 0 included) once the run passes K·first steps —
///   evenly spread over whatever the run reached, the last at most one interval before its
///   end. The decision uses the clock alone, so it is the same on any thread or rank count
///   and after a restart (restore()).
class FrameSchedule {
 public:
  /// K: the fewest intervals an adaptive schedule keeps once the run is long enough (fewer
  /// than 2K always). 16 keeps 17–32 frames: about the ≈ 20 that were spread over
  /// --max-strain before, so files stay the size they were (a frame is 10 numbers a point).
  static constexpr std::size_t kMinIntervals = 16;

  /// @param every  steps per frame; 0: adaptive
  /// @param first  the adaptive schedule's first interval (pdsolve: the history interval, so
  ///               that each frame has its /history row); ≥ 1
  /// @throws geom::InputError if first is 0
  FrameSchedule(std::uint64_t every, std::uint64_t first);
  FrameSchedule() = default;

  bool adaptive() const { return adaptive_; }
  /// Steps between frames now.
  std::uint64_t interval() const { return interval_; }
  /// A frame is due after the step of this clock.
  bool due(std::uint64_t clock) const { return clock % interval_ == 0; }
  /// Records the frame written at `clock` (adaptive only; fixed ones keep no list). Returns
  /// the positions, ascending, in the list before the call, of the frames to drop: empty,
  /// except where this frame made 2K intervals and the interval doubled.
  /// @throws geom::InputError if `clock` is not due or not after the last frame's
  std::vector<std::size_t> add(std::uint64_t clock);
  /// The clocks of the frames kept, ascending (adaptive only; empty for a fixed schedule).
  const std::vector<std::uint64_t>& clocks() const { return clocks_; }
  /// Puts back an adaptive schedule's state from a checkpoint.
  /// @throws geom::InputError (naming `file`) if the schedule is fixed, or the clocks are not
  ///         ascending multiples of `interval` from 0, or span 2K intervals or more
  void restore(std::uint64_t interval, std::vector<std::uint64_t> clocks, const std::string& file);

 private:
  std::uint64_t interval_ = 1;
  bool adaptive_ = false;
  std::vector<std::uint64_t> clocks_;  // #kept frames, ascending
};

}  // namespace pd
