// UniaxialTest: measurements and stopping rules (issue item 4).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "../physics/pd_fixtures.hpp"
#include "pd/loading.hpp"
#include "pd/platens.hpp"
#include "pd/simulation.hpp"

namespace {

struct Rig {
  pd::Model model = test::cylinder_sample(0.05, 0.1, 5e-3, test::cement(15e-3));
  std::unique_ptr<pd::Simulation> sim;
  std::shared_ptr<pd::RigidPlatens> platens;
  std::unique_ptr<pd::UniaxialTest> test;
  explicit Rig(const pd::UniaxialOptions& uo) {
    pd::SolverOptions opt;
    opt.damage = false;
    sim = std::make_unique<pd::Simulation>(model, opt);
    pd::RigidPlatenOptions po = pd::rigid_platen_options(*model.sample);
    po.strain_rate = 2.0;
    po.ramp_time = 2e-5;
    platens = std::make_shared<pd::RigidPlatens>(*sim, po);
    test = std::make_unique<pd::UniaxialTest>(*sim, platens, uo);
  }
};

TEST(UniaxialTest, StopsAtMaxStrainMaxStepsOrByTheObserver) {
  test::ScopedThreads threads(1);
  {
    pd::UniaxialOptions uo;
    uo.max_strain = 1e-4;
    uo.history_every = 7;
    Rig r(uo);
    std::uint64_t calls = 0, last_step = 0;
    pd::Measurement last;
    EXPECT_EQ(r.test->run([&](const pd::Measurement& m) {
      ++calls;
      last_step = m.step;
      last = m;
      EXPECT_TRUE(m.step % 7 == 0 || m.strain >= 1e-4);
      return true;
    }), pd::StopReason::max_strain);
    const std::uint64_t steps = r.sim->state().step;
    EXPECT_EQ(last_step, steps);  // the last step is always reported
    EXPECT_EQ(calls, steps / 7 + (steps % 7 ? 1 : 0));
    EXPECT_GE(last.strain, 1e-4);
    EXPECT_LT(r.platens->approach((steps - 1) * r.sim->time_step()) / 0.1, 1e-4);
    // σ = mean platen reaction / (π D²/4); both platens carry load; points touch them.
    EXPECT_DOUBLE_EQ(last.stress, 0.5 * (last.top_force + last.bottom_force) / (std::numbers::pi * 0.05 * 0.05 / 4));
    EXPECT_GT(last.top_force, 0.0);
    EXPECT_GT(last.bottom_force, 0.0);
    EXPECT_GT(last.contacts, 0u);
    EXPECT_GT(last.elastic_energy, 0.0);
    EXPECT_GT(last.kinetic_energy, 0.0);
    EXPECT_EQ(r.platens->reading().unexpected_contacts, 0u);
  }
  {
    pd::UniaxialOptions uo;
    uo.max_steps = 20;
    Rig r(uo);
    EXPECT_EQ(r.test->run(), pd::StopReason::max_steps);
    EXPECT_EQ(r.sim->state().step, 20u);
  }
  {
    pd::UniaxialOptions uo;
    uo.history_every = 1;
    Rig r(uo);
    EXPECT_EQ(r.test->run([](const pd::Measurement& m) { return m.step < 12; }), pd::StopReason::observer);
    EXPECT_EQ(r.sim->state().step, 12u);
    // Without damage the post-peak rule never fires, whatever the stress does.
    EXPECT_FALSE(r.sim->options().damage);
  }
}

// The rate schedule (RateSchedule): the cylinder with damage loads at 4 × ε̇ until the step at
// which the first share of its bonds is broken, then the platen slows to ε̇ over the slow-down
// time; a test restored from that state (a checkpoint) moves its platen the same way.
TEST(UniaxialTest, RateScheduleSlowsDownWhenTheBondsStartToBreak) {
  test::ScopedThreads threads(1);
  pd::Model model = test::cylinder_sample(0.05, 0.1, 5e-3, test::cement(15e-3, 1e-3));
  const auto make = [&](pd::Simulation& sim) {
    pd::RigidPlatenOptions po = pd::rigid_platen_options(*model.sample);
    po.strain_rate = 4 * 2.0;  // as pdsolve builds it: fast_factor × ε̇
    return std::make_shared<pd::RigidPlatens>(sim, po);
  };
  pd::UniaxialOptions uo;
  uo.max_strain = 5e-3;
  uo.history_every = 1;
  uo.rate_schedule.fast_factor = 4;
  uo.rate_schedule.slow_at_broken = 1e-4;
  uo.rate_schedule.slow_down_time = 2e-5;
  pd::Simulation sim(model, pd::SolverOptions{});
  auto platens = make(sim);
  pd::UniaxialTest test(sim, platens, uo);
  const double threshold = std::ceil(1e-4 * 0.5 * static_cast<double>(sim.bonds().size()));
  std::size_t broken_before = 0;
  bool checked = false;
  test.run([&](const pd::Measurement& m) {
    const double slowed = test.state().slowed_at;
    if (!std::isfinite(slowed)) {
      EXPECT_LT(static_cast<double>(m.broken_bonds), threshold) << m.step;
    } else if (!checked) {
      // The first row after the slow-down began: this step broke the threshold's bond.
      EXPECT_EQ(slowed, m.time);
      EXPECT_GE(static_cast<double>(m.broken_bonds), threshold);
      EXPECT_LT(static_cast<double>(broken_before), threshold);
      checked = true;
    }
    broken_before = m.broken_bonds;
    return true;
  });
  ASSERT_TRUE(checked) << "no bond broke: the schedule is untested";
  const double tc = test.state().slowed_at, v0 = 2.0 * 0.1;
  EXPECT_NEAR(platens->speed(tc), 4 * v0, 1e-12);
  EXPECT_NEAR(platens->speed(tc + 2e-5), v0, 1e-12);
  EXPECT_GT(platens->speed(tc + 1e-5), v0);
  EXPECT_LT(platens->speed(tc + 1e-5), 4 * v0);

  pd::Simulation again(model, pd::SolverOptions{});
  auto restored_platens = make(again);
  pd::UniaxialTest restored(again, restored_platens, uo);
  restored.restore(test.state());
  for (double t : {0.5 * tc, tc, tc + 1e-5, tc + 1e-4})
    EXPECT_EQ(restored_platens->approach(t), platens->approach(t)) << t;
}

}  // namespace
