// The Mohr–Coulomb fit of postproc's triaxial report (pd/triaxial_report.hpp): φ and c back
// from peaks on an exact envelope, least squares on scattered ones, and the refusals; the
// envelope's plot draws the peaks as markers and the fit as a line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "geom/error.hpp"
#include "pd/plot.hpp"
#include "pd/triaxial_report.hpp"
#include "test_support.hpp"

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

// Two packings at each of three pressures (the triaxial campaign's groups): a line through
// the peaks in σ₃ order would zig-zag between the packings at each σ₃, so the peaks are
// markers only (CurveStyle::points) and the fitted envelope stays a line (the default).
TEST(TriaxialReport, EnvelopePlotDrawsPeaksAsMarkersAndTheFitAsALine) {
  if (!pd::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed (gnuplot-nox)";
  const auto dir = test::scratch_dir("triaxial_report_markers");
  std::vector<pd::TriaxialPeak> peaks;
  std::vector<pd::CurveSeries> curves;
  for (double p : {0.0, 1e6, 2e6})
    for (int packing = 1; packing <= 2; ++packing) {
      const double s1 = 10e6 + 3 * p + (packing == 1 ? 0.5e6 : -0.5e6);
      peaks.push_back({"clogs-0.265-seed" + std::to_string(packing) + "-p" + std::to_string(int(p)), "clogs, 26.5 %",
                       p, s1, 3e-3});
      curves.push_back({peaks.back().name, {0, 3e-3}, {0, s1 - p}, ""});
    }
  std::vector<std::string> files, warnings;
  pd::write_triaxial_report(peaks, curves, dir.string(), true, {}, files, warnings);
  EXPECT_TRUE(warnings.empty());
  const std::string gp = test::read_file(dir / "mohr_coulomb.gp");
  EXPECT_NE(gp.find("index 0 using 1:2 with points linetype 1 pointtype 7 title 'clogs, 26.5 %: peaks'"),
            std::string::npos)
      << gp;
  EXPECT_NE(gp.find("index 1 using 1:2 with lines linetype 1 dashtype 2 title 'clogs, 26.5 %: fit"), std::string::npos)
      << gp;
  EXPECT_EQ(gp.find("index 0 using 1:2 with lines"), std::string::npos) << gp;
  // Every peak is in the data, the envelope's line from σ₃ = 0 to the highest σ₃.
  const std::string dat = test::read_file(dir / "mohr_coulomb.dat");
  for (const char* row : {"\n0 10.5\n", "\n0 9.5\n", "\n2 16.5\n", "\n2 15.5\n", "\n0 10\n2 16\n"})
    EXPECT_NE(dat.find(row), std::string::npos) << row << " in\n" << dat;
  EXPECT_TRUE(std::filesystem::file_size(dir / "mohr_coulomb.png") > 0);
  // The stress–strain plots keep their lines: q_strain.gp has no markers.
  const std::string q = test::read_file(dir / "q_strain.gp");
  EXPECT_EQ(q.find("with points"), std::string::npos) << q;
}

}  // namespace
