// 1 vs 2 threads bit-identical (issue "pdsolve" item 6, STYLE "Determinism"): positions,
// velocities, bonds, damage and history of a run that breaks bonds and slides on friction.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

#include "pd/loading.hpp"
#include "pd/platens.hpp"
#include "pd/simulation.hpp"
#include "pd_fixtures.hpp"

namespace {

struct RunResult {
  pd::SolverSnapshot snapshot;
  std::vector<double> damage;
  std::vector<pd::Measurement> history;
};

RunResult run_with_threads(int threads, pd::SurfaceCorrection correction) {
  test::ScopedThreads scope(threads);
  // N ≈ 5300 points: above the size at which the per-point loops go parallel as well.
  const double h = 0.05 / 15;
  pd::Model model = test::cylinder_sample(0.05, 0.1, h, test::cement(3 * h, 1e-4));
  pd::SolverOptions opt;
  opt.surface_correction = correction;
  pd::Simulation sim(model, opt);
  pd::RigidPlatenOptions po = pd::rigid_platen_options(*model.sample);
  // Fast (ε̇ = 20/s, ~110 steps): bonds break from ε ≈ 3e-4 on. Few steps also keep the
  // two-thread runs short on a loaded machine, where every barrier may wait for a time slice.
  po.strain_rate = 20.0;
  po.ramp_time = 1e-5;
  auto platens = std::make_shared<pd::RigidPlatens>(sim, po);
  pd::UniaxialOptions uo;
  uo.max_strain = 1e-3;
  uo.history_every = 5;
  pd::UniaxialTest test(sim, platens, uo);
  RunResult r;
  test.run([&](const pd::Measurement& m) {
    r.history.push_back(m);
    return true;
  });
  r.snapshot = sim.snapshot();
  r.damage = sim.damage();
  return r;
}

TEST(Determinism, OneAndTwoThreadsGiveIdenticalBits) {
  for (auto correction : {pd::SurfaceCorrection::none, pd::SurfaceCorrection::affine}) {
    const RunResult one = run_with_threads(1, correction);
    const RunResult two = run_with_threads(2, correction);
    ASSERT_GT(one.history.back().broken_bonds, 0u) << "the run must break bonds to test them";
    EXPECT_TRUE(test::same_bits(one.snapshot.state.u, two.snapshot.state.u));
    EXPECT_TRUE(test::same_bits(one.snapshot.state.v, two.snapshot.state.v));
    EXPECT_TRUE(test::same_bits(one.snapshot.state.a, two.snapshot.state.a));
    EXPECT_TRUE(test::same_bits(one.snapshot.intact, two.snapshot.intact));
    ASSERT_EQ(one.snapshot.force_history.size(), 1u);
    EXPECT_TRUE(test::same_bits(one.snapshot.force_history[0], two.snapshot.force_history[0]));
    EXPECT_TRUE(test::same_bits(one.damage, two.damage));
    ASSERT_EQ(one.history.size(), two.history.size());
    for (std::size_t k = 0; k < one.history.size(); ++k) {
      const pd::Measurement &a = one.history[k], &b = two.history[k];
      EXPECT_EQ(std::memcmp(&a.stress, &b.stress, sizeof(double)), 0) << "row " << k;
      EXPECT_EQ(std::memcmp(&a.kinetic_energy, &b.kinetic_energy, sizeof(double)), 0) << "row " << k;
      EXPECT_EQ(std::memcmp(&a.elastic_energy, &b.elastic_energy, sizeof(double)), 0) << "row " << k;
      EXPECT_EQ(a.broken_bonds, b.broken_bonds) << "row " << k;
      EXPECT_EQ(a.contacts, b.contacts) << "row " << k;
    }
  }
}

}  // namespace
