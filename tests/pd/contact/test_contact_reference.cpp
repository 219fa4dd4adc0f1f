// The two rules that keep a sample from starting in contact: contact radii reduced for pairs
// of different bodies closer than touching (touch_free_radii), and points removed where two
// bodies' points nearly coincide (thin_close_points).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "geom/error.hpp"
#include "pd/model.hpp"
#include "pd/thin_close_points.hpp"
#include "pd/touch_free_radii.hpp"

namespace {

TEST(TouchFreeRadii, ShrinksOnlyPairsOfDifferentBodiesCloserThanTouching) {
  // Points 0 (body 0) and 1 (body 1) are 0.6 apart with r = 0.5: they would start with an
  // overlap of 0.4, so both get 0.3 and just touch. Point 2 (body 0) is 0.6 from point 0 but
  // in its own body: unchanged. Point 3 (body 1) is as close to 2 but not on the surface.
  // Point 4 (body 2) is 1.2 from point 1: farther than touching, unchanged.
  const std::vector<double> x{0, 0, 0, 0.6, 0, 0, -0.6, 0, 0, -0.6, 0.6, 0, 1.8, 0, 0};
  const std::vector<double> r{0.5, 0.5, 0.5, 0.5, 0.5};
  const std::vector<int> body{0, 1, 0, 1, 2};
  const std::vector<std::uint8_t> surface{1, 1, 1, 0, 1};
  const auto out = pd::touch_free_radii(x, r, body, surface);
  EXPECT_DOUBLE_EQ(out[0], 0.3);
  EXPECT_DOUBLE_EQ(out[1], 0.3);
  EXPECT_DOUBLE_EQ(out[2], 0.5);
  EXPECT_DOUBLE_EQ(out[3], 0.5);
  EXPECT_DOUBLE_EQ(out[4], 0.5);
}

TEST(TouchFreeRadii, CoincidentPointsKeepTheFloor) {
  const std::vector<double> x{0, 0, 0, 0, 0, 0};
  const std::vector<double> r{1.0, 2.0};
  const std::vector<int> body{0, 1};
  const std::vector<std::uint8_t> surface{1, 1};
  const auto out = pd::touch_free_radii(x, r, body, surface, 0.01);
  EXPECT_DOUBLE_EQ(out[0], 0.01);
  EXPECT_DOUBLE_EQ(out[1], 0.02);
}

pd::Model two_rows() {
  // Body 0: points at x = 0, 1, 2; body 1: at 2.1, 3.1; body 2: one point at 2.05.
  pd::Model m;
  for (double xi : {0.0, 1.0, 2.0, 2.1, 3.1, 2.05}) m.points.x.insert(m.points.x.end(), {xi, 0, 0});
  m.points.volume = {1, 1, 1, 2, 2, 4};
  m.points.radius.assign(6, 0.5);
  m.points.body = {0, 0, 0, 1, 1, 2};
  m.points.surface.assign(6, 1);
  m.points.normal.assign(18, 0.0);
  m.bodies.kind = {0, 0, 1};
  m.bodies.material = {0, 0, 0};
  m.bodies.name = {"a", "b", "c"};
  m.bodies.surface.resize(3);
  m.bodies.volume_correction = {1, 1, 1};
  return m;
}

TEST(ThinClosePoints, RemovesTheLaterBodysPointAndKeepsEachBodysVolume) {
  pd::Model m = two_rows();
  // Gap 0.5: 2.0–2.1 (bodies 0, 1) → body 1 loses 2.1; 2.0–2.05 and 2.1–2.05 → body 2 would
  // lose its only point, so it keeps it.
  EXPECT_EQ(pd::thin_close_points(m, 0.5), 1u);
  ASSERT_EQ(m.points.size(), 5u);
  const std::vector<double> expect_x{0.0, 1.0, 2.0, 3.1, 2.05};
  const std::vector<int> expect_body{0, 0, 0, 1, 2};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(m.points.x[3 * i], expect_x[i]);
    EXPECT_EQ(m.points.body[i], expect_body[i]);
  }
  // Body 1 had 4 in two points: its remaining point carries all of it, and the correction
  // factor records the scaling.
  EXPECT_DOUBLE_EQ(m.points.volume[3], 4.0);
  EXPECT_DOUBLE_EQ(m.bodies.volume_correction[1], 2.0);
  EXPECT_DOUBLE_EQ(m.bodies.volume_correction[0], 1.0);
  const double total = std::accumulate(m.points.volume.begin(), m.points.volume.end(), 0.0);
  EXPECT_DOUBLE_EQ(total, 3 + 4 + 4);
}

TEST(ThinClosePoints, ZeroGapChangesNothingAndBadGapsAreNamed) {
  pd::Model m = two_rows();
  EXPECT_EQ(pd::thin_close_points(m, 0.0), 0u);
  EXPECT_EQ(m.points.size(), 6u);
  EXPECT_THROW(pd::thin_close_points(m, -1.0), geom::InputError);
  EXPECT_THROW(pd::thin_close_points(m, NAN), geom::InputError);
}

}  // namespace
