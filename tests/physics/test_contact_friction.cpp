// A block on a platen under gravity (issue "contact" item 5): at rest the contact force is
// the weight; on a plane tilted by θ with μ = 0.5 it sticks at 20° and slides with
// a = g (sin θ − μ cos θ) at 35°. The plane is tilted by tilting gravity, so that the two
// lattices stay aligned and the block's contact face keeps its exact normal.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "contact_fixtures.hpp"
#include "pd/contact_force.hpp"
#include "pd/prescribed_motion.hpp"
#include "pd_fixtures.hpp"

namespace {

constexpr double kH = 1e-3;  // point spacing [m]

/// A 6 × 6 × 4 cement block (h = 1 mm) resting, just touching, on a 12 × 12 × 2 platen held
/// fixed; gravity and mass damping on the block, both adjustable while running.
struct BlockOnPlaten {
  std::unique_ptr<pd::Simulation> sim;
  std::shared_ptr<pd::ContactForce> contact;
  std::shared_ptr<test::Gravity> gravity;
  std::shared_ptr<test::MassDamping> damping;
  int block = -1, platen = -1;

  explicit BlockOnPlaten(double mu, pd::ContactStepBound bound = pd::ContactStepBound::estimate) {
    test::ModelBuilder mb;
    pd::Material plate = pd::default_material("platen");
    plate.horizon = 3 * kH;
    platen = mb.add(test::lattice_block(12, 12, 2, kH, {-6 * kH, -6 * kH, -2 * kH}), plate, pd::BodyKind::platen);
    block = mb.add(test::lattice_block(6, 6, 4, kH, {-3 * kH, -3 * kH, 0.0}), test::cement(3 * kH, 0.0),
                   pd::BodyKind::rock);
    pd::SolverOptions so;
    so.precision = pd::Precision::double_precision;
    // Plain LPS: in a block four points thick the affine correction lowers the bonds' stable
    // step below the contact's, and the measured bound this file tests would never act.
    so.surface_correction = pd::SurfaceCorrection::none;
    sim = std::make_unique<pd::Simulation>(mb.m, so);
    pd::ContactOptions co;
    co.friction = mu;
    co.step_bound = bound;
    contact = std::make_shared<pd::ContactForce>(*sim, co);
    gravity = std::make_shared<test::Gravity>(std::array<double, 3>{0, 0, 0}, std::vector<int>{block});
    damping = std::make_shared<test::MassDamping>(0.0, std::vector<int>{block});
    sim->add_external_force(contact);
    sim->add_external_force(gravity);
    sim->add_external_force(damping);
    std::vector<std::uint32_t> grip;
    for (std::size_t i = 0; i < sim->points().size(); ++i)
      if (sim->points().body[i] == platen) grip.push_back(static_cast<std::uint32_t>(i));
    sim->add_prescribed_motion(std::make_shared<pd::PrescribedMotion>(grip, std::array<double, 3>{0, 0, 1}, pd::SpeedRamp{}));
  }
  double weight(double g) const { return test::body_mass(*sim, block) * g; }
  std::array<double, 3> block_force() const {
    const auto F = contact->body_force();
    return {F[3 * block], F[3 * block + 1], F[3 * block + 2]};
  }
  std::array<double, 3> block_velocity() const {
    const auto p = test::momentum(*sim, block);
    const double m = test::body_mass(*sim, block);
    return {p[0] / m, p[1] / m, p[2] / m};
  }
  void run(int steps) {
    for (int s = 0; s < steps; ++s) sim->step();
  }
};

// The block's bounce on its contact springs has a period of ~5 µs: α = 2e5 /s relaxes it
// within ~2000 steps (Δt ≈ 15 ns).
constexpr double kRelax = 2e5;

TEST(ContactFriction, BlockAtRestCarriesItsWeight) {
  test::ScopedThreads one(1);
  BlockOnPlaten b(0.5);
  const double g = 9.81;
  b.gravity->set({0, 0, -g});
  b.damping->set(kRelax);
  b.run(4000);
  const auto F = b.block_force();
  // At rest (the velocity left is below 1e-6 of the free-fall speed over the run) the contact
  // force balances the weight; 1 % is the bound, the residual is the damping of the
  // last bounce.
  EXPECT_LT(std::abs(b.block_velocity()[2]), 1e-6 * g * b.sim->state().time + 1e-12);
  EXPECT_NEAR(F[2] / b.weight(g), 1.0, 0.01);
  EXPECT_NEAR(F[0] / b.weight(g), 0.0, 1e-6);
  EXPECT_NEAR(F[1] / b.weight(g), 0.0, 1e-6);
  // Newton's third law: the platen feels the opposite force, to rounding.
  const auto Fp = b.contact->body_force();
  EXPECT_NEAR(Fp[3 * b.platen + 2], -F[2], 1e-12 * b.weight(g));
  // The whole bottom face (36 points) and the platen points under it touch.
  EXPECT_EQ(b.contact->model().stats().direct_contacts, 72u);
  RecordProperty("force_over_weight", std::to_string(F[2] / b.weight(g)));
}

// Settles the block under the normal component of gravity, then tilts gravity by θ about y
// and lets it go. Returns the block's mean acceleration along the slope over the second
// half of `steps` (and its slide over all of them).
struct Slide {
  double acceleration = 0;  // [m/s²]
  double distance = 0;      // [m]
};
Slide slide(double theta_deg, double g, int steps,
            pd::ContactStepBound bound = pd::ContactStepBound::estimate) {
  BlockOnPlaten b(0.5, bound);
  const double th = theta_deg * std::numbers::pi / 180;
  b.gravity->set({0, 0, -g * std::cos(th)});
  b.damping->set(kRelax);
  b.run(3000);
  b.damping->set(0);
  b.gravity->set({g * std::sin(th), 0, -g * std::cos(th)});
  const double x0 = test::mean_displacement(*b.sim, b.block)[0];
  b.run(steps / 2);
  const double t1 = b.sim->state().time, v1 = b.block_velocity()[0];
  b.run(steps - steps / 2);
  Slide s;
  s.acceleration = (b.block_velocity()[0] - v1) / (b.sim->state().time - t1);
  s.distance = test::mean_displacement(*b.sim, b.block)[0] - x0;
  return s;
}

TEST(ContactFriction, BlockSlidesOnlyBeyondTheFrictionAngle) {
  test::ScopedThreads one(1);
  const double g = 9.81, mu = 0.5;
  // 20° < atan 0.5 = 26.6°: the stick springs hold it. It creeps only by their elastic
  // stretch, far below a point spacing.
  const Slide stick = slide(20, g, 4000);
  EXPECT_LT(std::abs(stick.distance), 1e-6 * kH);
  EXPECT_LT(std::abs(stick.acceleration), 0.01 * g);
  // 35°: Coulomb sliding, a = g (sin θ − μ cos θ) within 5 %.
  const double th = 35 * std::numbers::pi / 180;
  const Slide s = slide(35, g, 4000);
  const double expected = g * (std::sin(th) - mu * std::cos(th));
  EXPECT_NEAR(s.acceleration / expected, 1.0, 0.05);
  EXPECT_GT(s.distance, 0.0);
  RecordProperty("acceleration_ratio_35deg", std::to_string(s.acceleration / expected));
  RecordProperty("creep_20deg_over_h", std::to_string(stick.distance / kH));
}

// The same two checks with Δt from the contacts engaged at each step (ContactStepBound::
// measured) instead of the static estimate: the larger step keeps the statics and the
// Coulomb slide, to the same tolerances.
TEST(ContactFriction, MeasuredStepBoundKeepsRestAndSlide) {
  test::ScopedThreads one(1);
  const double g = 9.81, mu = 0.5;
  BlockOnPlaten est(mu), b(mu, pd::ContactStepBound::measured);
  b.gravity->set({0, 0, -g});
  b.damping->set(kRelax);
  b.run(4000);
  EXPECT_GT(b.sim->time_step_changes(), 0u);
  EXPECT_GT(b.sim->time_step(), 1.3 * est.sim->time_step());
  EXPECT_NEAR(b.block_force()[2] / b.weight(g), 1.0, 0.01);
  EXPECT_EQ(b.contact->model().stats().direct_contacts, 72u);
  const double th = 35 * std::numbers::pi / 180;
  const Slide s = slide(35, g, 4000, pd::ContactStepBound::measured);
  EXPECT_NEAR(s.acceleration / (g * (std::sin(th) - mu * std::cos(th))), 1.0, 0.05);
  RecordProperty("step_over_estimate", std::to_string(b.sim->time_step() / est.sim->time_step()));
}

}  // namespace
