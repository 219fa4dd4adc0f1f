// Rigid platens: ramp, penalty contact, stick–slip friction, stable step (issue item 4).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

#include "../physics/pd_fixtures.hpp"
#include "geom/error.hpp"
#include "pd/platens.hpp"
#include "pd/simulation.hpp"

namespace {

// One cement point (h = 2 mm, r = 1 mm) resting on the bottom platen at z = 0; the top
// platen is far above. No bonds: only the platens act on it.
pd::Model single_point() {
  const double h = 2e-3;
  pd::Model m = test::one_body_model({0, 0, h / 2}, h, test::cement(3 * h));
  pd::SampleInfo s;
  s.platen_mode = "rigid";
  s.platen_bottom = 0;
  s.platen_top = 0.1;
  s.diameter = 0.05;
  s.height = 0.1;
  m.sample = s;
  return m;
}

TEST(RigidPlatens, HalfCosineRampIsSmoothAndReachesTheSpeed) {
  const pd::Model m = single_point();
  pd::Simulation sim(m);
  pd::RigidPlatenOptions o = pd::rigid_platen_options(*m.sample);
  o.strain_rate = 0.01;
  o.ramp_time = 1e-3;
  pd::RigidPlatens p(sim, o);
  const double v0 = 0.01 * 0.1, tr = 1e-3;
  EXPECT_EQ(p.speed(0), 0.0);
  EXPECT_NEAR(p.speed(tr / 2), v0 / 2, 1e-15);
  EXPECT_NEAR(p.speed(tr), v0, 1e-15);
  EXPECT_NEAR(p.approach(tr), v0 * tr / 2, 1e-15);
  EXPECT_NEAR(p.approach(3 * tr), v0 * 2.5 * tr, 1e-15);
  // approach' = speed (central differences), including across the end of the ramp.
  for (double t : {0.1 * tr, 0.5 * tr, 0.999 * tr, 1.001 * tr, 2 * tr}) {
    const double d = 1e-9;
    EXPECT_NEAR((p.approach(t + d) - p.approach(t - d)) / (2 * d), p.speed(t), 1e-9 * v0);
  }
  // Automatic ramp: 10 transit times H₀ sqrt(ρ/E).
  o.ramp_time = -1;
  pd::RigidPlatens q(sim, o);
  EXPECT_NEAR(q.ramp_time(), 10 * 0.1 * std::sqrt(2300 / 20e9), 1e-12);
  EXPECT_DOUBLE_EQ(q.area(), std::numbers::pi * 0.05 * 0.05 / 4);
}

TEST(RigidPlatens, PenaltyForceStickSlipFrictionAndTimeStep) {
  const pd::Model m = single_point();
  const double h = 2e-3, r = 1e-3, V = h * h * h, E = 20e9;
  const double k = E * h * h / r;  // α = 1: the column between point and platen face
  pd::Simulation sim(m);
  auto p = std::make_shared<pd::RigidPlatens>(sim, pd::rigid_platen_options(*m.sample));
  sim.add_external_force(p);
  // The lone point has no bonds: its stable step comes from the penalty alone.
  EXPECT_NEAR(sim.stable_time_step(), std::sqrt(2 * 2300 / (k / V)), 1e-12 * sim.stable_time_step());
  // Without bonds the bonds' own estimate is unbounded: the platen sets the step.
  EXPECT_EQ(sim.bonds_only_time_step(), std::numeric_limits<double>::infinity());
  const double overlap = 1e-6;
  sim.set_displacement(std::vector<double>{0, 0, -overlap});
  sim.compute_forces();
  EXPECT_NEAR(sim.external_force_density()[2] * V, k * overlap, 1e-9 * k * overlap);
  EXPECT_NEAR(p->reading().bottom_force, k * overlap, 1e-9 * k * overlap);
  EXPECT_EQ(p->reading().top_force, 0.0);
  EXPECT_EQ(p->reading().contacts, 1u);
  EXPECT_EQ(p->reading().unexpected_contacts, 0u);
  // Sliding along x at 1 m/s: the stick spring grows by k·v·dt per evaluation until it
  // reaches μ F_n = 0.5 k·overlap, then it slides at that force, opposing the motion.
  sim.set_velocity(std::vector<double>{1.0, 0, 0});
  std::vector<double> f(3, 0.0);
  const double dt = 1e-9;
  p->add_forces(sim, {0.0, dt}, f);
  EXPECT_NEAR(p->history()[0], -k * dt, 1e-9 * k * dt);
  for (int s = 0; s < 2000; ++s) p->add_forces(sim, {0.0, dt}, f);
  EXPECT_NEAR(p->history()[0], -0.5 * k * overlap, 1e-9 * k * overlap);
  EXPECT_EQ(p->history()[1], 0.0);
  EXPECT_EQ(p->history()[2], 0.0);
  // A re-evaluation of the same configuration (dt = 0) leaves the history alone.
  const double before = p->history()[0];
  p->add_forces(sim, {0.0, 0.0}, f);
  EXPECT_EQ(p->history()[0], before);
  // Lifted off: no force, the spring resets.
  sim.set_displacement(std::vector<double>{0, 0, 1e-4});
  p->add_forces(sim, {0.0, dt}, f);
  EXPECT_EQ(p->reading().contacts, 0u);
  EXPECT_EQ(p->history()[0], 0.0);
}

TEST(RigidPlatens, FrictionlessAndTopPlatenMovesDown) {
  const pd::Model m = single_point();
  pd::Simulation sim(m);
  pd::RigidPlatenOptions o = pd::rigid_platen_options(*m.sample);
  o.friction = 0;
  o.top = 2e-3;  // top face just above the point (z = 1 mm, r = 1 mm): touching
  o.ramp_time = 0;
  o.strain_rate = 1.0;
  pd::RigidPlatens p(sim, o);
  sim.set_velocity(std::vector<double>{1.0, 0, 0});
  std::vector<double> f(3, 0.0);
  p.add_forces(sim, {1e-6, 1e-9}, f);  // the top has moved down by ε̇ H₀ t = 2e-9 m
  EXPECT_EQ(p.history()[0], 0.0);
  EXPECT_NEAR(p.reading().top_force, 20e9 * 4e-6 / 1e-3 * 2e-9, 1e-6);
  EXPECT_EQ(p.reading().bottom_force, 0.0);  // exactly touching the bottom: no overlap
  EXPECT_LT(f[2], 0.0);
}

TEST(RigidPlatens, RejectBadOptions) {
  const pd::Model m = single_point();
  pd::Simulation sim(m);
  pd::RigidPlatenOptions o = pd::rigid_platen_options(*m.sample);
  auto bad = [&](auto change) {
    pd::RigidPlatenOptions b = o;
    change(b);
    EXPECT_THROW(pd::RigidPlatens(sim, b), geom::InputError);
  };
  bad([](auto& b) { b.axis = {0, 0, 0}; });
  bad([](auto& b) { b.top = b.bottom; });
  bad([](auto& b) { b.diameter = -1; });
  bad([](auto& b) { b.strain_rate = std::nan(""); });
  bad([](auto& b) { b.friction = -0.1; });
  bad([](auto& b) { b.penalty_factor = 0; });
  pd::SampleInfo s = *m.sample;
  s.platen_mode = "body";
  EXPECT_THROW(pd::rigid_platen_options(s), geom::InputError);
}

}  // namespace
