// SpeedRamp (pd/prescribed_motion.hpp): the platens' speed, its start and the rate schedule's
// change of speed, against closed forms and their integral.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "geom/error.hpp"
#include "pd/prescribed_motion.hpp"

namespace {

// ∫ₐᵇ f by composite Simpson on n (even) panels: exact for the cubic-free parts, and for the
// half-cosines to ≈ (b − a)⁵/n⁴ · max|f⁗|/180, far below the tolerances below at n = 20,000.
double simpson(const std::function<double(double)>& f, double a, double b, int n = 20000) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int k = 1; k < n; ++k) s += (k % 2 ? 4.0 : 2.0) * f(a + k * h);
  return s * h / 3.0;
}

TEST(SpeedRamp, StartIsTheHalfCosineAndDistanceItsIntegral) {
  const pd::SpeedRamp r{0.4, 2e-4};
  EXPECT_EQ(r.velocity(-1e-6), 0.0);
  EXPECT_EQ(r.distance(0.0), 0.0);
  // v(t_r/2) = v₀/2; v = v₀ from t_r on; d = v₀ (t − t_r/2) then.
  EXPECT_NEAR(r.velocity(1e-4), 0.2, 1e-15);
  EXPECT_EQ(r.velocity(3e-4), 0.4);
  EXPECT_NEAR(r.distance(5e-4), 0.4 * (5e-4 - 1e-4), 1e-18);
  for (double t : {5e-5, 1.5e-4, 2e-4, 7e-4})
    EXPECT_NEAR(r.distance(t), simpson([&](double s) { return r.velocity(s); }, 0, t), 1e-12 * r.distance(t)) << t;
}

// The rate schedule's slow-down from 4 v₀ to v₀, once after the start and once inside it: the
// speed is continuous at both ends of the change and reaches v_f, and the distance stays the
// integral of the speed (tolerance 1e-10 relative: Simpson's error here is below 1e-13).
TEST(SpeedRamp, ChangeOfSpeedIsContinuousAndDistanceItsIntegral) {
  for (const double tc : {5e-4, 1.2e-4}) {
    pd::SpeedRamp r{0.4, 2e-4};
    const pd::SpeedRamp start = r;
    r.change_speed(tc, 0.25, 8e-5);
    const double td = r.change_time;
    EXPECT_EQ(r.velocity(tc), start.velocity(tc)) << tc;
    EXPECT_EQ(r.distance(tc), start.distance(tc)) << tc;
    EXPECT_NEAR(r.velocity(tc + 1e-12), start.velocity(tc), 1e-6) << tc;
    EXPECT_NEAR(r.velocity(tc + 0.5 * td), 0.5 * (start.velocity(tc) + 0.1), 1e-12) << tc;
    EXPECT_NEAR(r.velocity(tc + td - 1e-12), 0.1, 1e-9) << tc;
    EXPECT_NEAR(r.velocity(tc + td), 0.1, 1e-15);
    EXPECT_EQ(r.velocity(tc + 1.0), 0.1);
    for (double t : {tc + 0.3 * td, tc + td, tc + 3 * td}) {
      const double d = simpson([&](double s) { return r.velocity(s); }, 0, t);
      EXPECT_NEAR(r.distance(t), d, 1e-10 * d) << tc << " " << t;
    }
    // After the change: v_f a line, from the distance at its end.
    EXPECT_NEAR(r.distance(tc + td + 1e-3) - r.distance(tc + td), 0.1 * 1e-3, 1e-15) << tc;
  }
}

TEST(SpeedRamp, PrescribedMotionRefusesABadChange) {
  pd::PrescribedMotion m({0, 1}, {0, 0, -1}, pd::SpeedRamp{0.1, 1e-4});
  pd::SpeedRamp bad{0.1, 1e-4};
  bad.change_start = 1e-3;
  bad.change_time = -1;
  EXPECT_THROW(m.set_ramp(bad), geom::InputError);
  bad.change_time = 1e-5;
  bad.final_speed = NAN;
  EXPECT_THROW(m.set_ramp(bad), geom::InputError);
  bad.final_speed = 0.05;
  m.set_ramp(bad);
  EXPECT_NEAR(m.velocity(2e-3)[2], -0.05, 1e-15);
}

}  // namespace
