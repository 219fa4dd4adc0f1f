#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "geom/error.hpp"
#include "pd/make_report.hpp"
#include "pd/report_csv.hpp"
#include "pd/plot.hpp"
#include "pd/result_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

/// A result file with a synthetic curve: σ = E ε up to the UCS, then a linear drop to 60 %.
/// ext > 0: also /history/strain_extensometer = ext · ε (the middle half strained ext times as
/// much as the whole); 0: none, as in a file written before pdsolve measured it. A frame every
/// `frame_every` rows (the peak is row 100); `seed` goes to /sample.
void synthetic_result(const std::string& path, double E, double ucs, const std::string& scheme,
                      double fraction, bool nan = false, double ext = 0, int frame_every = 50,
                      std::uint64_t seed = 0) {
  pd::Model m;
  m.info.stage = pd::Stage::sample;
  m.materials = {pd::default_material("rock")};
  m.bodies.kind = {0};
  m.bodies.material = {0};
  m.bodies.name = {"b"};
  m.bodies.surface.resize(1);
  m.bodies.volume_correction = {1.0};
  m.points.x = {0, 0, 0, 0.001, 0, 0};
  m.points.volume = {1e-9, 1e-9};
  m.points.radius = {5e-4, 5e-4};
  m.points.body = {0, 0};
  m.points.surface = {0, 0};
  m.points.normal = std::vector<double>(6, 0.0);
  pd::SampleInfo s;
  s.scheme = scheme;
  s.target_cement_fraction = fraction;
  s.cement_fraction = fraction + 0.001;
  s.seed = seed;
  m.sample = s;
  pd::ResultWriter w(path, m, "test");
  pd::History h;
  const double eps_peak = ucs / E;
  for (int k = 0; k <= 150; ++k) {
    double eps = eps_peak * k / 100.0;
    double sig = k <= 100 ? E * eps : ucs * (1.0 - 0.4 * (k - 100) / 50.0);
    if (nan && k == 42) sig = std::nan("");
    std::vector<std::pair<std::string, double>> row = {{"step", double(k)}, {"t", 1e-3 * k}, {"strain", eps}, {"stress", sig}};
    if (ext > 0) row.emplace_back("strain_extensometer", ext * eps);
    h.append(row);
    if (k % frame_every == 0) {
      pd::Frame f;
      f.step = k;
      f.t = 1e-3 * k;
      f.u = std::vector<double>(6, 1e-6 * k);
      f.v = std::vector<double>(6, 0.0);
      f.damage = {0.0, k / 150.0};
      w.write_frame(f);
    }
  }
  w.finish(h, {});
}

}  // namespace

TEST(MakeReport, RecoversUcsAndModulusAndWritesTheFolder) {
  auto dir = test::scratch_dir("make_report");
  synthetic_result((dir / "a.h5").string(), 20e9, 60e6, "bonds", 0.05);
  synthetic_result((dir / "b.h5").string(), 24e9, 70e6, "bonds", 0.05);
  pd::ReportOptions opt;
  opt.plots = pd::gnuplot_available();
  auto rep = pd::make_report({(dir / "a.h5").string(), (dir / "b.h5").string()},
                             (dir / "report").string(), opt);
  ASSERT_EQ(rep.rows.size(), 2u);
  // A straight line through the window: least squares is exact up to round-off.
  EXPECT_NEAR(rep.rows[0].ucs, 60e6, 60e6 * 1e-12);
  EXPECT_NEAR(rep.rows[0].youngs_modulus, 20e9, 20e9 * 1e-9);
  EXPECT_NEAR(rep.rows[1].youngs_modulus, 24e9, 24e9 * 1e-9);
  EXPECT_DOUBLE_EQ(rep.rows[0].cement_fraction, 0.05);
  ASSERT_EQ(rep.groups.size(), 1u);
  EXPECT_NEAR(rep.groups[0].ucs.mean, 65e6, 1e-3);
  EXPECT_EQ(rep.groups[0].ucs.n, 2u);
  for (const char* f : {"summary.csv", "groups.csv", "a_peak.xmf", "a_end.xmf"})
    EXPECT_TRUE(fs::exists(dir / "report" / f)) << f;
  if (opt.plots) {
    for (const char* f : {"stress_strain.png", "ucs_vs_cement.png", "modulus_vs_cement.png"})
      EXPECT_GT(fs::file_size(dir / "report" / f), 1000u) << f;
  }
}

