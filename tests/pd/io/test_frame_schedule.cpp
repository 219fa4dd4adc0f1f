// pdsolve's frame schedule (pd/frame_schedule.hpp): a fixed --output-every keeps its steps; the
// adaptive default keeps K + 1 to 2K frames at equal steps over whatever the run reaches, and
// a schedule restored from its checkpoint state continues as the uninterrupted one.
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "geom/error.hpp"
#include "pd/frame_schedule.hpp"

namespace {

constexpr std::uint64_t K = pd::FrameSchedule::kMinIntervals;

// Runs `s` over the clocks 0..last, as pdsolve does (a frame after each due step), and
// returns the clocks of the frames kept (dropped ones removed where add() says).
std::vector<std::uint64_t> run(pd::FrameSchedule& s, std::uint64_t from, std::uint64_t last,
                               std::vector<std::uint64_t> kept = {}) {
  for (std::uint64_t c = from; c <= last; ++c) {
    if (!s.due(c)) continue;
    kept.push_back(c);
    const std::vector<std::size_t> drop = s.add(c);
    for (std::size_t j = drop.size(); j-- > 0;) kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(drop[j]));
  }
  return kept;
}

}  // namespace

TEST(FrameSchedule, FixedIntervalKeepsEveryFrame) {
  pd::FrameSchedule s(150, 20);
  EXPECT_FALSE(s.adaptive());
  const std::vector<std::uint64_t> kept = run(s, 0, 100000);
  ASSERT_EQ(kept.size(), 100000u / 150 + 1);
  for (std::size_t k = 0; k < kept.size(); ++k) EXPECT_EQ(kept[k], 150 * k);
  EXPECT_TRUE(s.clocks().empty());  // a fixed schedule keeps no list (no checkpoint state)
}

// Wherever the run stops past K first intervals, its frames are K + 1 to 2K, at equal steps
// from 0, the last within one interval of the end, the interval a power of 2 times the first.
TEST(FrameSchedule, AdaptiveSpreadsFramesOverTheStepsReached) {
  const std::uint64_t first = 20;
  for (std::uint64_t last : std::initializer_list<std::uint64_t>{K * first, 999, 2000, 4321, 65535, 1000000}) {
    pd::FrameSchedule s(0, first);
    const std::vector<std::uint64_t> kept = run(s, 0, last);
    SCOPED_TRACE("last step " + std::to_string(last));
    EXPECT_EQ(kept, s.clocks());
    EXPECT_GE(kept.size(), K + 1);
    EXPECT_LE(kept.size(), 2 * K);
    const std::uint64_t i = s.interval();
    EXPECT_EQ(i % first, 0u);
    EXPECT_EQ((i / first) & (i / first - 1), 0u) << "interval " << i << " is not 2^j x " << first;
    for (std::size_t k = 0; k < kept.size(); ++k) EXPECT_EQ(kept[k], i * k);
    EXPECT_GT(kept.back() + i, last);
  }
}

TEST(FrameSchedule, AdaptiveDropsOnlyWhenTwoKIntervalsAreReached) {
  pd::FrameSchedule s(0, 5);
  for (std::uint64_t k = 0; k < 2 * K; ++k) EXPECT_TRUE(s.add(5 * k).empty()) << k;
  const std::vector<std::size_t> drop = s.add(5 * 2 * K);
  ASSERT_EQ(drop.size(), K);
  for (std::size_t j = 0; j < drop.size(); ++j) EXPECT_EQ(drop[j], 2 * j + 1);  // the odd multiples
  EXPECT_EQ(s.interval(), 10u);
  EXPECT_EQ(s.clocks().size(), K + 1);
  EXPECT_EQ(s.clocks().back(), 5 * 2 * K);  // the newest frame stays
  EXPECT_THROW(s.add(5 * 2 * K + 5), geom::InputError);  // not due at the doubled interval
}

// A schedule restored from the (interval, clocks) a checkpoint holds goes on as the
// uninterrupted one, whether the checkpoint fell just before a doubling or after one.
TEST(FrameSchedule, RestoredScheduleContinuesTheUninterruptedOne) {
  pd::FrameSchedule whole(0, 20);
  const std::vector<std::uint64_t> want = run(whole, 0, 5000);
  for (std::uint64_t stop : std::initializer_list<std::uint64_t>{619, 620, 640, 641, 1999}) {
    pd::FrameSchedule first(0, 20);
    const std::vector<std::uint64_t> before = run(first, 0, stop);
    pd::FrameSchedule again(0, 20);
    again.restore(first.interval(), first.clocks(), "ck.h5");
    EXPECT_EQ(run(again, stop + 1, 5000, before), want) << "checkpoint after step " << stop;
    EXPECT_EQ(again.interval(), whole.interval());
  }
}

TEST(FrameSchedule, RestoreRefusesAStateItCouldNotHaveWritten) {
  pd::FrameSchedule s(0, 20);
  EXPECT_THROW(s.restore(20, {0, 20, 60}, "ck.h5"), geom::InputError);  // a gap
  EXPECT_THROW(s.restore(0, {0}, "ck.h5"), geom::InputError);
  EXPECT_THROW(s.restore(20, std::vector<std::uint64_t>(2 * K + 1, 0), "ck.h5"), geom::InputError);
  pd::FrameSchedule fixed(100, 20);
  EXPECT_THROW(fixed.restore(20, {0, 20}, "ck.h5"), geom::InputError);
  EXPECT_THROW(pd::FrameSchedule(0, 0), geom::InputError);
}
