// Simulation: time step, external-force hook, point order, checkpoints (DESIGN §2, §3.5).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <vector>

#include "../physics/pd_fixtures.hpp"
#include "geom/error.hpp"
#include "pd/loading.hpp"
#include "pd/platens.hpp"
#include "pd/simulation.hpp"
#include "pd/stable_time_step.hpp"

namespace {

// Two points 1 m apart, V = 1 m³ (h = 1), δ = 1.5: one bond of β = 1 (|ξ| ≤ δ − h/2), so
// Δt = sqrt(2ρ / (V c_b/|ξ|)), c_b = 18K/(πδ⁴), DESIGN §3.5.
TEST(StableTimeStep, MatchesTheFormulaForOneBond) {
  pd::Model m = test::one_body_model({0, 0, 0, 1, 0, 0}, 1.0, test::cement(1.5));
  pd::Simulation sim(m);
  ASSERT_EQ(sim.bonds().size(), 2u);
  const double K = m.materials[0].bulk_modulus();
  const double cb = 18 * K / (std::numbers::pi * std::pow(1.5, 4));
  EXPECT_NEAR(sim.stable_time_step(), std::sqrt(2 * 2300 / cb), 1e-12 * std::sqrt(2 * 2300 / cb));
  EXPECT_DOUBLE_EQ(sim.time_step(), 0.7 * sim.stable_time_step());
  // No external force: the bonds alone set the step.
  EXPECT_EQ(sim.bonds_only_time_step(), sim.stable_time_step());
}

// A uniform body force through the external-force hook accelerates the centre of mass by
// exactly f/ρ (internal forces cancel pairwise): the hook is applied once per step.
class BodyForce final : public pd::ExternalForce {
 public:
  explicit BodyForce(double g) : g_(g) {}
  void add_forces(const pd::Simulation& sim, const pd::ForceEvaluation&, std::span<double> f) override {
    for (std::size_t i = 0; i < sim.points().size(); ++i) f[3 * i + 2] += sim.points().density[i] * g_;
    ++calls;
  }
  int calls = 0;

 private:
  double g_;
};

TEST(Simulation, ExternalForceHookAcceleratesTheCentreOfMass) {
  const pd::Model m = test::one_body_model(test::lattice_box(4, 4, 4, 1e-3, 0.2), 1e-3, test::cement(3e-3));
  pd::SolverOptions opt;
  opt.precision = pd::Precision::double_precision;
  pd::Simulation sim(m, opt);
  auto g = std::make_shared<BodyForce>(-9.81);
  sim.add_external_force(g);
  for (int s = 0; s < 50; ++s) sim.step();
  EXPECT_EQ(g->calls, 51);  // once per step, plus the initial evaluation
  double mv = 0, mass = 0;
  for (std::size_t i = 0; i < sim.points().size(); ++i) {
    const double mi = sim.points().density[i] * sim.points().volume[i];
    mv += mi * sim.state().v[3 * i + 2];
    mass += mi;
  }
  EXPECT_NEAR(mv / mass, -9.81 * sim.state().time, 1e-9 * 9.81 * sim.state().time);
  EXPECT_THROW(sim.add_external_force(g), std::logic_error);  // after the first step
}

TEST(Simulation, InputOrderRoundTripsAndReorderingKeepsThePhysics) {
  const pd::Model m = test::one_body_model(test::lattice_box(7, 5, 6, 1e-3, 0.2, 9), 1e-3, test::cement(3e-3));
  const std::size_t N = m.points.size();
  std::vector<double> u(3 * N);
  for (std::size_t i = 0; i < 3 * N; ++i) u[i] = 1e-7 * std::sin(1000.0 * m.points.x[i] + i);
  std::vector<double> f[2];
  for (int reorder = 0; reorder < 2; ++reorder) {
    pd::SolverOptions opt;
    opt.reorder_points = reorder == 1;
    opt.precision = pd::Precision::double_precision;
    pd::Simulation sim(m, opt);
    sim.set_displacement(u);
    const std::vector<double> back = sim.to_input_order(sim.state().u, 3);
    EXPECT_EQ(back, u);
    sim.compute_forces();
    f[reorder] = sim.to_input_order(sim.internal_force_density(), 3);
  }
  double f_max = 0;
  for (double v : f[0]) f_max = std::max(f_max, std::abs(v));
  // Same bonds, summed in another order: equal to double round-off.
  for (std::size_t k = 0; k < 3 * N; ++k) EXPECT_NEAR(f[0][k], f[1][k], 1e-9 * f_max);
}

// A damaging, frictional run continued from a snapshot reproduces the uninterrupted run bit
// for bit (the checkpoint/restart contract).
TEST(Simulation, SnapshotRestoreContinuesBitForBit) {
  test::ScopedThreads threads(1);
  for (auto correction : {pd::SurfaceCorrection::none, pd::SurfaceCorrection::affine}) {
    const double h = 5e-3;
    const pd::Model m = test::cylinder_sample(0.05, 0.1, h, test::cement(3 * h, 1e-4));
    pd::SolverOptions opt;
    opt.surface_correction = correction;
    auto make = [&](std::unique_ptr<pd::Simulation>& sim, std::unique_ptr<pd::UniaxialTest>& test) {
      sim = std::make_unique<pd::Simulation>(m, opt);
      pd::RigidPlatenOptions po = pd::rigid_platen_options(*m.sample);
      po.strain_rate = 5.0;
      po.ramp_time = 5e-5;
      auto platens = std::make_shared<pd::RigidPlatens>(*sim, po);
      pd::UniaxialOptions uo;
      uo.max_strain = 1.0;
      test = std::make_unique<pd::UniaxialTest>(*sim, platens, uo);
    };
    std::unique_ptr<pd::Simulation> a, b;
    std::unique_ptr<pd::UniaxialTest> ta, tb;
    make(a, ta);
    auto run_to = [](pd::UniaxialTest& t, pd::Simulation& s, std::uint64_t step) {
      t.run([&](const pd::Measurement&) { return s.state().step < step; });
    };
    run_to(*ta, *a, 150);
    const pd::SolverSnapshot snap = a->snapshot();
    const pd::UniaxialState peak = ta->state();
    run_to(*ta, *a, 300);
    ASSERT_GT(a->broken_bonds(), 0u);
    make(b, tb);
    b->restore(snap);
    tb->restore(peak);
    run_to(*tb, *b, 300);
    const pd::SolverSnapshot sa = a->snapshot(), sb = b->snapshot();
    EXPECT_EQ(sb.state.step, sa.state.step);
    EXPECT_EQ(std::memcmp(sa.state.u.data(), sb.state.u.data(), sa.state.u.size() * 8), 0);
    EXPECT_EQ(std::memcmp(sa.state.v.data(), sb.state.v.data(), sa.state.v.size() * 8), 0);
    EXPECT_EQ(sa.intact, sb.intact);
    EXPECT_EQ(sa.force_history, sb.force_history);
    EXPECT_EQ(ta->state().peak_stress, tb->state().peak_stress);
    // A snapshot of another model or other options is refused.
    pd::SolverOptions other = opt;
    other.partial_volumes = false;
    pd::Simulation c(m, other);
    EXPECT_THROW(c.restore(snap), geom::InputError);
  }
}

}  // namespace
