#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "geom/error.hpp"
#include "pd/report.hpp"
#include "pd/report_csv.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

pd::ResultRow result_row(std::string file, std::string scheme, double phi, double ucs, double e,
                  double eps) {
  pd::ResultRow r;
  r.file = std::move(file);
  r.scheme = std::move(scheme);
  r.cement_fraction = phi;
  r.ucs = ucs;
  r.youngs_modulus = e;
  r.strain_at_peak = eps;
  return r;
}

/// Three sweep points: bonds 5 % (one sample), bonds 15 % (three), clogs 15 % (two).
std::vector<pd::ResultRow> sweep() {
  std::vector<pd::ResultRow> rows{
      result_row("c1.h5", "clogs", 0.15, 30e6, 6e9, 4e-3),
      result_row("b1.h5", "bonds", 0.15, 10e6, 1e9, 2e-3),
      result_row("b0.h5", "bonds", 0.05, 5e6, 0.5e9, 1e-3),
      result_row("b2.h5", "bonds", 0.15, 12e6, 2e9, 3e-3),
      result_row("c2.h5", "clogs", 0.15, 34e6, 8e9, 6e-3),
      // 0.15 to 13 digits: the same sweep point as 0.15 when formatted with %.10g.
      result_row("b3.h5", "bonds", 0.1500000000001, 14e6, 4e9, 4e-3),
  };
  rows[0].extra = {{"seed", 10}, {"r_squared", 0.99}};
  rows[4].extra = {{"seed", 2}, {"r_squared", 0.97}};
  return rows;
}

}  // namespace

TEST(Report, GroupsHaveHandComputedMeanAndSampleStd) {
  const auto rows = sweep();
  const auto g = pd::group_results(rows);
  ASSERT_EQ(g.size(), 3u);
  // Sorted by scheme, then numerically by fraction.
  EXPECT_EQ(g[0].key, (std::vector<std::string>{"bonds", "0.05"}));
  EXPECT_EQ(g[1].key, (std::vector<std::string>{"bonds", "0.15"}));
  EXPECT_EQ(g[2].key, (std::vector<std::string>{"clogs", "0.15"}));
  EXPECT_EQ(g[1].members, (std::vector<std::size_t>{1, 3, 5}));
  // bonds 15 %: UCS 10, 12, 14 MPa → mean 12, std sqrt((4 + 0 + 4)/2) = 2 MPa.
  // E 1, 2, 4 GPa → mean 7/3, deviations −4/3, −1/3, 5/3 → std sqrt((42/9)/2) = sqrt(7/3).
  // Sums of three numbers: rounding ~1e−16 relative; 1e−12 is safe and exact enough.
  EXPECT_EQ(g[1].ucs.n, 3u);
  EXPECT_NEAR(g[1].ucs.mean, 12e6, 1e-12 * 12e6);
  EXPECT_NEAR(g[1].ucs.stddev, 2e6, 1e-12 * 2e6);
  EXPECT_NEAR(g[1].youngs_modulus.mean, 7e9 / 3, 1e-12 * 7e9);
  EXPECT_NEAR(g[1].youngs_modulus.stddev, std::sqrt(7.0 / 3.0) * 1e9, 1e-12 * 1e9);
  EXPECT_NEAR(g[1].strain_at_peak.mean, 3e-3, 1e-15);
  EXPECT_NEAR(g[1].strain_at_peak.stddev, 1e-3, 1e-15);
  // A group of one has a mean and no std.
  EXPECT_EQ(g[0].ucs.n, 1u);
  EXPECT_DOUBLE_EQ(g[0].ucs.mean, 5e6);
  EXPECT_TRUE(std::isnan(g[0].ucs.stddev));
  // clogs 15 %: 30, 34 MPa → mean 32, std sqrt(8) = 2.828… MPa; extras over their members.
  EXPECT_NEAR(g[2].ucs.stddev, std::sqrt(8.0) * 1e6, 1e-12 * 1e6);
  ASSERT_EQ(g[2].extra.size(), 2u);
  EXPECT_EQ(g[2].extra[0].first, "seed");
  EXPECT_DOUBLE_EQ(g[2].extra[0].second.mean, 6.0);
  EXPECT_EQ(g[1].extra[0].second.n, 0u);  // no bonds row has a seed
}

