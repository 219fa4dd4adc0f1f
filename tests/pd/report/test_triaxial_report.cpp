// The Mohr–Coulomb fit of postproc's triaxial report (pd/triaxial_report.hpp): φ and c back
// from peaks on an exact envelope, least squares on scattered ones, and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "geom/error.hpp"
#include "pd/triaxial_report.hpp"

namespace {

// φ = 30°, c = 5 MPa: k = (1 + ½)/(1 − ½) = 3, σ_c' = 2c cos φ/(1 − sin φ) = 10 sqrt(3) MPa.
TEST(MohrCoulombFit, RecoversFrictionAngleAndCohesionFromExactPeaks) {
  const double phi = std::numbers::pi / 6, c = 5e6;
  const double k = (1 + std::sin(phi)) / (1 - std::sin(phi)), sc = 2 * c * std::cos(phi) / (1 - std::sin(phi));
  std::vector<double> s3 = {0, 1e6, 2e6, 4e6}, s1;
  for (double p : s3) s1.push_back(sc + k * p);
  const pd::MohrCoulombFit f = pd::fit_mohr_coulomb(s3, s1);
  EXPECT_EQ(f.n, 4u);
  EXPECT_NEAR(f.k, 3.0, 1e-12);
  EXPECT_NEAR(f.sigma_c, 10e6 * std::sqrt(3.0), 1e-3);
  EXPECT_NEAR(f.friction_angle, phi, 1e-12);
  EXPECT_NEAR(f.cohesion, c, 1e-4);
  EXPECT_NEAR(f.rms_residual, 0, 1e-4);
}

// Symmetric scatter ±e about the line at each σ₃ leaves the least-squares line on it, with an
// rms residual of e.
TEST(MohrCoulombFit, LeastSquaresThroughScatter) {
  const std::vector<double> s3 = {0, 0, 2e6, 2e6}, s1 = {10e6 + 1e5, 10e6 - 1e5, 18e6 + 1e5, 18e6 - 1e5};
  const pd::MohrCoulombFit f = pd::fit_mohr_coulomb(s3, s1);
  EXPECT_NEAR(f.k, 4.0, 1e-9);
  EXPECT_NEAR(f.sigma_c, 10e6, 1e-3);
  EXPECT_NEAR(f.rms_residual, 1e5, 1e-3);
}

TEST(MohrCoulombFit, RefusesOnePressureAndStrengthNotRising) {
  const std::vector<double> one = {2e6, 2e6}, s1 = {10e6, 11e6};
  EXPECT_THROW(pd::fit_mohr_coulomb(one, s1), geom::InputError);
  const std::vector<double> s3 = {0, 2e6}, flat = {10e6, 11e6};  // k = 0.5
  EXPECT_THROW(pd::fit_mohr_coulomb(s3, flat), geom::InputError);
  const std::vector<double> short3 = {0};
  EXPECT_THROW(pd::fit_mohr_coulomb(short3, s1), geom::InputError);
}

}  // namespace