TEST(MakeReport, NamesTheFileWithNaNs) {
  auto dir = test::scratch_dir("make_report_nan");
  synthetic_result((dir / "bad.h5").string(), 20e9, 60e6, "clogs", 0.1, true);
  pd::ReportOptions opt;
  opt.plots = false;
  try {
    pd::make_report({(dir / "bad.h5").string()}, (dir / "report").string(), opt);
    FAIL() << "expected an error";
  } catch (const geom::InputError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("bad.h5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;
  }
}

namespace {

/// The cells of line `line` (0: the header) of a CSV without quoted cells.
std::vector<std::string> csv_line(const fs::path& path, int line) {
  std::ifstream in(path);
  std::string text;
  for (int k = 0; k <= line; ++k) std::getline(in, text);
  std::vector<std::string> cells;
  std::stringstream ss(text);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  if (!text.empty() && text.back() == ',') cells.emplace_back();
  return cells;
}

double extra_of(const pd::ResultRow& r, const std::string& name) {
  for (const auto& [k, v] : r.extra)
    if (k == name) return v;
  return -1;  // absent: no test value is negative
}

}  // namespace

// Ē both ways (window fit, tangent at 0.5 σ_c) from both strains. The synthetic middle half
// strains 0.8× as much as the platen strain says (bedding outside it), so its moduli are
// E/0.8 = 1.25 E; the curve is straight, so the tangent equals the window fit. A result
// without /history/strain_extensometer (an older pdsolve) gets empty extensometer cells.
TEST(MakeReport, ReportsModuliFromPlatenAndExtensometerStrain) {
  auto dir = test::scratch_dir("make_report_extensometer");
  synthetic_result((dir / "new.h5").string(), 20e9, 60e6, "bonds", 0.05, false, 0.8);
  synthetic_result((dir / "old.h5").string(), 20e9, 60e6, "bonds", 0.05);
  pd::ReportOptions opt;
  opt.plots = false;
  const auto rep = pd::make_report({(dir / "new.h5").string(), (dir / "old.h5").string()},
                                   (dir / "report").string(), opt);
  ASSERT_EQ(rep.rows.size(), 2u);
  const pd::ResultRow& n = rep.rows[0];
  EXPECT_NEAR(n.youngs_modulus, 20e9, 20e9 * 1e-9);
  EXPECT_NEAR(extra_of(n, "youngs_modulus_tangent50_pa"), 20e9, 20e9 * 1e-9);
  EXPECT_NEAR(extra_of(n, "youngs_modulus_extensometer_pa"), 25e9, 25e9 * 1e-9);
  EXPECT_NEAR(extra_of(n, "youngs_modulus_tangent50_extensometer_pa"), 25e9, 25e9 * 1e-9);
  EXPECT_NEAR(extra_of(n, "strain_at_peak_extensometer"), 0.8 * 60e6 / 20e9, 1e-15);
  const pd::ResultRow& o = rep.rows[1];
  EXPECT_NEAR(extra_of(o, "youngs_modulus_tangent50_pa"), 20e9, 20e9 * 1e-9);  // platen strain only
  EXPECT_TRUE(std::isnan(extra_of(o, "youngs_modulus_extensometer_pa")));
  EXPECT_TRUE(std::isnan(extra_of(o, "youngs_modulus_tangent50_extensometer_pa")));
  EXPECT_TRUE(std::isnan(extra_of(o, "strain_at_peak_extensometer")));

  // summary.csv: the first six columns where the pipelines read them, the new ones appended,
  // the old file's extensometer cells empty.
  const fs::path csv = dir / "report" / "summary.csv";
  const std::vector<std::string> head = csv_line(csv, 0);
  ASSERT_GE(head.size(), 10u);
  EXPECT_EQ(head[3], "ucs_pa");
  EXPECT_EQ(head[4], "youngs_modulus_pa");
  EXPECT_EQ(head[5], "strain_at_peak");
  const std::vector<std::string> last = {"youngs_modulus_tangent50_pa", "youngs_modulus_extensometer_pa",
                                         "youngs_modulus_tangent50_extensometer_pa", "strain_at_peak_extensometer"};
  for (std::size_t k = 0; k < last.size(); ++k) EXPECT_EQ(head[head.size() - last.size() + k], last[k]);
  const std::vector<std::string> old_row = csv_line(csv, 2);
  ASSERT_EQ(old_row.size(), head.size());
  for (std::size_t k = head.size() - 3; k < head.size(); ++k) EXPECT_EQ(old_row[k], "") << head[k];
  EXPECT_NE(csv_line(csv, 1)[head.size() - 3], "");
}

namespace {

/// The whole text of a file.
}  // namespace

// The pipelines' samples are all samples/<scheme>/<fraction>/seed<k>/result.h5: each gets
// snapshots of its own (named from /sample), none overwriting another's, and summary.csv
// names each file relative to the report folder.
TEST(MakeReport, SnapshotsOfResultsWithOneFileNameDoNotOverwriteEachOther) {
  auto dir = test::scratch_dir("make_report_names");
  std::vector<std::string> files;
  for (int seed : {1, 2}) {
    const fs::path f = dir / "samples" / "bonds" / "0.05" / ("seed" + std::to_string(seed)) / "result.h5";
    fs::create_directories(f.parent_path());
    synthetic_result(f.string(), 20e9 + 1e9 * seed, 60e6, "bonds", 0.05, false, 0, 50, seed);
    files.push_back(f.string());
  }
  pd::ReportOptions opt;
  opt.plots = false;
  const auto rep = pd::make_report(files, (dir / "report").string(), opt);
  ASSERT_EQ(rep.names, (std::vector<std::string>{"bonds-0.05-seed1", "bonds-0.05-seed2"}));
  EXPECT_EQ(rep.rows[0].file, "../samples/bonds/0.05/seed1/result.h5");
  for (const auto& name : rep.names)
    for (const char* end : {"_peak.xmf", "_end.xmf"}) {
      const fs::path xmf = dir / "report" / (name + end);
      ASSERT_TRUE(fs::exists(xmf)) << xmf;
      // Each refers to its own result.
      const std::string seed = name.substr(name.size() - 5);
      EXPECT_NE(test::read_file(xmf).find("../samples/bonds/0.05/" + seed + "/result.h5:"), std::string::npos) << xmf;
    }
  EXPECT_EQ(pd::read_summary_csv((dir / "report" / "summary.csv").string())[1].file,
            "../samples/bonds/0.05/seed2/result.h5");
}

// _peak.xmf shows the frame at the peak row of /history (row 100) where there is one; where
// there is none (frames every 30 rows: 90 and 120 around it) the nearest, titled so, and the
// report warns. Each file says its step, strain and stress.
TEST(MakeReport, PeakSnapshotIsTheFrameAtThePeakRowOrSaysItIsNot) {
  auto dir = test::scratch_dir("make_report_peak");
  synthetic_result((dir / "at.h5").string(), 20e9, 60e6, "bonds", 0.05, false, 0, 50);
  synthetic_result((dir / "near.h5").string(), 20e9, 60e6, "bonds", 0.05, false, 0, 30);
  pd::ReportOptions opt;
  opt.plots = false;
  const auto rep = pd::make_report({(dir / "at.h5").string(), (dir / "near.h5").string()},
                                   (dir / "report").string(), opt);
  const std::string at = test::read_file(dir / "report" / "at_peak.xmf");
  EXPECT_NE(at.find("at at the peak: step 100, ε = 0.3 %, σ = 60 MPa"), std::string::npos) << at;
  EXPECT_NE(at.find("/frames/2/damage"), std::string::npos) << at;
  EXPECT_NE(at.find("<Information Name=\"shows\" Value=\"peak\"/>"), std::string::npos) << at;
  EXPECT_NE(at.find("<Time Value=\"0.1"), std::string::npos) << at;
  const std::string near = test::read_file(dir / "report" / "near_peak.xmf");
  EXPECT_NE(near.find("near, frame nearest the peak: step 90"), std::string::npos) << near;
  EXPECT_NE(near.find("(peak: step 100,"), std::string::npos) << near;
  EXPECT_NE(near.find("/frames/3/damage"), std::string::npos) << near;  // frames 0, 30, 60, 90, …
  ASSERT_EQ(rep.warnings.size(), 1u);
  EXPECT_NE(rep.warnings[0].find("near.h5: no frame at the peak"), std::string::npos) << rep.warnings[0];
  const std::string end = test::read_file(dir / "report" / "near_end.xmf");
  EXPECT_NE(end.find("near at the end: step 150"), std::string::npos) << end;
}

// Groups by the target fraction; the pure-cement cylinder (scheme none, 98.8 % of its
// cylinder filled) by its material's cement share, 1. groups.csv holds the physics only.
TEST(MakeReport, GroupsByTheTargetFractionAndReportsThePhysics) {
  auto dir = test::scratch_dir("make_report_groups");
  synthetic_result((dir / "pure-cement.h5").string(), 20e9, 85e6, "none", 0.987);
  synthetic_result((dir / "a.h5").string(), 20e9, 6e6, "bonds", 0.15);
  pd::ReportOptions opt;
  opt.plots = false;
  const auto rep = pd::make_report({(dir / "pure-cement.h5").string(), (dir / "a.h5").string()},
                                   (dir / "report").string(), opt);
  EXPECT_DOUBLE_EQ(rep.rows[0].cement_fraction, 1.0);
  EXPECT_NEAR(extra_of(rep.rows[0], "achieved_cement_fraction"), 0.988, 1e-12);
  EXPECT_DOUBLE_EQ(rep.rows[1].cement_fraction, 0.15);
  const std::vector<std::string> head = csv_line(dir / "report" / "groups.csv", 0);
  EXPECT_EQ(head, (std::vector<std::string>{
                      "scheme", "cement_fraction", "n", "ucs_mean_pa", "ucs_std_pa",
                      "youngs_modulus_mean_pa", "youngs_modulus_std_pa", "strain_at_peak_mean",
                      "strain_at_peak_std", "achieved_cement_fraction_mean",
                      "achieved_cement_fraction_std", "youngs_modulus_extensometer_pa_mean",
                      "youngs_modulus_extensometer_pa_std"}));
  EXPECT_EQ(csv_line(dir / "report" / "groups.csv", 2)[1], "1");
}