TEST(Report, NanValuesAreLeftOutOfTheStatistics) {
  auto rows = sweep();
  rows[3].youngs_modulus = kNaN;  // b2: modulus could not be computed
  const auto g = pd::group_results(rows);
  EXPECT_EQ(g[1].youngs_modulus.n, 2u);
  EXPECT_NEAR(g[1].youngs_modulus.mean, 2.5e9, 1e-12 * 2.5e9);  // (1 + 4)/2
  EXPECT_EQ(g[1].ucs.n, 3u);
}

TEST(Report, GroupByAnExtraColumnSortsNumbersNumerically) {
  const auto rows = sweep();
  const auto g = pd::group_results(rows, {"seed"});
  // Keys: "" (rows without a seed), "2", "10": numbers numerically (2 < 10, unlike text),
  // numbers before text.
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0].key[0], "2");
  EXPECT_EQ(g[1].key[0], "10");
  EXPECT_EQ(g[2].key[0], "");
  EXPECT_EQ(g[2].members.size(), 4u);
}

TEST(Report, BadKeysAreNamedErrors) {
  const auto rows = sweep();
  std::string msg = test::input_error_of([&] { pd::group_results(rows, {"scheme", "colour"}); });
  EXPECT_TRUE(test::contains(msg, "unknown --group-by key 'colour'")) << msg;
  EXPECT_TRUE(test::contains(msg, "cement_fraction")) << msg;
  EXPECT_TRUE(test::contains(msg, "r_squared")) << msg;  // extra columns are listed too
  msg = test::input_error_of([&] { pd::group_results(rows, {"scheme", "scheme"}); });
  EXPECT_TRUE(test::contains(msg, "given twice")) << msg;
  EXPECT_FALSE(test::input_error_of([&] { pd::group_results(rows, {}); }).empty());
}

TEST(Report, SummaryCsvRoundTripsWithFixedColumns) {
  auto rows = sweep();
  rows[1].file = "odd, \"name\".h5";  // needs CSV quoting
  rows[2].ucs = 1.0 / 3.0;             // more digits than %.10g keeps
  rows[2].strain_at_peak = kNaN;       // empty cell
  const auto dir = test::scratch_dir("report_summary");
  const auto path = dir / "summary.csv";
  pd::write_summary_csv(path.string(), rows);
  EXPECT_FALSE(fs::exists(dir / "summary.csv.tmp"));
  const auto text = lines(test::read_file(path));
  ASSERT_EQ(text.size(), rows.size() + 1);
  EXPECT_EQ(text[0],
            "file,scheme,cement_fraction,ucs_pa,youngs_modulus_pa,strain_at_peak,seed,r_squared");
  EXPECT_EQ(text[1], "c1.h5,clogs,0.15,30000000,6000000000,0.004,10,0.99");
  EXPECT_EQ(text[2], "\"odd, \"\"name\"\".h5\",bonds,0.15,10000000,1000000000,0.002,,");
  EXPECT_EQ(text[3], "b0.h5,bonds,0.05,0.3333333333,500000000,,,");

  const auto back = pd::read_summary_csv(path.string());
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(back[i].file, rows[i].file);
    EXPECT_EQ(back[i].scheme, rows[i].scheme);
    // %.10g: 10 significant digits, so a relative difference below 5e−10.
    for (auto [a, b] : {std::pair{back[i].cement_fraction, rows[i].cement_fraction},
                        std::pair{back[i].ucs, rows[i].ucs},
                        std::pair{back[i].youngs_modulus, rows[i].youngs_modulus},
                        std::pair{back[i].strain_at_peak, rows[i].strain_at_peak}}) {
      if (std::isnan(b)) {
        EXPECT_TRUE(std::isnan(a));
      } else {
        EXPECT_NEAR(a, b, 5e-10 * std::abs(b));
      }
    }
    EXPECT_EQ(back[i].extra, rows[i].extra);  // 10, 2, 0.99, 0.97 are exact in 10 digits
  }
  // Grouping the read-back rows gives the same groups.
  EXPECT_EQ(pd::group_results(back).size(), pd::group_results(rows).size());
}

