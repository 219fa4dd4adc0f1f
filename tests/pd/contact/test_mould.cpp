// The mould's penalty contact (libpd/include/pd/mould.hpp): normal force, and the stick spring
// of its friction, which must persist from step to step while a point stays in touch.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pd/mould.hpp"

namespace {

// One point pressed into the floor by g, sliding along x at speed u: after n steps in touch the
// stick spring is k u Δt n (below the cap μN), then μN. Evaluated on the candidate list that
// the rigid packing uses.
TEST(MouldContact, StickSpringGrowsWithTheSlipUntilCoulomb) {
  const double k = 2e5, m = 0.01, r = 1e-3, g = 1e-5, u = 1e-3, dt = 1e-5;
  pd::MouldContactOptions opt;
  opt.friction = 0.5;
  opt.damping_ratio = 0;
  pd::MouldContact mould(pd::Mould{0.05, 0.0}, opt, std::vector<double>{k}, std::vector<double>{m});
  const std::vector<double> y{0, 0, r - g}, v{u, 0, 0}, radius{r};
  const std::vector<std::uint32_t> list{0};
  const double N = k * g, spring_per_step = k * u * dt;
  const int n_stick = static_cast<int>(opt.friction * N / spring_per_step);  // 100 steps
  ASSERT_GT(n_stick, 10);
  for (int n = 1; n <= n_stick + 20; ++n) {
    mould.evaluate(y, v, radius, dt, list);
    const double expected = std::min(n * spring_per_step, opt.friction * N);
    // Sums of n equal terms: a few ulps.
    ASSERT_NEAR(mould.force()[0], -expected, 1e-12 * opt.friction * N) << "step " << n;
    ASSERT_NEAR(mould.force()[2], N, 1e-12 * N);
  }
  // Out of touch, the spring goes: back in touch it starts again from one step's slip.
  const std::vector<double> y_off{0, 0, 2 * r};
  mould.evaluate(y_off, v, radius, dt, list);
  EXPECT_EQ(mould.force()[0], 0.0);
  mould.evaluate(y, v, radius, dt, list);
  EXPECT_NEAR(mould.force()[0], -spring_per_step, 1e-12 * spring_per_step);
}

}  // namespace
