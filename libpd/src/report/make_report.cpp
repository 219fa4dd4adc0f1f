// make_report (docs/postproc.md): the summary, groups and campaign tables of a set of results,
// then their snapshots and pictures (make_report_frames.cpp, make_report_pictures.cpp).
#include "pd/make_report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <utility>

#include "geom/error.hpp"
#include "pd/report_csv.hpp"
#include "pd/report_names.hpp"
#include "pd/triaxial_report.hpp"
#include "pd/result_file.hpp"
#include "make_report_detail.hpp"

namespace pd {

namespace fs = std::filesystem;

namespace {

using detail::format;
using detail::Frames;
using detail::percent;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Label of a curve: its sweep point, or the result's name for an uncemented body.
std::string label_of(const ResultRow& r, const std::string& name) {
  if (r.scheme == "none") return name;
  return r.scheme + ", φ = " + percent(r.cement_fraction);
}

/// The cement fraction a row is grouped by: the sweep's nominal (target) one. An uncemented
/// body (scheme "none") has no target: the cement share of its material, exactly 1 for the
/// pure-cement cylinder and 0 for the granite one, whose achieved fraction (point volume over
/// the cylinder's, e.g. 0.988) would be a group of its own.
double nominal_cement_fraction(const SampleInfo& s) {
  if (s.scheme != "none") return s.target_cement_fraction;
  const double material = s.cement_fraction + s.rock_fraction;
  return material > 0 ? s.cement_fraction / material : kNaN;
}

/// Young's moduli and the strain at the peak from the extensometer strain.
struct ExtensometerCurve {
  double youngs_modulus = kNaN;   ///< window fit [Pa]
  double tangent_modulus = kNaN;  ///< tangent at 0.5 σ_c [Pa]
  double strain_at_peak = kNaN;   ///< [-]
};

/// The curve analysis of /history/strain_extensometer against the stress: NaN values for a
/// result written before pdsolve measured it (no such column, or NaN rows from a restart of
/// an older checkpoint), and for an extensometer curve whose window fit fails (e.g. a
/// single strain in the window), which does not fail the platen analysis.
ExtensometerCurve extensometer_analysis(const History& h, const std::vector<double>& stress, CurveOptions co) {
  ExtensometerCurve out;
  if (std::find(h.columns.begin(), h.columns.end(), "strain_extensometer") == h.columns.end()) return out;
  const std::vector<double>& strain = h.at("strain_extensometer");
  for (double e : strain)
    if (!std::isfinite(e)) return out;
  co.strain_name = "/history/strain_extensometer";
  try {
    const CurveAnalysis a = analyse_curve(strain, stress, co);
    out.youngs_modulus = a.youngs_modulus;
    out.tangent_modulus = a.tangent_modulus;
    out.strain_at_peak = a.strain_at_peak;
  } catch (const geom::InputError&) {
    // Only the strain differs from the platen analysis, which succeeded: the extensometer's
    // columns stay empty.
  }
  return out;
}

/// A Brazilian disc's row: the tensile strength σ_t = 2P/(π D t) at the peak load P (ISRM
/// 1978; ASTM D3967 eq. 1), P the mean platen force of the peak row, and D, t; its UCS and
/// moduli are no property of the material (the disc is not in uniaxial stress), so NaN.
void brazilian_columns(const History& h, const CurveAnalysis& a, const SampleInfo& s, ResultRow& row) {
  row.test = s.test;
  row.ucs = row.youngs_modulus = kNaN;
  for (auto& [name, value] : row.extra)
    if (name.rfind("youngs_modulus", 0) == 0) value = kNaN;
  const double load = 0.5 * (h.at("force_top")[a.peak_index] + h.at("force_bottom")[a.peak_index]);
  row.extra.insert(row.extra.end(), {{"tensile_strength_pa", 2 * load / (std::numbers::pi * s.diameter * s.thickness)},
                                     {"peak_load_n", load},
                                     {"disc_diameter_m", s.diameter},
                                     {"disc_thickness_m", s.thickness}});
}

/// The summary.csv row of one result (docs/postproc.md lists every column).
/// @param[in] rel  the result file relative to the report folder
ResultRow summary_row(const ResultData& d, const CurveAnalysis& a, const ExtensometerCurve& ext,
                      const std::string& rel) {
  ResultRow row;
  row.file = rel;
  const SampleInfo s = d.model.sample.value_or(SampleInfo{});
  row.scheme = s.scheme;
  row.cement_fraction = nominal_cement_fraction(s);
  row.ucs = a.ucs;
  row.youngs_modulus = a.youngs_modulus;
  row.strain_at_peak = a.strain_at_peak;
  row.extra = {{"achieved_cement_fraction", s.cement_fraction},
               {"rock_fraction", s.rock_fraction},
               {"void_fraction", s.void_fraction},
               {"r_squared", a.r_squared},
               {"fit_points", static_cast<double>(a.fit_points)},
               {"final_to_peak", a.final_ratio}};
  // The run's summary (/history attributes); a column whose name does not say its unit gets
  // one (docs/postproc.md lists every column).
  const std::pair<const char*, const char*> summary_columns[] = {
      {"points", "points"},
      {"bonds", "bonds"},
      {"steps", "steps"},
      {"loop_wall_time", "loop_wall_time_s"},
      {"bond_updates_per_second", "bond_updates_per_second"},
      {"peak_memory", "peak_memory_bytes"}};
  for (const auto& [key, column] : summary_columns) {
    auto it = d.summary.numbers.find(key);
    if (it != d.summary.numbers.end()) row.extra.emplace_back(column, it->second);
  }
  // Ē both ways (the 0.4–0.6 σ_c window fit, the tangent at 0.5 σ_c) from both strains
  // (platen, extensometer), appended after the older columns, whose positions scripts read.
  row.extra.insert(row.extra.end(), {{"youngs_modulus_tangent50_pa", a.tangent_modulus},
                                     {"youngs_modulus_extensometer_pa", ext.youngs_modulus},
                                     {"youngs_modulus_tangent50_extensometer_pa", ext.tangent_modulus},
                                     {"strain_at_peak_extensometer", ext.strain_at_peak}});
  if (s.test == "brazilian") brazilian_columns(d.history, a, s, row);
  return row;
}

/// Keeps of each group's extra statistics those groups.csv reports: the samples' physics
/// beside UCS, E and the strain at the peak (a Brazilian disc's σ_t and peak load, whose
/// groups have no UCS). The runs' cost (wall time, memory, bond rates) and the fits'
/// bookkeeping stay in summary.csv, per result.
void keep_physics(std::vector<GroupRow>& groups) {
  static const std::vector<std::string> physics{"achieved_cement_fraction", "youngs_modulus_extensometer_pa",
                                                "tensile_strength_pa", "peak_load_n"};
  for (GroupRow& g : groups) {
    std::vector<std::pair<std::string, Statistic>> kept;
    for (const std::string& name : physics)
      for (auto& e : g.extra)
        if (e.first == name) kept.push_back(std::move(e));
    g.extra = std::move(kept);
  }
}

// The triaxial results (a /history/confining_pressure column) and, beside them, the uniaxial
// ones as σ₃ = 0 (q = σ₁): their peaks, grouped by scheme and cement fraction for the
// envelope, and their q–ε curves. Nothing without a triaxial result.
void report_triaxial(const std::vector<Frames>& frames, const std::vector<CurveAnalysis>& analyses,
                     const fs::path& out, const ReportOptions& opt, Report& rep) {
  auto triaxial = [&](std::size_t i) {
    const auto& c = frames[i].history.columns;
    return std::find(c.begin(), c.end(), "confining_pressure") != c.end();
  };
  bool any = false;
  for (std::size_t i = 0; i < frames.size(); ++i) any = any || triaxial(i);
  if (!any) return;
  std::vector<TriaxialPeak> peaks;
  std::vector<CurveSeries> curves;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (rep.rows[i].test != "uniaxial") continue;
    const History& h = frames[i].history;
    const std::size_t k = analyses[i].peak_index;
    const ResultRow& row = rep.rows[i];
    const double p = triaxial(i) ? h.at("confining_pressure")[k] : 0.0;
    peaks.push_back({rep.names[i], row.scheme + ", " + format("%.4g", row.cement_fraction), p, h.at("stress")[k],
                     h.at("strain")[k]});
    curves.push_back({rep.names[i], h.at("strain"), triaxial(i) ? h.at("deviatoric_stress") : h.at("stress"),
                      peaks.back().group});
  }
  write_triaxial_report(peaks, curves, out.string(), opt.plots, opt.plot, rep.files, rep.warnings);
}

}  // namespace

