// The LPS force against its energy, and its conservation properties (DESIGN §3.1).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "../physics/pd_fixtures.hpp"
#include "pd/lps.hpp"
#include "pd/simulation.hpp"

namespace {

struct Model {
  pd::SurfaceCorrection correction;
  pd::Influence influence;
};

class LpsForce : public ::testing::TestWithParam<Model> {
 protected:
  // A jittered 6 × 6 × 6 lattice (h = 1 mm, δ = 3h) with a random displacement of 1e-3 h:
  // no symmetry hides a wrong term.
  LpsForce() : model_(test::one_body_model(test::lattice_box(6, 6, 6, 1e-3, 0.25, 3), 1e-3, test::cement(3e-3))) {
    opt_.damage = false;
    opt_.precision = pd::Precision::double_precision;
    opt_.surface_correction = GetParam().correction;
    opt_.influence = GetParam().influence;
    std::mt19937_64 rng(11);
    u_.resize(model_.points.x.size());
    for (double& v : u_) v = 1e-6 * (2 * test::unit_double(rng) - 1);
  }
  pd::Model model_;
  pd::SolverOptions opt_;
  std::vector<double> u_;
};

// f_k = −(1/V_k) ∂(Σ V W)/∂u_k: the force is the gradient of the stored energy, checked by
// central differences (step 1e-9 m; truncation and round-off both below 1e-6 relative).
TEST_P(LpsForce, IsTheGradientOfTheEnergy) {
  pd::Simulation sim(model_, opt_);
  sim.set_displacement(u_);
  sim.compute_forces();
  const std::vector<double> f = sim.to_input_order(sim.internal_force_density(), 3);
  const std::size_t N = model_.points.size();
  double f_max = 0;
  for (double v : f) f_max = std::max(f_max, std::abs(v));
  const double eps = 1e-9;
  for (std::size_t k : {std::size_t{0}, N / 2 + 3, N - 1, std::size_t{43}}) {
    for (int d = 0; d < 3; ++d) {
      std::vector<double> u = u_;
      u[3 * k + d] += eps;
      sim.set_displacement(u);
      const double Ep = sim.elastic_energy();
      u[3 * k + d] -= 2 * eps;
      sim.set_displacement(u);
      const double Em = sim.elastic_energy();
      const double fd = -(Ep - Em) / (2 * eps) / model_.points.volume[k];
      EXPECT_NEAR(f[3 * k + d], fd, 1e-6 * f_max) << "point " << k << " axis " << d;
    }
  }
}

// Pair forces act along the deformed bond with equal and opposite magnitudes: total force and
// total moment vanish (double records: to 1e-12 of Σ V|f|).
TEST_P(LpsForce, ConservesLinearAndAngularMomentum) {
  pd::Simulation sim(model_, opt_);
  sim.set_displacement(u_);
  sim.compute_forces();
  const std::vector<double> f = sim.to_input_order(sim.internal_force_density(), 3);
  const auto& x = model_.points.x;
  double F[3] = {0, 0, 0}, T[3] = {0, 0, 0}, scale = 0, arm = 0;
  for (std::size_t i = 0; i < model_.points.size(); ++i) {
    const double V = model_.points.volume[i];
    double y[3];
    for (int d = 0; d < 3; ++d) {
      y[d] = x[3 * i + d] + u_[3 * i + d];
      F[d] += V * f[3 * i + d];
      scale += V * std::abs(f[3 * i + d]);
      arm = std::max(arm, std::abs(y[d]));
    }
    T[0] += V * (y[1] * f[3 * i + 2] - y[2] * f[3 * i + 1]);
    T[1] += V * (y[2] * f[3 * i] - y[0] * f[3 * i + 2]);
    T[2] += V * (y[0] * f[3 * i + 1] - y[1] * f[3 * i]);
  }
  for (int d = 0; d < 3; ++d) {
    EXPECT_LT(std::abs(F[d]), 1e-12 * scale);
    EXPECT_LT(std::abs(T[d]), 1e-12 * scale * arm);
  }
}

// The AVX-512 and the scalar loops compute the same sums in different orders: 1e-5 relative
// in single precision (sums of ~100 terms that nearly cancel).
TEST_P(LpsForce, VectorAndScalarLoopsAgree) {
  opt_.precision = pd::Precision::single_precision;
  std::vector<double> f[2];
  for (int vec = 0; vec < 2; ++vec) {
    opt_.vectorize = vec == 1;
    pd::Simulation sim(model_, opt_);
    sim.set_displacement(u_);
    sim.compute_forces();
    f[vec].assign(sim.internal_force_density().begin(), sim.internal_force_density().end());
  }
  double f_max = 0;
  for (double v : f[0]) f_max = std::max(f_max, std::abs(v));
  for (std::size_t k = 0; k < f[0].size(); ++k) EXPECT_NEAR(f[0][k], f[1][k], 1e-5 * f_max);
}

// A step on the energy schedule sums the energy residual inside its force pass
// (Simulation::set_energy_schedule); it must be the separate residual pass's, bit for bit, in
// both precisions and both loops, or /history's elastic energy would depend on history_every.
TEST_P(LpsForce, EnergyFromTheForcePassIsTheSeparatePasssBitForBit) {
  for (pd::Precision precision : {pd::Precision::single_precision, pd::Precision::double_precision})
    for (bool vec : {false, true}) {
      opt_.precision = precision;
      opt_.vectorize = vec;
      double energy[2][3];
      std::vector<double> W[2];
      for (int fused = 0; fused < 2; ++fused) {
        pd::Simulation sim(model_, opt_);
        if (fused) sim.set_energy_schedule(2);
        sim.set_velocity(u_);  // 1e-6 m/s: a few steps move every point
        for (int k = 0; k < 6; ++k) {
          sim.step();
          if (k % 2 == 1) energy[fused][k / 2] = sim.elastic_energy();
        }
        W[fused] = sim.strain_energy_density();
        // The fused sim never ran the separate pass (whose time is the energy phase).
        if (fused) EXPECT_EQ(sim.phase_times().energy, 0.0);
        else EXPECT_GT(sim.phase_times().energy, 0.0);
      }
      for (int r = 0; r < 3; ++r) {
        EXPECT_GT(energy[0][r], 0.0);
        EXPECT_EQ(energy[0][r], energy[1][r]) << "reading " << r << " vectorize " << vec;
      }
      EXPECT_EQ(W[0], W[1]);
    }
}

INSTANTIATE_TEST_SUITE_P(Models, LpsForce,
                         ::testing::Values(Model{pd::SurfaceCorrection::none, pd::Influence::unit},
                                           Model{pd::SurfaceCorrection::none, pd::Influence::inverse_length},
                                           Model{pd::SurfaceCorrection::affine, pd::Influence::unit},
                                           Model{pd::SurfaceCorrection::affine, pd::Influence::inverse_length}));

TEST(LpsFormula, CoefficientsRecoverTheForceState) {
  // t = (3Kθ/m) ω|ξ| + (15G/m) ω (e − θ|ξ|/3) = ω (a|ξ| + b e), DESIGN §3.1.
  const double K = 11e9, G = 8e9, theta = 2e-4, m = 3e-11, xi = 2e-3, e = 5e-7;
  const auto c = pd::lps::force_coefficients(K, G, theta, m);
  const double t = 3 * K * theta / m * xi + 15 * G / m * (e - theta * xi / 3);
  EXPECT_NEAR(c.a * xi + c.b * e, t, 1e-12 * std::abs(t));
  EXPECT_DOUBLE_EQ(pd::lps::extension(0.0, 1e-3, 1e-3), 0.0);
  const auto none = pd::lps::force_coefficients(K, G, theta, 0.0);
  EXPECT_EQ(none.a, 0.0);
  EXPECT_EQ(none.b, 0.0);
}

}  // namespace
