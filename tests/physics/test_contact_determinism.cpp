// Contact on 1 and 2 threads gives identical bits, and a snapshot → restore → continue gives
// the uninterrupted run's bits, friction springs included (issue "contact" item 5).
#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#include "contact_fixtures.hpp"
#include "pd/contact_force.hpp"
#include "pd/prescribed_motion.hpp"
#include "pd_fixtures.hpp"

namespace {

// A breakable cement block (12 × 12 × 8, h = 1 mm) thrown obliquely (2 m/s down, 2 m/s
// sideways) onto a 24 × 24 × 6 platen held fixed: 4608 points, so that the parallel loops
// run; the impact breaks bonds (repulsion across them), the block slides (friction springs
// and slip).
pd::Model impact_model() {
  const double h = 1e-3;
  test::ModelBuilder mb;
  pd::Material plate = pd::default_material("platen");
  plate.horizon = 3 * h;
  mb.add(test::lattice_block(24, 24, 6, h, {-12 * h, -12 * h, -6 * h}), plate, pd::BodyKind::platen);
  mb.add(test::lattice_block(12, 12, 8, h, {-6 * h, -6 * h, 1e-6}), test::cement(3 * h, 1e-4), pd::BodyKind::rock);
  return mb.m;
}

struct ImpactRun {
  std::unique_ptr<pd::Simulation> sim;
  std::shared_ptr<pd::ContactForce> contact;
  explicit ImpactRun(const pd::Model& m, pd::ContactStepBound bound = pd::ContactStepBound::estimate,
                     bool mass_scaling = false) {
    pd::SolverOptions so;
    // Plain LPS: these blocks are a few points thick, where the affine correction lowers the
    // bonds' stable step below the contacts' and the measured bound would never act.
    so.surface_correction = pd::SurfaceCorrection::none;
    so.mass_scaling.enabled = mass_scaling;
    // A cap the impact spends within its first steps: Δt is lowered for the rest.
    so.mass_scaling.max_added_mass = 0.01;
    sim = std::make_unique<pd::Simulation>(m, so);
    pd::ContactOptions co;
    co.step_bound = bound;
    contact = std::make_shared<pd::ContactForce>(*sim, co);
    sim->add_external_force(contact);
    std::vector<std::uint32_t> grip;
    for (std::size_t i = 0; i < sim->points().size(); ++i)
      if (sim->points().body[i] == 0) grip.push_back(static_cast<std::uint32_t>(i));
    sim->add_prescribed_motion(std::make_shared<pd::PrescribedMotion>(grip, std::array<double, 3>{0, 0, 1}, pd::SpeedRamp{}));
    std::vector<double> v(m.points.x.size(), 0.0);
    for (std::size_t i = 0; i < m.points.size(); ++i)
      if (m.points.body[i] == 1) v[3 * i] = 2.0, v[3 * i + 2] = -2.0;
    sim->set_velocity(v);
  }
};

void expect_same(const pd::SolverSnapshot& a, const pd::SolverSnapshot& b) {
  EXPECT_TRUE(test::same_bits(a.state.u, b.state.u));
  EXPECT_TRUE(test::same_bits(a.state.v, b.state.v));
  EXPECT_TRUE(test::same_bits(a.state.a, b.state.a));
  EXPECT_TRUE(test::same_bits(a.intact, b.intact));
  ASSERT_EQ(a.force_history.size(), b.force_history.size());
  for (std::size_t k = 0; k < a.force_history.size(); ++k) EXPECT_TRUE(test::same_bits(a.force_history[k], b.force_history[k]));
}

constexpr int kSteps = 160;

struct Exercised {
  std::size_t max_contacts = 0, max_repulsion = 0;
  std::uint64_t total_terms = 0;
  std::uint64_t step_changes = 0;
  std::size_t heavier = 0;  // points the mass scaling made heavier
};

pd::SolverSnapshot run_contact_on_threads(const pd::Model& m, int threads, Exercised* e,
                                    pd::ContactStepBound bound = pd::ContactStepBound::estimate,
                                    bool mass_scaling = false) {
  test::ScopedThreads scope(threads);
  ImpactRun r(m, bound, mass_scaling);
  for (int s = 0; s < kSteps; ++s) {
    r.sim->step();
    const pd::ContactStats& st = r.contact->model().stats();
    e->max_contacts = std::max(e->max_contacts, st.direct_contacts);
    e->max_repulsion = std::max(e->max_repulsion, st.repulsion_pairs);
  }
  e->total_terms = r.contact->model().stats().total_pair_terms;
  e->step_changes = r.sim->time_step_changes();
  e->heavier = r.sim->mass_scaled_points();
  return r.sim->snapshot();
}

TEST(ContactDeterminism, OneAndTwoThreadsGiveIdenticalBits) {
  const pd::Model m = impact_model();
  Exercised s1, s2;
  const pd::SolverSnapshot one = run_contact_on_threads(m, 1, &s1);
  const pd::SolverSnapshot two = run_contact_on_threads(m, 2, &s2);
  // The run exercises what it must: contacts, broken bonds pushing apart, active springs.
  ASSERT_GT(s1.max_contacts, 100u);
  ASSERT_GT(s1.max_repulsion, 0u);
  bool springs = false;
  for (std::size_t k = 3; k < one.force_history[0].size(); k += 4) springs = springs || one.force_history[0][k] >= 0;
  ASSERT_TRUE(springs);
  expect_same(one, two);
  EXPECT_EQ(s1.total_terms, s2.total_terms);
}

// The measured step bound lowers Δt as the block lands (contacts form at 2 m/s within a few
// steps): the same bits, the same Δt and t, on 1 and 2 threads.
TEST(ContactDeterminism, MeasuredStepBoundOnOneAndTwoThreads) {
  const pd::Model m = impact_model();
  Exercised s1, s2;
  const auto bound = pd::ContactStepBound::measured;
  const pd::SolverSnapshot one = run_contact_on_threads(m, 1, &s1, bound);
  const pd::SolverSnapshot two = run_contact_on_threads(m, 2, &s2, bound);
  ASSERT_GT(s1.max_contacts, 100u);
  ASSERT_GT(s1.step_changes, 0u);
  EXPECT_EQ(s1.step_changes, s2.step_changes);
  expect_same(one, two);
  EXPECT_EQ(one.time_step, two.time_step);
  EXPECT_EQ(one.state.time, two.state.time);
}

// Mass scaling spends its cap in the order of the engaged points: the same points get heavier
// by the same bits on 1 and 2 threads, and Δt is lowered at the same steps once the cap is spent.
TEST(ContactDeterminism, MassScalingOnOneAndTwoThreads) {
  const pd::Model m = impact_model();
  Exercised s1, s2;
  const auto bound = pd::ContactStepBound::measured;
  const pd::SolverSnapshot one = run_contact_on_threads(m, 1, &s1, bound, true);
  const pd::SolverSnapshot two = run_contact_on_threads(m, 2, &s2, bound, true);
  ASSERT_GT(s1.max_contacts, 100u);
  ASSERT_FALSE(one.inertia.empty());
  ASSERT_GT(s1.heavier, 0u);
  ASSERT_GT(one.added_mass, 0.0);
  ASSERT_GT(s1.step_changes, 0u);
  expect_same(one, two);
  EXPECT_TRUE(test::same_bits(one.inertia, two.inertia));
  EXPECT_EQ(one.added_mass, two.added_mass);
  EXPECT_EQ(s1.heavier, s2.heavier);
  EXPECT_EQ(s1.step_changes, s2.step_changes);
  EXPECT_EQ(one.time_step, two.time_step);
  RecordProperty("heavier_points", std::to_string(s1.heavier));
  RecordProperty("step_changes", std::to_string(s1.step_changes));
}

TEST(ContactDeterminism, RestartIsBitIdentical) {
  test::ScopedThreads one(1);
  const pd::Model m = impact_model();
  ImpactRun full(m);
  for (int s = 0; s < kSteps / 2; ++s) full.sim->step();
  const pd::SolverSnapshot half = full.sim->snapshot();
  for (int s = kSteps / 2; s < kSteps; ++s) full.sim->step();
  // A new simulation (new contact, new candidate lists) continued from the snapshot.
  ImpactRun resumed(m);
  resumed.sim->restore(half);
  for (int s = kSteps / 2; s < kSteps; ++s) resumed.sim->step();
  expect_same(full.sim->snapshot(), resumed.sim->snapshot());
  ASSERT_GT(full.sim->broken_bonds(), 0u);
}

}  // namespace