TEST(Report, SummaryRejectsBadExtraColumns) {
  auto rows = sweep();
  rows[0].extra.push_back({"ucs_pa", 1});
  const auto dir = test::scratch_dir("report_bad_extra");
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::write_summary_csv((dir / "s.csv").string(), rows); }),
                  "repeats a fixed summary column"));
  rows = sweep();
  rows[0].extra.push_back({"seed", 3});
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::write_summary_csv((dir / "s.csv").string(), rows); }),
                  "appears twice"));
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::write_summary_csv((dir / "no/such/s.csv").string(), sweep()); }),
                  "cannot write"));
}

TEST(Report, GroupsCsvHasFixedColumnsAndFullPrecision) {
  const auto rows = sweep();
  const std::vector<std::string> keys{"scheme", "cement_fraction"};
  const auto dir = test::scratch_dir("report_groups");
  const auto path = dir / "groups.csv";
  pd::write_groups_csv(path.string(), keys, pd::group_results(rows, keys));
  EXPECT_FALSE(fs::exists(dir / "groups.csv.tmp"));
  const auto text = lines(test::read_file(path));
  ASSERT_EQ(text.size(), 4u);
  EXPECT_EQ(text[0],
            "scheme,cement_fraction,n,ucs_mean_pa,ucs_std_pa,youngs_modulus_mean_pa,"
            "youngs_modulus_std_pa,strain_at_peak_mean,strain_at_peak_std,seed_mean,seed_std,"
            "r_squared_mean,r_squared_std");
  EXPECT_EQ(text[1], "bonds,0.05,1,5000000,,500000000,,0.001,,,,,");
  // sqrt(7/3) GPa = 1527525231.65…; %.10g keeps 10 digits.
  EXPECT_EQ(text[2], "bonds,0.15,3,12000000,2000000,2333333333,1527525232,0.003,0.001,,,,");
  EXPECT_EQ(text[3], "clogs,0.15,2,32000000,2828427.125,7000000000,1414213562,0.005,"
                     "0.001414213562,6,5.656854249,0.98,0.01414213562");
  EXPECT_FALSE(test::input_error_of([&] {
                 pd::write_groups_csv(path.string(), {"scheme"}, pd::group_results(rows, keys));
               }).empty());
}

TEST(Report, MeasuredCsvReadsAliasesCommentsAndCrlf) {
  const auto dir = test::scratch_dir("report_measured");
  const auto path = dir / "m.csv";
  {
    std::ofstream out(path, std::ios::binary);
    out << "\xEF\xBB\xBF# a comment line\r\n"
        << "Cement_Fraction, ucs , modulus,ucs_std,notes\r\n"
        << "0.15,20e6,5e9,2e6,\"three samples, one cracked\"\r\n"
        << "\r\n"
        << "0.3,40e6,,,\r\n"
        << "1,85e6,20e9,,pure cement\r\n";
  }
  const auto m = pd::read_measured_csv(path.string());
  ASSERT_EQ(m.size(), 3u);
  EXPECT_DOUBLE_EQ(m[0].cement_fraction, 0.15);
  EXPECT_DOUBLE_EQ(m[0].ucs, 20e6);
  EXPECT_DOUBLE_EQ(m[0].youngs_modulus, 5e9);
  EXPECT_DOUBLE_EQ(m[0].ucs_std, 2e6);
  EXPECT_TRUE(std::isnan(m[0].youngs_modulus_std));  // no such column
  EXPECT_TRUE(std::isnan(m[1].youngs_modulus));      // empty cell: not measured
  EXPECT_DOUBLE_EQ(m[2].youngs_modulus, 20e9);
}

