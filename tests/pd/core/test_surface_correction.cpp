// The affine-consistent LPS (DESIGN §3.1): the affine fit recovers a homogeneous strain exactly,
// also at a corner point, whose family is one octant of a ball.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "lattice_bonds.hpp"
#include "pd/surface_correction.hpp"

namespace {

using pd_test::kHorizon;
using pd_test::kSpacing;

// A general strain: every component nonzero and distinct.
constexpr double kStrain[3][3] = {{1.0e-3, 2.0e-4, -3.0e-4}, {2.0e-4, -5.0e-4, 4.0e-4}, {-3.0e-4, 4.0e-4, 7.0e-4}};

std::vector<double> weighted_volumes(const pd_test::Lattice& l) {
  std::vector<double> m(l.bonds.points(), 0.0);
  for (std::size_t i = 0; i < m.size(); ++i)
    for (std::uint64_t k = l.bonds.offset[i]; k < l.bonds.offset[i + 1]; ++k)
      m[i] += double(l.bonds.weight[k]) * double(l.bonds.xi_len[k]) * double(l.bonds.xi_len[k]);
  return m;
}

// The fitted strain of point i under the affine field u = ε x: the moments of the bond
// extensions e = |ξ| n·ε·n, then the point's state.
std::array<double, 6> fitted_strain(const pd_test::Lattice& l, const pd::AffineLps& a, std::size_t i) {
  double moment[6] = {0, 0, 0, 0, 0, 0};
  for (std::uint64_t k = l.bonds.offset[i]; k < l.bonds.offset[i + 1]; ++k) {
    const std::size_t j = l.bonds.neighbor[k];
    const double len = l.bonds.xi_len[k];
    double n[3], r = 0;
    for (int c = 0; c < 3; ++c) {
      n[c] = l.x[3 * j + c] - l.x[3 * i + c];
      r += n[c] * n[c];
    }
    for (double& v : n) v /= std::sqrt(r);
    double nen = 0;
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) nen += n[p] * kStrain[p][q] * n[q];
    // Σ (ω V' e/|ξ|) ξ_a ξ_b with ξ = |ξ| n and e = |ξ| n·ε·n.
    const double f = double(l.bonds.weight[k]) * nen * len * len;
    const int ab[6][2] = {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};
    for (int c = 0; c < 6; ++c) moment[c] += f * n[ab[c][0]] * n[ab[c][1]];
  }
  std::array<double, 6> strain{}, t{};
  pd::affine_lps_point_state(&a.p_inv[21 * i], moment, 30e9, 20e9, 1.0, strain.data(), t.data());
  return strain;
}

void expect_strain(const std::array<double, 6>& s) {
  const double want[6] = {kStrain[0][0], kStrain[1][1], kStrain[2][2],
                          2 * kStrain[1][2], 2 * kStrain[0][2], 2 * kStrain[0][1]};
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(s[c], want[c], 1e-12) << "component " << c;
}

TEST(SurfaceCorrection, AffineFitRecoversAHomogeneousStrainAtACorner) {
  const pd_test::Lattice l = pd_test::cubic_lattice(7, kSpacing, kHorizon);
  // κ of a corner is large (its family is an octant): keep the fit there for the check.
  const pd::AffineLps a = pd::affine_lps_setup(l.x, l.bonds, weighted_volumes(l), 1e9);
  ASSERT_EQ(a.lps_mode[0], 0);
  EXPECT_GT(a.stiffness_factor[0], 1.0);
  expect_strain(fitted_strain(l, a, 0));
  // The centre (full family) too.
  const std::size_t centre = (3 * 7 + 3) * 7 + 3;
  ASSERT_EQ(a.lps_mode[centre], 0);
  expect_strain(fitted_strain(l, a, centre));
}

TEST(SurfaceCorrection, OneSidedFamiliesFallBackToPlainLps) {
  const pd_test::Lattice l = pd_test::cubic_lattice(7, kSpacing, kHorizon);
  const pd::AffineLps a = pd::affine_lps_setup(l.x, l.bonds, weighted_volumes(l), 1.5);
  const std::size_t centre = (3 * 7 + 3) * 7 + 3;
  EXPECT_EQ(a.lps_mode[0], 1);
  EXPECT_DOUBLE_EQ(a.stiffness_factor[0], 1.0);
  EXPECT_EQ(a.lps_mode[centre], 0);
}

}  // namespace
