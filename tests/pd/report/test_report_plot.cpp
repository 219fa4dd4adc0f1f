#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "geom/error.hpp"
#include "pd/plot.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

/// Width and height from a PNG's IHDR chunk, or {0, 0} when the file is not a PNG.
std::pair<unsigned, unsigned> png_size(const fs::path& p) {
  const std::string s = test::read_file(p);
  if (s.size() < 24 || s.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || s.compare(12, 4, "IHDR") != 0)
    return {0, 0};
  auto be32 = [&](std::size_t i) {
    return (unsigned(static_cast<unsigned char>(s[i])) << 24) |
           (unsigned(static_cast<unsigned char>(s[i + 1])) << 16) |
           (unsigned(static_cast<unsigned char>(s[i + 2])) << 8) |
           unsigned(static_cast<unsigned char>(s[i + 3]));
  };
  return {be32(16), be32(20)};
}

/// A brittle curve: linear to σ_c at ε_p, then a drop.
pd::CurveSeries curve(const std::string& label, double sc, double eps_p) {
  pd::CurveSeries c;
  c.label = label;
  for (int k = 0; k <= 100; ++k) {
    const double e = eps_p * k / 100.0;
    c.strain.push_back(e);
    c.stress.push_back(sc * k / 100.0);
  }
  for (int k = 1; k <= 20; ++k) {
    c.strain.push_back(eps_p * (1 + 0.01 * k));
    c.stress.push_back(sc * (1 - 0.03 * k));
  }
  return c;
}

pd::ResultRow plot_row(const std::string& scheme, double phi, double ucs, double e) {
  pd::ResultRow r;
  r.file = scheme + std::to_string(phi) + ".h5";
  r.scheme = scheme;
  r.cement_fraction = phi;
  r.ucs = ucs;
  r.youngs_modulus = e;
  r.strain_at_peak = 3e-3;
  return r;
}

std::vector<pd::ResultRow> sweep_rows() {
  std::vector<pd::ResultRow> rows;
  const double phis[] = {0.02, 0.05, 0.10, 0.15, 0.30, 0.50};
  for (double phi : phis)
    for (int s = 0; s < 3; ++s) {
      const double f = 1 + 0.05 * (s - 1);
      rows.push_back(plot_row("bonds", phi, f * 170e6 * phi, f * 40e9 * phi));
      rows.push_back(plot_row("clogs", phi, f * 110e6 * phi, f * 30e9 * phi));
    }
  rows.push_back(plot_row("clogs-defects", 0.165, 9e6, 3e9));  // a group of one: no error bar
  return rows;
}

}  // namespace