Report make_report(const std::vector<std::string>& results, const std::string& dir,
                   const ReportOptions& opt) {
  if (results.empty()) throw geom::InputError("no result files given");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir))
    throw geom::InputError(dir + ": cannot create the report folder: " + ec.message());
  const std::vector<MeasuredPoint> measured =
      opt.measured.empty() ? std::vector<MeasuredPoint>{} : read_measured_csv(opt.measured);

  Report rep;
  std::vector<SampleInfo> samples;
  std::vector<Frames> frames;
  std::vector<CurveAnalysis> analyses;
  std::vector<std::string> rel;  // each result relative to the report folder
  std::vector<CurveSeries> curves;
  for (const std::string& file : results) {
    ResultData d = read_result(file);
    CurveOptions co = opt.curve;
    co.source = file;
    co.strain_name = "/history/strain";
    co.stress_name = "/history/stress";
    const auto& strain = d.history.at("strain");
    const auto& stress = d.history.at("stress");
    analyses.push_back(analyse_curve(strain, stress, co));
    rel.push_back(fs::relative(fs::absolute(file), fs::absolute(dir)).string());
    if (!d.frame_times.empty() && rel.back().find(':') != std::string::npos)
      throw geom::InputError(file + ": its path holds ':', which XDMF cannot refer to; rename it");
    rep.rows.push_back(summary_row(d, analyses.back(), extensometer_analysis(d.history, stress, co), rel.back()));
    curves.push_back({"", strain, stress, ""});
    samples.push_back(d.model.sample.value_or(SampleInfo{}));
    frames.push_back({d.model.points.size(), std::move(d.history), std::move(d.frame_steps),
                      std::move(d.frame_times)});
  }
  // Names once all are known: a name must differ from every other result's.
  rep.names = result_names(results, samples);
  for (std::size_t i = 0; i < results.size(); ++i) {
    curves[i].label = label_of(rep.rows[i], rep.names[i]);
    if (!frames[i].frame_times.empty())
      detail::write_snapshots(frames[i], analyses[i].peak_index, results[i], rel[i], rep.names[i], fs::path(dir), rep);
  }
  rep.groups = group_results(rep.rows, opt.group_by);
  keep_physics(rep.groups);
  const fs::path out(dir);
  write_summary_csv((out / "summary.csv").string(), rep.rows);
  write_groups_csv((out / "groups.csv").string(), opt.group_by, rep.groups);
  rep.campaign = campaign_table(rep.rows);
  write_campaign_csv((out / "campaign.csv").string(), rep.campaign);
  rep.files.insert(rep.files.begin(), {"summary.csv", "groups.csv", "campaign.csv"});
  if (opt.plots) {
    // The uniaxial curves: a Brazilian disc's σ is its σ_t, drawn in load_displacement.png.
    std::vector<CurveSeries> uniaxial;
    for (std::size_t i = 0; i < curves.size(); ++i)
      if (rep.rows[i].test == "uniaxial") uniaxial.push_back(curves[i]);
    if (!uniaxial.empty()) {
      plot_stress_strain((out / "stress_strain.png").string(), uniaxial, opt.plot);
      plot_vs_cement((out / "ucs_vs_cement.png").string(), rep.rows, CementPlot::ucs, measured, opt.plot);
      plot_vs_cement((out / "modulus_vs_cement.png").string(), rep.rows, CementPlot::youngs_modulus,
                     measured, opt.plot);
      rep.files.insert(rep.files.end(), {"stress_strain.png", "ucs_vs_cement.png", "modulus_vs_cement.png"});
    }
    detail::plot_scheme_curves(curves, samples, out, opt.plot, rep);
    detail::plot_damage_sheets(results, samples, frames, analyses, out, opt.plot, rep);
    detail::plot_brazilian(results, samples, frames, analyses, out, opt.plot, rep);
  }
  report_triaxial(frames, analyses, out, opt, rep);
  if (opt.paper_check) {
    rep.claims = paper_check(rep.campaign);
    write_paper_check((out / "paper_check.txt").string(), rep.claims);
    rep.files.push_back("paper_check.txt");
  }
  return rep;
}

}  // namespace pd
