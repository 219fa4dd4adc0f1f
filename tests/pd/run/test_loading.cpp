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

}  // namespace