TEST(ReportPlot, DrawsThreePngsWithDataAndScripts) {
  if (!pd::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed (gnuplot-nox)";
  const auto dir = test::scratch_dir("report_plot");
  std::vector<pd::CurveSeries> curves{curve("bonds, φ = 15 %", 20e6, 2e-3),
                                      curve("bonds, φ = 15 %", 22e6, 2.2e-3),
                                      curve("clogs 'quoted', φ = 30 %", 45e6, 3e-3)};
  pd::plot_stress_strain((dir / "stress_strain.png").string(), curves);
  const auto rows = sweep_rows();
  const std::vector<pd::MeasuredPoint> measured{{0.15, 18e6, 5e9, 2e6, 0.5e9},
                                                {0.30, 40e6, std::nan(""), 3e6, std::nan("")},
                                                {1.0, 85e6, 20e9, std::nan(""), std::nan("")}};
  pd::plot_vs_cement((dir / "ucs_vs_cement.png").string(), rows, pd::CementPlot::ucs, measured);
  pd::plot_vs_cement((dir / "modulus_vs_cement.png").string(), rows,
                     pd::CementPlot::youngs_modulus, measured);
  for (const char* stem : {"stress_strain", "ucs_vs_cement", "modulus_vs_cement"}) {
    SCOPED_TRACE(stem);
    const auto size = png_size(dir / (std::string(stem) + ".png"));
    EXPECT_EQ(size.first, 1200u);  // PlotOptions default
    EXPECT_EQ(size.second, 900u);
    EXPECT_GT(fs::file_size(dir / (std::string(stem) + ".png")), 5000u);  // not a blank image
    EXPECT_TRUE(fs::exists(dir / (std::string(stem) + ".dat")));
    EXPECT_TRUE(fs::exists(dir / (std::string(stem) + ".gp")));
    EXPECT_FALSE(fs::exists(dir / (std::string(stem) + ".png.tmp")));
    EXPECT_FALSE(fs::exists(dir / (std::string(stem) + ".gnuplot.log")));
  }
  // Data in the plotted units: strain %, stress MPa; 3 blocks; one legend entry per label.
  const std::string dat = test::read_file(dir / "stress_strain.dat");
  EXPECT_TRUE(test::contains(dat, "\n0.2 20\n")) << "peak of curve 0 at 0.2 %, 20 MPa";
  const std::string gp = test::read_file(dir / "stress_strain.gp");
  EXPECT_TRUE(test::contains(gp, "index 2"));
  EXPECT_TRUE(test::contains(gp, "title 'clogs ''quoted'', φ = 30 %'"));
  EXPECT_EQ(gp.find("title 'bonds"), gp.rfind("title 'bonds"));  // the label appears once
  // UCS data: bonds at 15 %: mean 25.5 MPa of (0.95, 1, 1.05)·25.5, sample std 0.05·25.5.
  const std::string udat = test::read_file(dir / "ucs_vs_cement.dat");
  EXPECT_TRUE(test::contains(udat, "\n15 25.5 1.275 3\n")) << udat;
  EXPECT_TRUE(test::contains(udat, "\n16.5 9 NaN 1\n")) << udat;         // group of one: no bar
  EXPECT_TRUE(test::contains(udat, "# measured\n")) << udat;
  // Pure cement (85 MPa against CGM's 9–45) is named above the axes, not drawn on them.
  EXPECT_FALSE(test::contains(udat, "\n100 ")) << udat;
  const std::string ugp = test::read_file(dir / "ucs_vs_cement.gp");
  EXPECT_TRUE(test::contains(ugp, "Pure materials, off these axes:\\nmeasured (φ = 100 %): 85 MPa")) << ugp;
  EXPECT_TRUE(test::contains(ugp, "title 'scheme 1: bonds (n = 3)'")) << ugp;
  EXPECT_TRUE(test::contains(ugp, "set key below")) << ugp;
  // Modulus in GPa; the 30 % measured point has no modulus and is left out.
  const std::string edat = test::read_file(dir / "modulus_vs_cement.dat");
  ASSERT_NE(edat.find("# measured"), std::string::npos);
  const std::string emeas = edat.substr(edat.find("# measured"));
  EXPECT_TRUE(test::contains(emeas, "\n15 5 0.5\n")) << emeas;
  EXPECT_TRUE(test::contains(test::read_file(dir / "modulus_vs_cement.gp"), "measured (φ = 100 %): 20 GPa")) << edat;
  EXPECT_FALSE(test::contains(emeas, "\n30 ")) << emeas;
}

TEST(ReportPlot, ScriptRedrawsOnItsOwnAndBothTerminalsWork) {
  if (!pd::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed (gnuplot-nox)";
  const auto dir = test::scratch_dir("report_plot_rerun");
  pd::PlotOptions opt;
  opt.terminal = "png";  // libgd, the fallback
  opt.width = 800;
  opt.height = 600;
  pd::plot_stress_strain((dir / "curves.png").string(), {curve("a", 10e6, 1e-3)}, opt);
  EXPECT_EQ(png_size(dir / "curves.png"), (std::pair<unsigned, unsigned>{800, 600}));
  // A user restyles: rerun the written script in its folder.
  fs::remove(dir / "curves.png");
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot curves.gp > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(png_size(dir / "curves.png"), (std::pair<unsigned, unsigned>{800, 600}));
  opt.terminal = "pngcairo";
  pd::plot_stress_strain((dir / "curves.png").string(), {curve("a", 10e6, 1e-3)}, opt);
  EXPECT_EQ(png_size(dir / "curves.png"), (std::pair<unsigned, unsigned>{800, 600}));
}

TEST(ReportPlot, MissingOrFailingGnuplotIsANamedError) {
  const auto dir = test::scratch_dir("report_plot_errors");
  pd::PlotOptions opt;
  opt.gnuplot = (dir / "no-such-gnuplot").string();
  std::string msg = test::input_error_of(
      [&] { pd::plot_stress_strain((dir / "s.png").string(), {curve("a", 1e6, 1e-3)}, opt); });
  EXPECT_TRUE(test::contains(msg, "gnuplot not found: install gnuplot-nox")) << msg;
  EXPECT_TRUE(fs::exists(dir / "s.gp"));  // the script is there to run by hand later

  // A "gnuplot" that fails: its message reaches the error.
  const auto fake = dir / "fake-gnuplot";
  std::ofstream(fake) << "#!/bin/sh\necho 'line 3: undefined variable: boom' >&2\nexit 1\n";
  ::chmod(fake.c_str(), 0755);
  opt.gnuplot = fake.string();
  msg = test::input_error_of(
      [&] { pd::plot_stress_strain((dir / "s.png").string(), {curve("a", 1e6, 1e-3)}, opt); });
  EXPECT_TRUE(test::contains(msg, "exited with status 1")) << msg;
  EXPECT_TRUE(test::contains(msg, "undefined variable: boom")) << msg;
  EXPECT_FALSE(fs::exists(dir / "s.png"));

  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::plot_stress_strain((dir / "s.png").string(), {}); }),
                  "no stress–strain curves"));
  pd::CurveSeries bad = curve("a", 1e6, 1e-3);
  bad.stress.pop_back();
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::plot_stress_strain((dir / "s.png").string(), {bad}); }),
                  "same non-zero number"));
  EXPECT_TRUE(test::contains(test::input_error_of([&] {
                    pd::plot_vs_cement((dir / "u.png").string(), {}, pd::CementPlot::ucs);
                  }),
                  "nothing to plot"));
}

