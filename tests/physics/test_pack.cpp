// The paper's packing (§4.1; issue "pack"): 70 particles of 12–20 mm in a 50 mm mould under
// gravity, rigid model. Rock fraction in the central region within [0.48, 0.58] at μ = 0.5
// (paper: 0.52), denser at μ = 0.4 (paper: 0.55), for the NIST particles and for rockgen
// rocks; penetrations small and every particle inside the mould. One packing per (set, μ),
// cached (pack_fixtures.hpp) and shared by the assertions.
//
// A 70-particle packing costs 3–5 min of CPU on a loaded 2-core machine (docs/pack.md §7),
// over the test suite's budget, so the PackPaper tests run only with PDCGM_PACK_PAPER=1
// (and skip otherwise, saying so); PackSmall runs always: 24 rockgen rocks to rest, the same
// penetration and mould bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>

#include "pack_fixtures.hpp"
#include "pd/mould.hpp"
#include "pd/pack_overlap.hpp"

namespace {

// Mean volume-equivalent diameter d̄ = mean (6V/π)^(1/3) of the bodies (the issue's "mean
// particle size").
double mean_size(const pd::Model& m) {
  std::vector<double> vol(m.bodies.size(), 0.0);
  for (std::size_t i = 0; i < m.points.size(); ++i) vol[m.points.body[i]] += m.points.volume[i];
  double s = 0;
  for (double v : vol) s += std::cbrt(6 * v / std::numbers::pi);
  return s / static_cast<double>(vol.size());
}

// The band of the issue around the paper's 0.52: ±0.05 holds what differs from the paper and
// is not a defect: other particle shapes (ours: NIST limestone or rockgen; the paper's: its
// own scans), the central region's few particles (about 8 particles' worth of volume in a
// 15 mm core: one particle more or less moves the fraction by ~0.03), and the contact model.
constexpr double kBandLow = 0.48, kBandHigh = 0.58;

void expect_paper_band(const std::string& set) {
  const pd::Model p = pack_test::paper_packing(set, 0.5);
  ASSERT_TRUE(p.packing.has_value());
  EXPECT_EQ(p.bodies.size(), 70u);
  const double phi = p.packing->rock_fraction;
  std::printf("%s, mu 0.5: rock fraction %.4f, coordination %.2f\n", set.c_str(), phi, p.packing->coordination_number);
  EXPECT_GE(phi, kBandLow);
  EXPECT_LE(phi, kBandHigh);
}

void expect_denser_at_lower_friction(const std::string& set) {
  const double phi5 = pack_test::paper_packing(set, 0.5).packing->rock_fraction;
  const double phi4 = pack_test::paper_packing(set, 0.4).packing->rock_fraction;
  std::printf("%s: rock fraction %.4f at mu 0.4, %.4f at mu 0.5\n", set.c_str(), phi4, phi5);
  // The paper's difference is 0.03; a strict ">" on one seed each is what the issue asks.
  EXPECT_GT(phi4, phi5);
}

void expect_small_overlaps(const pd::Model& p, const std::string& set) {
  const double d = mean_size(p);
  const pd::Mould mould{p.packing->mould_diameter, p.packing->mould_floor_z};
  const pd::PackingOverlap o = pd::packing_overlap(p.bodies.surface, mould);
  std::printf("%s: largest penetration %.2f %% of d = %.2f mm (bodies %d in %d), outside the mould %.2f %%\n",
              set.c_str(), 100 * o.max_penetration / d, 1e3 * d, o.body_a, o.body_b,
              100 * o.max_mould_penetration / d);
  // The bound: 5 % of d̄.
  EXPECT_LT(o.max_penetration, 0.05 * d);
  // "Inside the mould": no surface vertex beyond the wall or below the floor by more than
  // the same 5 % of d̄ a contact may press into a neighbour (the wall is a penalty contact on
  // balls tangent to the surface from inside: the surface between the balls and the overlap
  // under the column's weight may reach past it), and every centroid well inside.
  EXPECT_LT(o.max_mould_penetration, 0.05 * d);
  std::vector<double> vol(p.bodies.size(), 0.0), c(3 * p.bodies.size(), 0.0);
  for (std::size_t i = 0; i < p.points.size(); ++i) {
    const int b = p.points.body[i];
    vol[b] += p.points.volume[i];
    for (int k = 0; k < 3; ++k) c[3 * b + k] += p.points.volume[i] * p.points.x[3 * i + k];
  }
  for (std::size_t b = 0; b < vol.size(); ++b) {
    const double x = c[3 * b] / vol[b], y = c[3 * b + 1] / vol[b], z = c[3 * b + 2] / vol[b];
    EXPECT_LT(std::hypot(x, y), 0.5 * mould.diameter) << "body " << b;
    EXPECT_GT(z, mould.floor_z) << "body " << b;
  }
}

bool paper_enabled() {
  const char* e = std::getenv("PDCGM_PACK_PAPER");
  return e && std::string(e) == "1";
}
#define REQUIRE_PAPER()                                                                     \
  if (!paper_enabled()) GTEST_SKIP() << "70-particle packing: set PDCGM_PACK_PAPER=1 to run it"

}  // namespace

