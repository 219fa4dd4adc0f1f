// pd/lanczos.hpp: the largest eigenvalue of a symmetric operator, against closed forms and a
// dense eigensolver.
#include <gtest/gtest.h>

// GCC 12 warns about the deliberately undefined operands inside its own AVX-512 headers,
// which Eigen pulls in (as in surface_correction.cpp).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "pd/lanczos.hpp"

namespace {

double plain_dot(std::span<const double> a, std::span<const double> b) {
  double s = 0;
  for (std::size_t k = 0; k < a.size(); ++k) s += a[k] * b[k];
  return s;
}

// Random symmetric tridiagonal matrices (n = 1…40, entries of both signs): the bisection's
// top eigenvalue is the dense solver's to 1e-13 of the spectrum's scale.
TEST(Lanczos, TridiagonalTopEigenvalueIsTheDenseSolvers) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> d(-2, 3);
  for (int n : {1, 2, 3, 7, 40}) {
    std::vector<double> a(n), b(n > 1 ? n - 1 : 0);
    for (double& x : a) x = d(rng);
    for (double& x : b) x = d(rng);
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, n);
    for (int k = 0; k < n; ++k) T(k, k) = a[k];
    for (int k = 0; k + 1 < n; ++k) T(k, k + 1) = T(k + 1, k) = b[k];
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(T).eigenvalues();
    const double scale = ev.cwiseAbs().maxCoeff();
    EXPECT_NEAR(pd::tridiagonal_largest_eigenvalue(a, b), ev.maxCoeff(), 1e-13 * scale) << "n = " << n;
  }
}

// A chain of n = 300 unit masses and unit springs, fixed at both ends: λ_max = 2 − 2cos(nπ/(n+1)),
// the top of a spectrum whose eigenvalues crowd there (the next is 1e-4 of it below): the
// hard case, where the Ritz value creeps up. It stays below λ_max and reaches it within 1e-4
// (measured 7.5e-5 after the 200 iterations, which also end the loop: not converged to the
// default tolerance, and said so). A 1e-4 short ω² is a step 5e-5 too long, against the
// safety factor's 30 %.
TEST(Lanczos, TopOfAChainsSpectrumFromBelow) {
  const int n = 300;
  auto apply = [&](std::span<const double> q, std::span<double> out) {
    for (int k = 0; k < n; ++k) out[k] = 2 * q[k] - (k > 0 ? q[k - 1] : 0.0) - (k + 1 < n ? q[k + 1] : 0.0);
  };
  std::vector<double> start(n);
  std::mt19937_64 rng(1);
  for (double& x : start) x = std::uniform_real_distribution<double>(-0.5, 0.5)(rng);
  const pd::LanczosResult r = pd::largest_eigenvalue(start, apply, plain_dot);
  const double exact = 2 - 2 * std::cos(n * std::numbers::pi / (n + 1));
  std::printf("chain: %.10g against %.10g after %d iterations\n", r.eigenvalue, exact, r.iterations);
  EXPECT_LE(r.eigenvalue, exact * (1 + 1e-12));
  EXPECT_NEAR(r.eigenvalue, exact, 1e-4 * exact);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, pd::LanczosOptions{}.max_iterations);
}

// A diagonal operator with one isolated top eigenvalue, in a weighted inner product (the
// mass-weighted one of M⁻¹K): found to 1e-10; a 2-dimensional space becomes invariant at
// once.
TEST(Lanczos, WeightedInnerProductAndInvariantSpace) {
  const std::vector<double> w{1, 2, 3, 4, 5}, lambda{1, 2, 3, 4, 50};
  auto dot = [&](std::span<const double> a, std::span<const double> b) {
    double s = 0;
    for (std::size_t k = 0; k < a.size(); ++k) s += w[k] * a[k] * b[k];
    return s;
  };
  auto apply = [&](std::span<const double> q, std::span<double> out) {
    for (std::size_t k = 0; k < q.size(); ++k) out[k] = lambda[k] * q[k];
  };
  const pd::LanczosResult r = pd::largest_eigenvalue({1, 1, 1, 1, 1}, apply, dot);
  EXPECT_NEAR(r.eigenvalue, 50, 1e-10 * 50);
  const pd::LanczosResult two = pd::largest_eigenvalue({0, 1, 0, 0, 1}, apply, dot);
  EXPECT_TRUE(two.converged);
  EXPECT_LE(two.iterations, 3);
  EXPECT_NEAR(two.eigenvalue, 50, 1e-10 * 50);
  EXPECT_THROW(pd::largest_eigenvalue({0, 0, 0, 0, 0}, apply, dot), std::invalid_argument);
}

}  // namespace