TEST(Report, MeasuredCsvErrorsNameLineAndColumn) {
  const auto dir = test::scratch_dir("report_measured_bad");
  auto read = [&](const std::string& content) {
    const auto p = dir / "m.csv";
    std::ofstream(p, std::ios::binary) << content;
    return test::input_error_of([&] { pd::read_measured_csv(p.string()); });
  };
  std::string msg = read("cement_fraction,ucs_pa\n0.1,1e6\n");
  EXPECT_TRUE(test::contains(msg, "no column 'youngs_modulus_pa' or 'modulus'")) << msg;
  msg = read("cement_fraction,ucs_pa,youngs_modulus_pa\n0.1,1e6,2e9\n0.2,abc,2e9\n");
  EXPECT_TRUE(test::contains(msg, "line 3, column 'ucs_pa': 'abc' is not a finite number")) << msg;
  msg = read("cement_fraction,ucs_pa,youngs_modulus_pa\n15,1e6,2e9\n");
  EXPECT_TRUE(test::contains(msg, "not percent")) << msg;
  msg = read("cement_fraction,ucs_pa,youngs_modulus_pa\n0.1,1e6\n");
  EXPECT_TRUE(test::contains(msg, "line 2 has 2 cells but the header has 3")) << msg;
  msg = read("cement_fraction,ucs_pa,youngs_modulus_pa\n0.1,,\n");
  EXPECT_TRUE(test::contains(msg, "neither UCS nor modulus")) << msg;
  msg = read("cement_fraction,ucs_pa,youngs_modulus_pa\n0.1,-5,\n");
  EXPECT_TRUE(test::contains(msg, "> 0 Pa")) << msg;
  msg = read("cement_fraction,ucs_pa,youngs_modulus_pa\n");
  EXPECT_TRUE(test::contains(msg, "no data rows")) << msg;
  msg = read("cement_fraction,ucs_pa,youngs_modulus_pa\n\"0.1,1e6,2e9\n");
  EXPECT_TRUE(test::contains(msg, "not closed")) << msg;
  EXPECT_TRUE(test::contains(test::input_error_of([&] { pd::read_measured_csv((dir / "missing.csv").string()); }),
                  "cannot open"));
}

TEST(Report, ShippedPaperMeasurementsRead) {
  // data/experiments/paper_measured.csv holds what the paper's text states (§3): the pure
  // cement matrix, σ_c = 85 MPa and Ē = 20 GPa.
  const auto path = fs::path(PDCGM_SOURCE_DIR) / "data" / "experiments" / "paper_measured.csv";
  const auto m = pd::read_measured_csv(path.string());
  ASSERT_EQ(m.size(), 1u);
  EXPECT_DOUBLE_EQ(m[0].cement_fraction, 1.0);
  EXPECT_DOUBLE_EQ(m[0].ucs, 85e6);
  EXPECT_DOUBLE_EQ(m[0].youngs_modulus, 20e9);
}

