#include "pd/make_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <filesystem>

#include "geom/error.hpp"
#include "pd/report_csv.hpp"
#include "pd/result_file.hpp"
#include "pd/xdmf.hpp"

namespace pd {

namespace fs = std::filesystem;

namespace {

std::string percent(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g %%", 100.0 * fraction);
  return buf;
}

/// Label of a curve: its sweep point, or the file stem for an uncemented body.
std::string label_of(const ResultRow& r) {
  if (r.scheme == "none") return fs::path(r.file).stem().string();
  return r.scheme + ", φ = " + percent(r.cement_fraction);
}

/// Index of the frame whose time is nearest `t`.
std::size_t nearest_frame(const std::vector<double>& times, double t) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < times.size(); ++k)
    if (std::abs(times[k] - t) < std::abs(times[best] - t)) best = k;
  return best;
}

void write_snapshot(const std::string& xmf, const std::string& h5_rel, std::size_t n,
                    std::size_t k, const std::string& name) {
  XdmfDescription d;
  d.h5_file = h5_rel;
  d.num_points = n;
  d.connectivity = "/points/index";
  d.name = name;
  const std::string g = "/frames/" + std::to_string(k);
  d.static_attributes = {{"damage", g + "/damage", 1, XdmfNumber::f8},
                         {"u", g + "/u", 3, XdmfNumber::f8},
                         {"body", "/points/body", 1, XdmfNumber::i4}};
  write_xdmf(xmf, d);
}

/// Young's moduli and the strain at the peak from the extensometer strain.
struct ExtensometerCurve {
  double youngs_modulus = std::numeric_limits<double>::quiet_NaN();  ///< window fit [Pa]
  double tangent_modulus = std::numeric_limits<double>::quiet_NaN(); ///< tangent at 0.5 σ_c [Pa]
  double strain_at_peak = std::numeric_limits<double>::quiet_NaN();  ///< [-]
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
  std::vector<CurveSeries> curves;
  for (const std::string& file : results) {
    ResultData d = read_result(file);
    CurveOptions co = opt.curve;
    co.source = file;
    co.strain_name = "/history/strain";
    co.stress_name = "/history/stress";
    const auto& strain = d.history.at("strain");
    const auto& stress = d.history.at("stress");
    CurveAnalysis a = analyse_curve(strain, stress, co);

    ResultRow row;
    row.file = file;
    const SampleInfo s = d.model.sample.value_or(SampleInfo{});
    row.scheme = s.scheme;
    // Sweeps group by the nominal fraction; an uncemented wrap ("none") has only its achieved
    // one (e.g. 1 for the pure-cement calibration cylinder).
    row.cement_fraction = s.scheme == "none" ? s.cement_fraction : s.target_cement_fraction;
    row.ucs = a.ucs;
    row.youngs_modulus = a.youngs_modulus;
    row.strain_at_peak = a.strain_at_peak;
    row.extra = {{"achieved_cement_fraction", s.cement_fraction},
                 {"rock_fraction", s.rock_fraction},
                 {"void_fraction", s.void_fraction},
                 {"r_squared", a.r_squared},
                 {"fit_points", static_cast<double>(a.fit_points)},
                 {"final_to_peak", a.final_ratio}};
    for (const char* key : {"points", "bonds", "steps", "loop_wall_time", "bond_updates_per_second",
                            "peak_memory"}) {
      auto it = d.summary.numbers.find(key);
      if (it != d.summary.numbers.end()) row.extra.emplace_back(key, it->second);
    }
    // Ē both ways (the 0.4–0.6 σ_c window fit, the tangent at 0.5 σ_c) from both strains
    // (platen, extensometer), appended after the older columns, whose positions scripts read.
    const ExtensometerCurve ext = extensometer_analysis(d.history, stress, co);
    row.extra.insert(row.extra.end(), {{"youngs_modulus_tangent50_pa", a.tangent_modulus},
                                       {"youngs_modulus_extensometer_pa", ext.youngs_modulus},
                                       {"youngs_modulus_tangent50_extensometer_pa", ext.tangent_modulus},
                                       {"strain_at_peak_extensometer", ext.strain_at_peak}});
    rep.rows.push_back(row);
    curves.push_back({label_of(row), strain, stress});

    if (!d.frame_times.empty()) {
      const std::string stem = fs::path(file).stem().string();
      const std::string rel = fs::relative(fs::absolute(file), fs::absolute(dir)).string();
      if (rel.find(':') != std::string::npos)
        throw geom::InputError(file + ": its path holds ':', which XDMF cannot refer to; rename it");
      const double t_peak = d.history.at("t")[a.peak_index];
      const std::size_t n = d.model.points.size();
      write_snapshot((fs::path(dir) / (stem + "_peak.xmf")).string(), rel, n,
                     nearest_frame(d.frame_times, t_peak), stem + " at peak");
      write_snapshot((fs::path(dir) / (stem + "_end.xmf")).string(), rel, n,
                     d.frame_times.size() - 1, stem + " at end");
      rep.files.push_back(stem + "_peak.xmf");
      rep.files.push_back(stem + "_end.xmf");
    }
  }
  rep.groups = group_results(rep.rows, opt.group_by);
  const fs::path out(dir);
  write_summary_csv((out / "summary.csv").string(), rep.rows);
  write_groups_csv((out / "groups.csv").string(), opt.group_by, rep.groups);
  rep.files.insert(rep.files.begin(), {"summary.csv", "groups.csv"});
  if (opt.plots) {
    plot_stress_strain((out / "stress_strain.png").string(), curves, opt.plot);
    rep.files.push_back("stress_strain.png");
    plot_vs_cement((out / "ucs_vs_cement.png").string(), rep.rows, CementPlot::ucs, measured, opt.plot);
    plot_vs_cement((out / "modulus_vs_cement.png").string(), rep.rows, CementPlot::youngs_modulus,
                   measured, opt.plot);
    rep.files.push_back("ucs_vs_cement.png");
    rep.files.push_back("modulus_vs_cement.png");
  }
  return rep;
}

}  // namespace pd