// A scheme's curves (stress_strain_<scheme>.png): a colour per family (fraction), a dash
// pattern per seed within it, each seed its own legend entry, the title above the axes; a
// legend of more than two rows makes the image taller instead of squeezing the axes.
TEST(ReportPlot, CurvesOfAFamilyShareAColourAndDifferInDash) {
  if (!pd::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed (gnuplot-nox)";
  const auto dir = test::scratch_dir("report_plot_families");
  std::vector<pd::CurveSeries> curves;
  for (const char* phi : {"10", "20", "30"})
    for (int seed = 1; seed <= 3; ++seed) {
      pd::CurveSeries c = curve(std::string("φ = ") + phi + " %, seed " + std::to_string(seed), 1e6 * seed, 1e-3);
      c.family = std::string("φ = ") + phi + " %";
      curves.push_back(c);
    }
  pd::plot_stress_strain((dir / "s.png").string(), curves, {}, "scheme 1: bonds");
  const std::string gp = test::read_file(dir / "s.gp");
  EXPECT_TRUE(test::contains(gp, "set title \"scheme 1: bonds\"")) << gp;
  EXPECT_TRUE(test::contains(gp, "index 0 using 1:2 with lines linetype 1 dashtype 1 title 'φ = 10 %, seed 1'")) << gp;
  EXPECT_TRUE(test::contains(gp, "index 2 using 1:2 with lines linetype 1 dashtype 3 title 'φ = 10 %, seed 3'")) << gp;
  EXPECT_TRUE(test::contains(gp, "index 4 using 1:2 with lines linetype 2 dashtype 2 title 'φ = 20 %, seed 2'")) << gp;
  // 9 entries: 3 rows, one more than fits the default height.
  const auto size = png_size(dir / "s.png");
  EXPECT_EQ(size.first, 1200u);
  EXPECT_EQ(size.second, 900u + 26u);
}