// campaign.csv: per (scheme, cement fraction) whatever --group-by says, UCS and the four
// moduli; a modulus some results lack (an older file's extensometer, a curve without a
// tangent) is averaged over the others and says its own n.
TEST(Report, CampaignTableHasEveryModulusWithItsOwnCount) {
  auto rows = sweep();
  // bonds 15 %: b1, b2, b3 (rows 1, 3, 5); extensometer E on b1 and b3 only, tangents on all.
  rows[1].extra = {{"youngs_modulus_extensometer_pa", 3e9}, {"youngs_modulus_tangent50_pa", 1.1e9},
                   {"youngs_modulus_tangent50_extensometer_pa", 3.3e9}};
  rows[3].extra = {{"youngs_modulus_extensometer_pa", kNaN}, {"youngs_modulus_tangent50_pa", 2.1e9},
                   {"youngs_modulus_tangent50_extensometer_pa", kNaN}};
  rows[5].extra = {{"youngs_modulus_extensometer_pa", 5e9}, {"youngs_modulus_tangent50_pa", 4.1e9},
                   {"youngs_modulus_tangent50_extensometer_pa", 5.3e9}};
  const auto c = pd::campaign_table(rows);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[1].scheme, "bonds");
  EXPECT_DOUBLE_EQ(c[1].cement_fraction, 0.15);
  EXPECT_EQ(c[1].n, 3u);
  // UCS 10, 12, 14 MPa → 12 ± 2; E 1, 2, 4 GPa → 7/3 ± sqrt(7/3) (as the groups).
  EXPECT_NEAR(c[1].ucs.mean, 12e6, 1e-12 * 12e6);
  EXPECT_NEAR(c[1].ucs.stddev, 2e6, 1e-12 * 2e6);
  EXPECT_NEAR(c[1].youngs_modulus.stddev, std::sqrt(7.0 / 3.0) * 1e9, 1e-12 * 1e9);
  // Extensometer 3, 5 GPa → 4 ± sqrt(2) over n = 2; tangents 1.1, 2.1, 4.1 → 2.433… over 3.
  EXPECT_EQ(c[1].youngs_modulus_extensometer.n, 2u);
  EXPECT_NEAR(c[1].youngs_modulus_extensometer.mean, 4e9, 1e-12 * 4e9);
  EXPECT_NEAR(c[1].youngs_modulus_extensometer.stddev, std::sqrt(2.0) * 1e9, 1e-12 * 1e9);
  EXPECT_EQ(c[1].youngs_modulus_tangent50.n, 3u);
  EXPECT_NEAR(c[1].youngs_modulus_tangent50.mean, 7.3e9 / 3, 1e-12 * 7.3e9);
  EXPECT_EQ(c[1].youngs_modulus_tangent50_extensometer.n, 2u);
  EXPECT_NEAR(c[1].youngs_modulus_tangent50_extensometer.mean, 4.3e9, 1e-12 * 4.3e9);
  // Rows without the columns: n 0, no mean.
  EXPECT_EQ(c[2].youngs_modulus_extensometer.n, 0u);
  EXPECT_TRUE(std::isnan(c[2].youngs_modulus_extensometer.mean));

  const auto dir = test::scratch_dir("report_campaign");
  pd::write_campaign_csv((dir / "campaign.csv").string(), c);
  const auto text = lines(test::read_file(dir / "campaign.csv"));
  ASSERT_EQ(text.size(), 4u);
  EXPECT_EQ(text[0],
            "scheme,cement_fraction,n,ucs_mean_pa,ucs_std_pa,youngs_modulus_mean_pa,youngs_modulus_std_pa,"
            "youngs_modulus_extensometer_mean_pa,youngs_modulus_extensometer_std_pa,youngs_modulus_extensometer_n,"
            "youngs_modulus_tangent50_mean_pa,youngs_modulus_tangent50_std_pa,youngs_modulus_tangent50_n,"
            "youngs_modulus_tangent50_extensometer_mean_pa,youngs_modulus_tangent50_extensometer_std_pa,"
            "youngs_modulus_tangent50_extensometer_n");
  // A sweep point of one: no std cells; the moduli it lacks: n 0, empty cells.
  EXPECT_EQ(text[1], "bonds,0.05,1,5000000,,500000000,,,,0,,,0,,,0");
  // sqrt(2) GPa = 1414213562.37…, std of 1.1, 2.1, 4.1 GPa = 1527525232 (as E's: same spread).
  EXPECT_EQ(text[2], "bonds,0.15,3,12000000,2000000,2333333333,1527525232,4000000000,1414213562,2,"
                     "2433333333,1527525232,3,4300000000,1414213562,2");
}
