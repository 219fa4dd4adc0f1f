// Two elastic balls colliding head-on (issue "contact" item 5): total linear momentum, kinetic
// energy after the rebound without damping, and the penetration at the paper's s = 550 MN/m.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "contact_fixtures.hpp"
#include "pd/contact_force.hpp"
#include "pd_fixtures.hpp"

namespace {

struct CollisionResult {
  double ke_before = 0, ke_after = 0;
  double momentum_scale = 0;   // |p_a| + |p_b| before [kg m/s]
  double momentum_error = 0;   // max over steps of |Σp(t) − Σp(0)| [kg m/s]
  double max_penetration = 0;  // max over steps of r_i + r_j* − d [m]
  double point_radius = 0;
  double translational_restitution = 0;  // −p_a,x after / p_a,x before
  std::uint64_t steps = 0, searches = 0;
  double time_step = 0, initial_time_step = 0;
  double added_mass_fraction = 0;
  std::size_t mass_scaled_points = 0;
};

// Balls of radius 5 mm sampled on shells of spacing h = 1 mm (≈ 520 points each, a smooth
// contact surface), cement (E 20 GPa), unbreakable, 1 µm apart, approaching at 1 m/s.
// Double-precision bond records: the float records' rounding breaks the PD bonds' own
// momentum balance at ~1e-9 (the weights βV_j are rounded differently in the two rows).
// With `mass_scaling`, the contact bounds the step by its engaged springs and the touching
// points take the inertia to keep the first Δt (no cap).
CollisionResult collide(double zeta, double mu, bool mass_scaling = false) {
  test::ScopedThreads one(1);
  const double h = 1e-3, R = 5e-3, gap = 1e-6;
  pd::Material m = test::cement(3 * h, 0.0);
  test::ModelBuilder mb;
  const int a = mb.add(test::shell_ball(R, h, {-R - gap / 2, 0, 0}), m, pd::BodyKind::rock);
  mb.add(test::shell_ball(R, h, {R + gap / 2, 0, 0}), m, pd::BodyKind::rock);
  pd::SolverOptions so;
  so.precision = pd::Precision::double_precision;
  so.mass_scaling.enabled = mass_scaling;
  so.mass_scaling.max_added_mass = 1;
  pd::Simulation sim(mb.m, so);
  pd::ContactOptions co;
  if (mass_scaling) co.step_bound = pd::ContactStepBound::measured;
  co.damping_ratio = zeta;
  co.friction = mu;
  auto contact = std::make_shared<pd::ContactForce>(sim, co);
  sim.add_external_force(contact);
  std::vector<double> v(mb.m.points.x.size(), 0.0);
  for (std::size_t i = 0; i < mb.m.points.size(); ++i) v[3 * i] = mb.m.points.body[i] == a ? 0.5 : -0.5;
  sim.set_velocity(v);

  CollisionResult r;
  r.point_radius = 0.5 * h;
  r.ke_before = sim.kinetic_energy();
  const auto p0 = test::momentum(sim);
  const double pa0 = test::momentum(sim, a)[0];
  r.momentum_scale = 2 * std::abs(pa0);
  bool touched = false;
  int apart = 0;
  for (int s = 0; s < 20000 && apart < 1000; ++s) {
    sim.step();
    const pd::ContactStats& st = contact->model().stats();
    for (const pd::DirectContact& c : contact->model().contacts()) {
      const auto& P = sim.points();
      const auto& u = sim.state().u;
      double d2 = 0;
      for (int q = 0; q < 3; ++q) {
        const double dq = P.x[3 * c.point + q] + u[3 * c.point + q] - P.x[3 * c.partner + q] - u[3 * c.partner + q];
        d2 += dq * dq;
      }
      r.max_penetration = std::max(r.max_penetration, P.radius[c.point] + P.radius[c.partner] - std::sqrt(d2));
    }
    touched = touched || st.direct_contacts > 0;
    apart = touched && st.direct_contacts == 0 ? apart + 1 : 0;
    const auto p = test::momentum(sim);
    for (int q = 0; q < 3; ++q) r.momentum_error = std::max(r.momentum_error, std::abs(p[q] - p0[q]));
  }
  EXPECT_TRUE(touched);
  EXPECT_EQ(apart, 1000) << "the balls did not separate";
  r.ke_after = sim.kinetic_energy();
  r.translational_restitution = -test::momentum(sim, a)[0] / pa0;
  r.steps = sim.state().step;
  r.searches = contact->model().stats().searches;
  r.time_step = sim.time_step();
  r.initial_time_step = sim.initial_time_step();
  r.added_mass_fraction = sim.added_mass() / sim.model_mass();
  r.mass_scaled_points = sim.mass_scaled_points();
  return r;
}

TEST(ContactCollision, MomentumEnergyAndPenetrationOfTwoBalls) {
  const CollisionResult r = collide(0.0, 0.5);
  // Every contact term is an equal and opposite pair and the PD bonds are exact in double
  // precision with equal point volumes: only summation rounding remains.
  EXPECT_LT(r.momentum_error, 1e-12 * r.momentum_scale);
  // ζ = 0: the normal force conserves energy but for its direction (the normal of the
  // touching point, not the line between the points: measured error ≲ 1 % here; friction
  // dissipates a little), so the kinetic energy after the rebound, vibrations and spin
  // included, is within 2 % of the approach's.
  EXPECT_NEAR(r.ke_after / r.ke_before, 1.0, 0.02);
  EXPECT_GT(r.translational_restitution, 0.9);
  // s = 550 MN/m: the overlap of the touching points stays far below a tenth of their radius
  // (the contact is much stiffer than the balls, whose Hertz approach is ~17 µm here).
  EXPECT_LT(r.max_penetration, 0.1 * r.point_radius);
  EXPECT_GT(r.max_penetration, 0.0);
  // The candidate lists were built once: the balls moved less than the skin (0.25 mm).
  EXPECT_EQ(r.searches, 1u);
  RecordProperty("ke_ratio", std::to_string(r.ke_after / r.ke_before));
  RecordProperty("max_penetration_over_r", std::to_string(r.max_penetration / r.point_radius));
}

// Mass scaling (docs/solver.md §5) raises the inertia of the points as they touch, instead of
// lowering Δt, and keeps each point's momentum ρ'V v while doing so: the total momentum stays
// at the level of summation rounding, as without it (a scaling that kept v would add the
// added mass times the points' velocity to it).
TEST(ContactCollision, MassScalingKeepsMomentumEnergyAndTheStep) {
  const CollisionResult r = collide(0.0, 0.5, true);
  EXPECT_GT(r.mass_scaled_points, 0u);
  EXPECT_GT(r.added_mass_fraction, 0.0);
  EXPECT_EQ(r.time_step, r.initial_time_step);
  EXPECT_LT(r.momentum_error, 1e-12 * r.momentum_scale);
  // No energy from the heavier points: as without scaling, within 2 % (measured −0.2 %). The
  // scaled points' own safety factor (0.5) is what holds it: scaled to the solver's 0.7, this
  // impact gained 18 % (docs/solver.md §5).
  EXPECT_NEAR(r.ke_after / r.ke_before, 1.0, 0.02);
  EXPECT_GT(r.translational_restitution, 0.9);
  RecordProperty("added_mass_fraction", std::to_string(r.added_mass_fraction));
  RecordProperty("restitution", std::to_string(r.translational_restitution));
  RecordProperty("ke_ratio", std::to_string(r.ke_after / r.ke_before));
}

}  // namespace
