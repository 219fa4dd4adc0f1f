// The Brazilian disc's sample (issue #23 item 1; docs/cement.md, "The Brazilian disc"):
// /sample@test and @thickness in the file, the stress area pdsolve divides by, wrap_sample's
// disc measure, cement_sample's disc cut from the test packing, and summary.csv's test column.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "geom/error.hpp"
#include "pd/cement_sample.hpp"
#include "pd/read_model.hpp"
#include "pd/report_csv.hpp"
#include "pd/wrap_sample.hpp"
#include "pd/write_model.hpp"
#include "test_cement_packing.hpp"
#include "test_support.hpp"
#include "../physics/pd_fixtures.hpp"

namespace {

constexpr double kD = 0.05, kT = 0.025, kH = 0.0033;

pd::Model disc_points() { return test::one_body_model(test::lattice_disc(kD, kT, kH), kH, test::cement(0.01)); }

TEST(BrazilianSample, TestAndThicknessSurviveTheFileAndAUniaxialFileHasNeither) {
  const auto dir = test::scratch_dir("brazilian_sample_io");
  pd::WrapOptions w;
  w.platen_mode = "rigid";
  w.test = "brazilian";
  pd::Model m = pd::wrap_sample(disc_points(), w);
  const std::string path = (dir / "disc.h5").string();
  pd::write_model(path, m);
  const pd::Model r = pd::read_model(path);
  EXPECT_EQ(r.sample->test, "brazilian");
  EXPECT_EQ(r.sample->thickness, m.sample->thickness);
  w.test = "uniaxial";
  pd::write_model(path, pd::wrap_sample(disc_points(), w));
  const pd::Model u = pd::read_model(path);
  EXPECT_EQ(u.sample->test, "uniaxial");
  EXPECT_EQ(u.sample->thickness, 0);
}

// σ = P/area: π D²/4 for the cylinder, π D t/2 for the disc, so that its stress is 2P/(π D t).
TEST(BrazilianSample, LoadedAreaMakesTheStressTheIndirectTensileStress) {
  pd::SampleInfo s;
  s.diameter = kD;
  EXPECT_DOUBLE_EQ(pd::loaded_area(s), 0.25 * std::numbers::pi * kD * kD);
  s.test = "brazilian";
  s.thickness = kT;
  const double P = 1000;
  EXPECT_DOUBLE_EQ(P / pd::loaded_area(s), 2 * P / (std::numbers::pi * kD * kT));
}

// The lattice disc of rockgen --disc and mesh2points: D from the rim, t from the faces, the
// platens at its lowest and highest points; a body thicker along x than across is refused.
TEST(BrazilianSample, WrapSampleMeasuresADiscOnItsEdge) {
  pd::WrapOptions w;
  w.platen_mode = "rigid";
  w.test = "brazilian";
  const pd::Model m = pd::wrap_sample(disc_points(), w);
  const pd::SampleInfo& s = *m.sample;
  double zlo = INFINITY, zhi = -INFINITY;
  for (std::size_t i = 0; i < m.points.size(); ++i)
    zlo = std::min(zlo, m.points.x[3 * i + 2] - m.points.radius[i]),
    zhi = std::max(zhi, m.points.x[3 * i + 2] + m.points.radius[i]);
  // The points ± h/2 (no surfaces): D within one spacing of 50 mm, t the cells' extent.
  EXPECT_NEAR(s.diameter, kD, kH);
  EXPECT_NEAR(s.thickness, 8 * kH, 1e-12);
  EXPECT_DOUBLE_EQ(s.platen_bottom, zlo);
  EXPECT_DOUBLE_EQ(s.platen_top, zhi);
  EXPECT_DOUBLE_EQ(s.height, zhi - zlo);
  EXPECT_EQ(s.axis[2], 1.0);
  pd::Model rod = test::one_body_model(test::lattice_box(20, 2, 2, kH), kH, test::cement(0.01));
  EXPECT_THROW(pd::wrap_sample(rod, w), geom::InputError);
}

// A bonds disc cut from the test packing: on its edge (x within t/2 of its centre, y and z
// within D/2 of its axis), rigid platens at its bottom and top, fractions of π D² t/4.
TEST(BrazilianSample, CementCutsADiscFromThePacking) {
  cement_test::PackingOptions po;
  po.spacing = 0.005;
  const pd::Model packing =
      cement_test::test_packing(po, std::filesystem::path(PDCGM_BINARY_DIR) / "tests" / "cement_packing");
  pd::CementSampleOptions opt;
  opt.scheme = "bonds";
  opt.test = "brazilian";
  opt.diameter = 0.04;
  opt.thickness = 0.02;
  opt.spacing = 0.005;
  opt.cement.cement_fraction = 0.05;
  opt.wrap.platen_mode = "rigid";
  pd::CementSummary sum;
  const pd::Model m = pd::cement_sample(packing, opt, &sum);
  const pd::SampleInfo& s = *m.sample;
  EXPECT_EQ(s.test, "brazilian");
  EXPECT_DOUBLE_EQ(s.diameter, 0.04);
  EXPECT_DOUBLE_EQ(s.thickness, 0.02);
  EXPECT_NEAR(s.cement_fraction, 0.05, 0.005);
  double zlo = INFINITY, zhi = -INFINITY;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const double* p = &m.points.x[3 * i];
    EXPECT_LE(std::abs(p[0] - s.center[0]), 0.5 * opt.thickness + 1e-9);
    EXPECT_LE(std::hypot(p[1] - s.center[1], p[2] - s.center[2]), 0.5 * opt.diameter * 1.001);
    zlo = std::min(zlo, p[2] - m.points.radius[i]), zhi = std::max(zhi, p[2] + m.points.radius[i]);
  }
  EXPECT_DOUBLE_EQ(s.platen_bottom, zlo);
  EXPECT_DOUBLE_EQ(s.platen_top, zhi);
  EXPECT_GT(zhi - zlo, 0.9 * opt.diameter);
  // A disc thicker than wide, or of no thickness, is refused before any work.
  opt.thickness = 0.05;
  EXPECT_THROW(pd::cement_sample(packing, opt), geom::InputError);
  opt.thickness = std::nan("");
  EXPECT_THROW(pd::cement_sample(packing, opt), geom::InputError);
}

TEST(BrazilianSample, SummaryCsvKeepsTheTestColumn) {
  const auto dir = test::scratch_dir("brazilian_sample_csv");
  pd::ResultRow a, b;
  a.file = "a.h5", b.file = "b.h5";
  a.scheme = b.scheme = "none";
  b.test = "brazilian";
  b.extra = {{"tensile_strength_pa", 2.1e7}};
  const std::string path = (dir / "summary.csv").string();
  pd::write_summary_csv(path, {a, b});
  const auto rows = pd::read_summary_csv(path);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].test, "uniaxial");
  EXPECT_EQ(rows[1].test, "brazilian");
  ASSERT_EQ(rows[1].extra.size(), 1u);
  EXPECT_EQ(rows[1].extra[0].first, "tensile_strength_pa");
}

}  // namespace
