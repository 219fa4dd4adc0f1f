// The LPS diagonal stiffness and the step bound it gives (pd/lps_diagonal_stiffness.hpp):
// exact against the force's derivative, silent on a resolved body, and the reason a body
// below the resolution stays stable (docs/validation.md §7: a 16-point cement body diverged).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "pd/lps_diagonal_stiffness.hpp"
#include "pd/simulation.hpp"
#include "pd_fixtures.hpp"

namespace {

pd::SolverOptions plain_lps(pd::Influence influence) {
  pd::SolverOptions opt;
  opt.damage = false;
  opt.precision = pd::Precision::double_precision;
  opt.surface_correction = pd::SurfaceCorrection::none;
  opt.influence = influence;
  return opt;
}

// λ_i is the top eigenvalue of ∂f_i/∂u_i (force density, sign reversed), the energy's
// second derivative: checked by central differences of the force at the reference state
// (step 1e-9 h; the force is linear there to 1e-9, round-off ~1e-10 relative) on a jittered
// 6 × 6 × 6 lattice (h = 1 mm, δ = 3h) at a corner, an edge, a face and inside.
TEST(LpsDiagonal, IsTheForceDerivative) {
  for (const auto influence : {pd::Influence::unit, pd::Influence::inverse_length}) {
    const pd::Model model = test::one_body_model(test::lattice_box(6, 6, 6, 1e-3, 0.25, 3), 1e-3, test::cement(3e-3));
    pd::Simulation sim(model, plain_lps(influence));
    const auto& P = sim.points();
    const std::vector<double> lambda =
        pd::lps_diagonal_stiffness(P.x, P.volume, P.weighted_volume, P.bulk_modulus, P.shear_modulus, sim.bonds());
    const std::size_t N = model.points.size();
    const double eps = 1e-12;
    for (std::size_t k : {std::size_t{0}, std::size_t{3}, std::size_t{15}, std::size_t{86}}) {  // input order
      std::size_t i = 0;
      while (P.input_index[i] != k) ++i;
      Eigen::Matrix3d B;
      for (int d = 0; d < 3; ++d) {
        std::vector<double> u(3 * N, 0.0);
        double f[2][3];
        for (int s = 0; s < 2; ++s) {
          u[3 * k + d] = s == 0 ? eps : -eps;
          sim.set_displacement(u);
          sim.compute_forces();
          for (int q = 0; q < 3; ++q) f[s][q] = sim.internal_force_density()[3 * i + q];
        }
        for (int q = 0; q < 3; ++q) B(q, d) = -(f[0][q] - f[1][q]) / (2 * eps);
      }
      EXPECT_NEAR((B - B.transpose()).norm(), 0.0, 1e-6 * B.norm()) << "point " << k;
      const double fd = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (B + B.transpose())).eigenvalues().maxCoeff();
      EXPECT_NEAR(lambda[i], fd, 1e-6 * fd) << "point " << k << " influence " << int(influence);
    }
  }
}

// On a resolved body the limit does not bind: the PD estimate's step (safety 0.7) stays within
// 0.7 of 2 sqrt(ρ/λ) at every point, surface and corners of a jittered lattice included.
TEST(LpsDiagonal, DoesNotBindOnAResolvedBody) {
  const double h = 1e-3;
  const pd::Model model = test::one_body_model(test::lattice_box(8, 8, 8, h, 0.25, 5), h, test::cement(3 * h));
  pd::Simulation sim(model, plain_lps(pd::Influence::unit));
  const auto& P = sim.points();
  const std::vector<double> lambda =
      pd::lps_diagonal_stiffness(P.x, P.volume, P.weighted_volume, P.bulk_modulus, P.shear_modulus, sim.bonds());
  double limit = INFINITY;
  for (std::size_t i = 0; i < P.size(); ++i) limit = std::min(limit, 2 * std::sqrt(P.density[i] / lambda[i]));
  EXPECT_NEAR(sim.lps_step_limit(), limit, 1e-12 * limit);
  EXPECT_LE(sim.time_step(), 0.7 * limit) << "the PD estimate's step against the proven limit";
  EXPECT_EQ(sim.stiff_points(), 0u);
  EXPECT_EQ(sim.time_step(), 0.7 * sim.stable_time_step());
}

// A body far below the resolution: 4 × 4 points at h/16 (h³/256 in all, as the campaign's
// sliver) with the sample's horizon 3h. Its family spans 0.6 mm, not 10 mm: the PD estimate
// allows a step ~500× too long, and its default share 0.7 diverges (|u| from 1e-9 h to ∞ in
// 2,000 steps); so does 0.9 of the LPS diagonal's limit (the coupled modes are stiffer than
// one point's), while with lps_step_limit (0.7 of it) |u| stays at its start's scale over
// 20,000 steps. The run counts the 16 points either way.
TEST(LpsDiagonal, LimitKeepsABodyBelowTheResolutionStable) {
  const double h = 3.3e-3, hs = h / 16;
  const pd::Model model = test::one_body_model(test::lattice_box(4, 4, 1, hs, 0.25, 7), hs, test::cement(3 * h));
  const std::size_t N = model.points.size();
  std::mt19937_64 rng(3);
  std::vector<double> u0(3 * N);
  for (double& v : u0) v = 1e-9 * h * (2 * test::unit_double(rng) - 1);
  auto run = [&](const pd::SolverOptions& o, int steps) { return test::max_displacement_after(model, u0, o, steps); };
  pd::SolverOptions opt = plain_lps(pd::Influence::unit);
  pd::Simulation plain(model, opt);
  EXPECT_EQ(plain.stiff_points(), N);
  EXPECT_EQ(plain.time_step(), 0.7 * plain.stable_time_step());
  EXPECT_LT(plain.lps_step_limit(), plain.time_step() / 100) << "the PD estimate misses the small family";
  EXPECT_GT(run(opt, 2000), h) << "the PD estimate's step diverges";
  pd::SolverOptions near = opt;
  near.time_step = 0.9 * plain.lps_step_limit();
  EXPECT_GT(run(near, 20000), h) << "0.9 of the diagonal's limit diverges too";
  pd::SolverOptions capped = opt;
  capped.lps_step_limit = true;
  pd::Simulation sim(model, capped);
  EXPECT_EQ(sim.time_step(), 0.7 * sim.lps_step_limit());
  EXPECT_EQ(sim.stiff_points(), N);
  EXPECT_LT(run(capped, 20000), 1e-8 * h);
}

}  // namespace