TEST(PackSmall, RockgenAtRestSmallPenetrationInsideMould) {
  // 24 rockgen rocks (one of each shape) in the 50 mm mould: a bed of about 5 layers.
  const pd::Model p = pack_test::cached("rockgen24_mu0.50", [] {
    pd::PackOptions o;
    o.count = 24;
    pd::PackReport r;
    pd::Model m = pd::pack(pack_test::rockgen_particles(), o, &r);
    // The packing must come to rest well before max_time (5 s; this bed took ~1.2 s).
    EXPECT_TRUE(r.converged) << "kinetic " << r.kinetic_ratio << ", unbalanced " << r.unbalanced;
    return m;
  });
  ASSERT_EQ(p.bodies.size(), 24u);
  expect_small_overlaps(p, "rockgen, 24");
  // Friction holds the particles in contact with several neighbours (the floor and wall not
  // counted): fewer than 2 contacts per particle would mean a loose, unsettled bed.
  EXPECT_GT(p.packing->coordination_number, 2.0);
}

TEST(PackPaper, NistFractionInPaperBand) {
  REQUIRE_PAPER();
  if (test::nist_dir().empty()) GTEST_SKIP() << "NIST MA111 data absent (PDCGM_NIST_DIR)";
  expect_paper_band("nist");
}

TEST(PackPaper, NistDenserAtLowerFriction) {
  REQUIRE_PAPER();
  if (test::nist_dir().empty()) GTEST_SKIP() << "NIST MA111 data absent (PDCGM_NIST_DIR)";
  expect_denser_at_lower_friction("nist");
}

TEST(PackPaper, NistSmallPenetrationInsideMould) {
  REQUIRE_PAPER();
  if (test::nist_dir().empty()) GTEST_SKIP() << "NIST MA111 data absent (PDCGM_NIST_DIR)";
  expect_small_overlaps(pack_test::paper_packing("nist", 0.5), "nist");
}

TEST(PackPaper, RockgenFractionInPaperBand) {
  REQUIRE_PAPER();
  expect_paper_band("rockgen");
}

// The issue asks for μ 0.4 denser than μ 0.5 on one set; rockgen is that set only when the
// NIST data is absent (a fourth 70-particle packing is too dear).
TEST(PackPaper, RockgenDenserAtLowerFriction) {
  REQUIRE_PAPER();
  if (!test::nist_dir().empty()) GTEST_SKIP() << "checked on the NIST particles";
  expect_denser_at_lower_friction("rockgen");
}

TEST(PackPaper, RockgenSmallPenetrationInsideMould) {
  REQUIRE_PAPER();
  expect_small_overlaps(pack_test::paper_packing("rockgen", 0.5), "rockgen");
}
