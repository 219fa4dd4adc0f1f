// The measured bond step bound (SolverOptions::bond_step_bound = measured, docs/solver.md §5):
// 2/ω_max of the bonds' stiffness by Lanczos is the step at which velocity Verlet turns
// unstable, on a resolved body (where the PD estimate is 1.5–2.5× too cautious) and on a body
// below the resolution (where the estimate is ~500× too bold).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "geom/error.hpp"
#include "pd/platens.hpp"
#include "pd/simulation.hpp"
#include "pd_fixtures.hpp"

namespace {

pd::SolverOptions elastic(pd::SurfaceCorrection correction, pd::BondStepBound bound) {
  pd::SolverOptions opt;
  opt.damage = false;
  opt.surface_correction = correction;
  opt.bond_step_bound = bound;
  return opt;
}

// max |u| after `steps` steps of Δt from u0 at rest (an explicit step: nothing to measure).
double run_from(const pd::Model& model, const std::vector<double>& u0, pd::SolverOptions opt, double dt, int steps) {
  opt.time_step = dt;
  opt.bond_step_bound = pd::BondStepBound::estimate;
  return test::max_displacement_after(model, u0, opt, steps);
}

std::vector<double> random_displacement(std::size_t N, double scale, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> u(3 * N);
  for (double& v : u) v = scale * (2 * test::unit_double(rng) - 1);
  return u;
}

// A jittered 8 × 8 × 8 lattice (h = 1 mm, δ = 3h), plain LPS and the affine model, from a
// random displacement of 1e-9 h (every mode in it): at 0.98 of the measured limit 2/ω_max the
// run stays at its start's scale for 3,000 steps (the top mode's amplitude grows by at most
// 1/sqrt(1 − (ωΔt/2)²) = 5 there); at 1.02 of it the top mode grows by 1.49× a step and the
// run is past h within 3,000 steps. So the bound is the stability limit within 2 %. The PD
// estimate (the affine one with K × κ) lies below it, by the factor printed.
TEST(MeasuredStep, IsTheStabilityLimitOfAResolvedBody) {
  const double h = 1e-3;
  const pd::Model model = test::one_body_model(test::lattice_box(8, 8, 8, h, 0.25, 5), h, test::cement(3 * h));
  const std::vector<double> u0 = random_displacement(model.points.size(), 1e-9 * h, 11);
  for (const auto correction : {pd::SurfaceCorrection::none, pd::SurfaceCorrection::affine}) {
    pd::Simulation measured(model, elastic(correction, pd::BondStepBound::measured));
    pd::Simulation estimated(model, elastic(correction, pd::BondStepBound::estimate));
    const double limit = measured.stable_time_step();
    std::printf("%s: measured limit %.5g s, PD estimate %.5g s (%.2fx below)\n",
                correction == pd::SurfaceCorrection::affine ? "affine" : "plain LPS", limit,
                estimated.stable_time_step(), limit / estimated.stable_time_step());
    EXPECT_EQ(measured.time_step(), 0.7 * limit);
    EXPECT_EQ(measured.bonds_only_time_step(), limit);
    EXPECT_GT(limit, estimated.stable_time_step());
    EXPECT_LT(run_from(model, u0, measured.options(), 0.98 * limit, 3000), 1e-7 * h) << "0.98 of the limit";
    EXPECT_GT(run_from(model, u0, measured.options(), 1.02 * limit, 3000), h) << "1.02 of the limit";
  }
}

// The sliver of test_lps_stability.cpp (4 × 4 points at h/16 under the horizon 3h): the PD
// estimate's step diverges there, and 0.9 of the LPS diagonal's limit too (coupled modes). The
// measured limit finds the coupled mode: below 0.9 of the diagonal's, stable at 0.98 of it for
// 20,000 steps and divergent at 1.02.
TEST(MeasuredStep, FindsTheCoupledModeOfABodyBelowTheResolution) {
  const double h = 3.3e-3, hs = h / 16;
  const pd::Model model = test::one_body_model(test::lattice_box(4, 4, 1, hs, 0.25, 7), hs, test::cement(3 * h));
  const std::vector<double> u0 = random_displacement(model.points.size(), 1e-9 * h, 3);
  pd::Simulation sim(model, elastic(pd::SurfaceCorrection::none, pd::BondStepBound::measured));
  const double limit = sim.stable_time_step();
  std::printf("sliver: measured limit %.5g s, LPS diagonal's %.5g s\n", limit, sim.lps_step_limit());
  EXPECT_LT(limit, 0.9 * sim.lps_step_limit());
  EXPECT_EQ(sim.stiff_points(), 0u) << "a measured step holds every mode";
  EXPECT_LT(run_from(model, u0, sim.options(), 0.98 * limit, 20000), 1e-7 * h);
  EXPECT_GT(run_from(model, u0, sim.options(), 1.02 * limit, 20000), h);
}

// Rigid platens' penalty springs (a spring to ground on each end point) enter the measured
// operator as κ/ρ on its diagonal: the step lies between the bonds' alone and the one of the
// sum of the two top eigenvalues (Weyl's inequality: the latter bounds the former).
TEST(MeasuredStep, PlatenSpringsLieBetweenTheBondsAndWeylsSum) {
  const double h = 2.5e-3;
  pd::Model model = test::cylinder_sample(0.02, 0.03, h, test::cement(3 * h));
  pd::Simulation sim(model, elastic(pd::SurfaceCorrection::affine, pd::BondStepBound::measured));
  auto platens = std::make_shared<pd::RigidPlatens>(sim, test::elastic_platen_options(*model.sample));
  sim.add_external_force(platens);
  const double bonds = sim.bonds_only_time_step(), both = sim.stable_time_step();
  std::vector<double> kappa(sim.points().size(), 0.0);
  platens->add_stiffness(sim, kappa);
  double springs = 0;  // max κ/ρ
  for (std::size_t i = 0; i < kappa.size(); ++i) springs = std::max(springs, kappa[i] / sim.points().density[i]);
  const double weyl = 2 / std::sqrt(4 / (bonds * bonds) + springs);
  std::printf("bonds %.5g s, bonds and platen springs %.5g s, Weyl's bound %.5g s\n", bonds, both, weyl);
  EXPECT_LT(both, bonds);
  EXPECT_GE(both, weyl);
}

// A two-point body below the resolution (points h/2 apart, one bond, far from a resolved
// block) is the stiffest thing in the model: it sets the measured limit, as the 2-point
// slivers of the smoke's and the 225k sample's do (docs/solver.md §5). With min_body_points
// 4 its points keep no bonds and the limit is the block's own, within 1e-4 (other start
// vectors: the Ritz value reaches a crowded top from below to about that, test_lanczos.cpp).
TEST(MeasuredStep, BodiesBelowMinPointsLeaveTheStepToTheRest) {
  const double h = 1e-3;
  pd::Model model = test::one_body_model(test::lattice_box(6, 6, 6, h, 0.25, 5), h, test::cement(3 * h));
  const pd::Model block = model;
  const pd::Model pair = test::one_body_model({0.02, 0.003, 0.003, 0.0205, 0.003, 0.003}, 0.5 * h, test::cement(3 * h));
  model.points.append(pair.points, 1);
  model.bodies.kind.push_back(model.bodies.kind[0]);
  model.bodies.material.push_back(0);
  model.bodies.name.push_back("sliver");
  model.bodies.surface.emplace_back();
  model.bodies.volume_correction.push_back(1.0);
  pd::SolverOptions opt = elastic(pd::SurfaceCorrection::affine, pd::BondStepBound::measured);
  const double with_pair = pd::Simulation(model, opt).stable_time_step();
  const double alone = pd::Simulation(block, opt).stable_time_step();
  opt.min_body_points = 4;
  pd::Simulation loose(model, opt);
  std::printf("with the 2-point body %.5g s, the block alone %.5g s, the pair loose %.5g s\n", with_pair, alone,
              loose.stable_time_step());
  EXPECT_LT(with_pair, 0.5 * alone);
  EXPECT_NEAR(loose.stable_time_step(), alone, 1e-4 * alone);
  const std::size_t N = model.points.size();
  for (std::size_t i = 0; i < N; ++i) {
    if (loose.points().body[i] != 1) continue;
    EXPECT_EQ(loose.bonds().offset[i + 1] - loose.bonds().offset[i], 0u);
  }
}

// The Lanczos start vector hashes the point index and its sums run in one fixed order: the
// same bits of Δt on 1 and 2 threads (4,913 points: the bond loops run in parallel).
TEST(MeasuredStep, SameBitsOnOneAndTwoThreads) {
  const double h = 1e-3;
  const pd::Model model = test::one_body_model(test::lattice_box(17, 17, 17, h, 0.25, 9), h, test::cement(3 * h));
  double dt[2];
  for (int t = 0; t < 2; ++t) {
    test::ScopedThreads threads(t + 1);
    pd::Simulation sim(model, elastic(pd::SurfaceCorrection::affine, pd::BondStepBound::measured));
    dt[t] = sim.time_step();
  }
  EXPECT_EQ(std::memcmp(&dt[0], &dt[1], sizeof(double)), 0) << dt[0] << " vs " << dt[1];
}

TEST(MeasuredStep, RefusesMassScalingAndAnExplicitStep) {
  const double h = 1e-3;
  const pd::Model model = test::one_body_model(test::lattice_box(4, 4, 4, h), h, test::cement(3 * h));
  pd::SolverOptions scaled = elastic(pd::SurfaceCorrection::none, pd::BondStepBound::measured);
  scaled.mass_scaling.enabled = true;
  EXPECT_THROW(pd::Simulation(model, scaled), geom::InputError);
  pd::SolverOptions fixed = elastic(pd::SurfaceCorrection::none, pd::BondStepBound::measured);
  fixed.time_step = 1e-8;
  try {
    pd::Simulation sim(model, fixed);
    FAIL() << "an explicit step with the measured bound was accepted";
  } catch (const geom::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("explicit time step"), std::string::npos) << e.what();
  }
}

}  // namespace
