// The explicit stable time step of DESIGN §3.5 against its formula on a uniform lattice.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "lattice_bonds.hpp"
#include "pd/stable_time_step.hpp"

namespace {

using pd_test::kHorizon;
using pd_test::kSpacing;
constexpr double kDensity = 2650, kBulk = 30e9;

// Σ 1/|ξ| over a full family of a lattice point: the lattice offsets within the horizon.
double full_family_inverse_length_sum() {
  double s = 0;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      for (int k = -3; k <= 3; ++k) {
        const double r = kSpacing * std::sqrt(double(i * i + j * j + k * k));
        if (r > 0 && r <= kHorizon * (1 + 1e-12)) s += 1 / r;
      }
  return s;
}

// Δt = sqrt(2ρ / (Σ_j V c_b/|ξ_j|)), c_b = 18K/(πδ⁴), at a point with a full family, which has
// the most bonds and so the smallest step.
double full_family_step() {
  const double cb = 18 * kBulk / (std::numbers::pi * std::pow(kHorizon, 4));
  return std::sqrt(2 * kDensity / (cb * std::pow(kSpacing, 3) * full_family_inverse_length_sum()));
}

TEST(StableTimeStep, UniformLatticeMatchesTheFormula) {
  const pd_test::Lattice l = pd_test::cubic_lattice(7, kSpacing, kHorizon);
  const std::size_t N = l.bonds.points();
  const std::vector<double> rho(N, kDensity), K(N, kBulk);
  const double dt = pd::stable_time_step(l.bonds, rho, K, kHorizon, pd::Influence::unit);
  EXPECT_NEAR(dt, full_family_step(), 1e-6 * full_family_step());
}

TEST(StableTimeStep, InfluenceIsDividedOutOfTheWeight) {
  const pd_test::Lattice l = pd_test::cubic_lattice(7, kSpacing, kHorizon, pd::Influence::inverse_length);
  const std::size_t N = l.bonds.points();
  const std::vector<double> rho(N, kDensity), K(N, kBulk);
  const double dt = pd::stable_time_step(l.bonds, rho, K, kHorizon, pd::Influence::inverse_length);
  EXPECT_NEAR(dt, full_family_step(), 1e-6 * full_family_step());
}

TEST(StableTimeStep, ExtraStiffnessAddsToTheBonds) {
  const pd_test::Lattice l = pd_test::cubic_lattice(7, kSpacing, kHorizon);
  const std::size_t N = l.bonds.points();
  const std::vector<double> rho(N, kDensity), K(N, kBulk);
  const std::vector<double> k = pd::bond_stiffness_density(l.bonds, K, kHorizon, pd::Influence::unit);
  // κ = 3 k at every point: the step of the stiffest point shrinks by a factor 2.
  std::vector<double> kappa(N);
  for (std::size_t i = 0; i < N; ++i) kappa[i] = 3 * k[i];
  const double dt = pd::stable_time_step(l.bonds, rho, K, kHorizon, pd::Influence::unit, kappa);
  EXPECT_NEAR(dt, full_family_step() / 2, 1e-6 * full_family_step());
  EXPECT_DOUBLE_EQ(pd::stable_time_step(rho, k, kappa), dt);
}

TEST(StableTimeStep, FreePointsDoNotLimitTheStep) {
  const std::vector<double> rho{kDensity, kDensity}, none{0.0, 0.0};
  EXPECT_EQ(pd::stable_time_step(rho, none), std::numeric_limits<double>::infinity());
  // A point with only external stiffness κ: sqrt(2ρ/κ).
  const std::vector<double> kappa{0.0, 2e18};
  EXPECT_DOUBLE_EQ(pd::stable_time_step(rho, none, kappa), std::sqrt(2 * kDensity / 2e18));
}

}  // namespace
