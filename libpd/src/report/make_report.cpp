// Over 500 lines: the campaign report's row, frame and picture steps share this file's helpers.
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
#include "pd/damage_raster.hpp"
#include "pd/report_csv.hpp"
#include "pd/report_names.hpp"
#include "pd/triaxial_report.hpp"
#include "pd/result_file.hpp"
#include "pd/xdmf.hpp"

namespace pd {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string format(const char* fmt, double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string percent(double fraction) { return format("%.4g %%", 100.0 * fraction); }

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

/// A history column at time `time`: linear in t between the rows around it, exact at a row
/// (pdsolve writes its frames at history rows), the end rows' values outside them.
double history_at(const History& h, const std::string& column, double time) {
  const std::vector<double>& t = h.at("t");
  const std::vector<double>& v = h.at(column);
  const auto hi = std::lower_bound(t.begin(), t.end(), time);
  if (hi == t.begin()) return v.front();
  if (hi == t.end()) return v.back();
  const std::size_t k = static_cast<std::size_t>(hi - t.begin());
  if (t[k] == time) return v[k];
  const double w = (time - t[k - 1]) / (t[k] - t[k - 1]);
  return v[k - 1] + w * (v[k] - v[k - 1]);
}

/// One state of a run as a snapshot shows it.
struct State {
  std::string step;  ///< "step 1234", or "row R" for a history without steps
  double t = 0;      ///< [s]
  double strain = 0; ///< platen strain [-]
  double stress = 0; ///< [Pa]

  std::string text() const {
    return step + ", ε = " + percent(strain) + ", σ = " + format("%.4g MPa", 1e-6 * stress);
  }
  void describe(std::vector<std::pair<std::string, std::string>>& info, const std::string& prefix) const {
    info.insert(info.end(), {{prefix + "step", step},
                             {prefix + "time_s", format("%.10g", t)},
                             {prefix + "strain", format("%.10g", strain)},
                             {prefix + "stress_pa", format("%.10g", stress)}});
  }
};

/// The peak row of the history.
State peak_state(const History& h, std::size_t row) {
  const bool steps = std::find(h.columns.begin(), h.columns.end(), "step") != h.columns.end();
  State s;
  s.step = steps ? format("step %.0f", h.at("step")[row]) : "row " + std::to_string(row);
  s.t = h.at("t")[row];
  s.strain = h.at("strain")[row];
  s.stress = h.at("stress")[row];
  return s;
}

/// What the snapshots of one result need: its history and frame list, not its model.
struct Frames {
  std::size_t points = 0;                 ///< N
  History history;
  std::vector<std::int64_t> frame_steps;  ///< #F
  std::vector<double> frame_times;        ///< #F [s]
};

/// Frame k of a result.
State frame_state(const Frames& d, std::size_t k) {
  State s;
  s.step = "step " + std::to_string(d.frame_steps[k]);
  s.t = d.frame_times[k];
  s.strain = history_at(d.history, "strain", s.t);
  s.stress = history_at(d.history, "stress", s.t);
  return s;
}

/// The frame at the peak row's time, else the nearest one.
std::size_t peak_frame(const std::vector<double>& times, double t_peak) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < times.size(); ++k)
    if (std::abs(times[k] - t_peak) < std::abs(times[best] - t_peak)) best = k;
  return best;
}

void write_snapshot(const std::string& xmf, const std::string& h5_rel, std::size_t n, std::size_t k,
                    const State& shown, const std::string& title,
                    std::vector<std::pair<std::string, std::string>> info) {
  XdmfDescription d;
  d.h5_file = h5_rel;
  d.num_points = n;
  d.connectivity = "/points/index";
  d.name = title;
  d.time = shown.t;
  info.insert(info.begin(), {{"result", h5_rel}, {"frame", std::to_string(k)}});
  shown.describe(info, "");
  d.information = std::move(info);
  const std::string g = "/frames/" + std::to_string(k);
  d.static_attributes = {{"damage", g + "/damage", 1, XdmfNumber::f8},
                         {"u", g + "/u", 3, XdmfNumber::f8},
                         {"body", "/points/body", 1, XdmfNumber::i4}};
  write_xdmf(xmf, d);
}

/// Writes <name>_peak.xmf (the frame at the peak row; where the result has none there, the
/// nearest frame, titled as such) and <name>_end.xmf (the last frame) into `dir`; adds them
/// to rep.files and, for a peak without its frame, a warning to rep.warnings.
void write_snapshots(const Frames& d, std::size_t peak_row, const std::string& file,
                     const std::string& h5_rel, const std::string& name, const fs::path& dir,
                     Report& rep) {
  const std::size_t n = d.points;
  const State peak = peak_state(d.history, peak_row);
  const std::size_t kp = peak_frame(d.frame_times, peak.t);
  const State at_kp = frame_state(d, kp);
  const bool exact = d.frame_times[kp] == peak.t;
  std::vector<std::pair<std::string, std::string>> info{{"shows", exact ? "peak" : "frame nearest the peak"}};
  std::string title = name + " at the peak: " + peak.text();
  if (!exact) {
    peak.describe(info, "peak_");
    title = name + ", frame nearest the peak: " + at_kp.text() + " (peak: " + peak.text() + ")";
    rep.warnings.push_back(file + ": no frame at the peak (" + peak.text() + "); " + name +
                           "_peak.xmf shows the nearest, " + at_kp.text() +
                           " (for a frame at every /history row, rerun pdsolve with --output-every "
                           "equal to its --history-every)");
  }
  write_snapshot((dir / (name + "_peak.xmf")).string(), h5_rel, n, kp, at_kp, title, info);

  const std::size_t ke = d.frame_times.size() - 1;
  const State end = frame_state(d, ke);
  info = {{"shows", "end"}};
  peak.describe(info, "peak_");
  write_snapshot((dir / (name + "_end.xmf")).string(), h5_rel, n, ke, end,
                 name + " at the end: " + end.text() + " (" + format("%.3g", end.stress / peak.stress) +
                     " σ_c)",
                 info);
  rep.files.push_back(name + "_peak.xmf");
  rep.files.push_back(name + "_end.xmf");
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

/// A scheme's name as part of a file name: letters, digits, '.', '-' and '_' kept, anything
/// else '_'.
std::string file_safe(const std::string& s) {
  std::string out = s.empty() ? "unnamed" : s;
  for (char& c : out)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_')) c = '_';
  return out;
}

/// The cemented schemes of the report, in the campaign's order.
std::vector<std::string> cemented_schemes(const std::vector<CampaignRow>& campaign) {
  std::vector<std::string> out;
  for (const CampaignRow& c : campaign)
    if (c.scheme != "none" && std::find(out.begin(), out.end(), c.scheme) == out.end()) out.push_back(c.scheme);
  return out;
}

/// stress_strain_<scheme>.png per cemented scheme (paper Figs. 16, 19): a colour per
/// fraction, each curve labelled by its fraction and, where the sweep point has several
/// results, its seed (its name where seeds repeat), a dash pattern per seed.
void plot_scheme_curves(const std::vector<CurveSeries>& curves, const std::vector<SampleInfo>& samples,
                        const fs::path& out, const PlotOptions& opt, Report& rep) {
  for (const std::string& scheme : cemented_schemes(rep.campaign)) {
    std::vector<std::size_t> mine;
    for (std::size_t i = 0; i < rep.rows.size(); ++i)
      if (rep.rows[i].scheme == scheme && rep.rows[i].test == "uniaxial") mine.push_back(i);
    if (mine.empty()) continue;
    std::stable_sort(mine.begin(), mine.end(), [&](std::size_t a, std::size_t b) {
      if (rep.rows[a].cement_fraction != rep.rows[b].cement_fraction)
        return rep.rows[a].cement_fraction < rep.rows[b].cement_fraction;
      return samples[a].seed < samples[b].seed;
    });
    std::vector<CurveSeries> drawn;
    for (std::size_t i : mine) {
      std::size_t n = 0, same_seed = 0;
      for (std::size_t j : mine)
        if (rep.rows[j].cement_fraction == rep.rows[i].cement_fraction) {
          ++n;
          same_seed += samples[j].seed == samples[i].seed;
        }
      CurveSeries c = curves[i];
      c.family = "φ = " + percent(rep.rows[i].cement_fraction);
      c.label = c.family;
      if (n > 1) c.label += same_seed > 1 ? ", " + rep.names[i] : ", seed " + std::to_string(samples[i].seed);
      drawn.push_back(std::move(c));
    }
    const std::string png = "stress_strain_" + file_safe(scheme) + ".png";
    plot_stress_strain((out / png).string(), drawn, opt, scheme_label(scheme) + ": stress–strain curves");
    rep.files.push_back(png);
  }
}

/// The damage pictures of one frame of a result: seen through and in the section.
struct FramePictures {
  DamageRaster projection, section;
};

/// Renders frame k of a result's sample points (rock and cement bodies) at their displaced
/// positions, h the sample's point spacing.
FramePictures frame_pictures(const std::string& file, const Model& model, std::size_t k, double h) {
  const Frame f = read_frame(file, k);
  std::vector<double> x, damage;
  for (std::size_t i = 0; i < model.points.size(); ++i) {
    if (model.bodies.kind[std::size_t(model.points.body[i])] == static_cast<int>(BodyKind::platen)) continue;
    for (int c = 0; c < 3; ++c) x.push_back(model.points.x[3 * i + c] + f.u[3 * i + c]);
    damage.push_back(f.damage[i]);
  }
  DamageRasterOptions o;
  o.spacing = h;
  FramePictures p;
  p.projection = render_damage(x, damage, *model.sample, o);
  o.view = DamageView::section;
  p.section = render_damage(x, damage, *model.sample, o);
  return p;
}

/// "ε 0.312 %, σ 3.21 MPa", the state a picture shows.
std::string caption(const State& s) {
  return format("ε %.3g %%", 100 * s.strain) + ", σ " + format("%.3g MPa", 1e-6 * s.stress);
}

/// The sheet's title: what it shows, and the slab of its sections.
std::string damage_sheet_title(const std::string& what, const std::string& plane, double h, bool one_h) {
  return what + "; section: points within ±" + (one_h ? format("%.3g mm", 1e3 * h) : std::string("h")) + " of " +
         plane;
}

/// One damage sheet: a column per result of `chosen` (titled by `column_titles`); rows: at the
/// peak frame (as <name>_peak.xmf: the nearest where none is at the peak) seen through and in
/// the section, and the same at the last frame.
/// @param[in] what, plane  the title's head and the section's plane
void draw_damage_sheet(const std::vector<std::string>& results, const std::vector<std::size_t>& chosen,
                       std::vector<std::string> column_titles, const std::string& what, const std::string& plane,
                       const std::vector<Frames>& frames, const std::vector<CurveAnalysis>& analyses,
                       const fs::path& png, const PlotOptions& opt) {
  DamageSheet sheet;
  sheet.row_titles = {"at the peak: seen through", "at the peak: section", "at the end: seen through",
                      "at the end: section"};
  sheet.column_titles = std::move(column_titles);
  std::vector<FramePictures> peak, end;
  std::vector<std::string> peak_caption, end_caption;
  double h_first = 0;
  bool one_h = true;
  for (std::size_t i : chosen) {
    const ResultData d = read_result(results[i]);
    const double h = sample_point_spacing(d.model);
    if (h_first == 0) h_first = h;
    one_h = one_h && std::abs(h - h_first) <= 1e-9 * h_first;
    const Frames& fr = frames[i];
    const State at_peak = peak_state(fr.history, analyses[i].peak_index);
    const std::size_t kp = peak_frame(fr.frame_times, at_peak.t), ke = fr.frame_times.size() - 1;
    peak.push_back(frame_pictures(results[i], d.model, kp, h));
    end.push_back(frame_pictures(results[i], d.model, ke, h));
    const State shown = frame_state(fr, kp), last = frame_state(fr, ke);
    peak_caption.push_back(caption(shown) + (fr.frame_times[kp] == at_peak.t ? "" : "\n(frame nearest the peak)"));
    // A disc's peak stress is its σ_t (2P/(π D t)), a cylinder's its σ_c.
    const bool disc = d.model.sample && d.model.sample->test == "brazilian";
    end_caption.push_back(format("ε %.3g %%", 100 * last.strain) + (disc ? ", σ/σ_t " : ", σ/σ_c ") +
                          format("%.2g", last.stress / at_peak.stress));
  }
  sheet.title = damage_sheet_title(what, plane, h_first, one_h);
  const std::size_t cols = chosen.size();
  for (int row = 0; row < 4; ++row)
    for (std::size_t c = 0; c < cols; ++c) {
      const FramePictures& p = row < 2 ? peak[c] : end[c];
      sheet.pictures.push_back(row % 2 == 0 ? p.projection : p.section);
      // The state once per frame, above its seen-through picture.
      sheet.captions.push_back(row % 2 == 1 ? "" : row < 2 ? peak_caption[c] : end_caption[c]);
    }
  plot_damage_sheet(png.string(), sheet, opt);
}

/// Whether result i can have damage pictures: frames, and a sample with a shape; warns if not.
bool has_pictures(const std::vector<std::string>& results, const std::vector<SampleInfo>& samples,
                  const std::vector<Frames>& frames, std::size_t i, Report& rep) {
  if (frames[i].frame_times.empty()) return false;
  if (samples[i].diameter > 0 && samples[i].height > 0) return true;
  rep.warnings.push_back(results[i] + ": the sample has no cylinder (diameter, height); no damage picture of it");
  return false;
}

/// damage_<scheme>.png per cemented scheme (paper Fig. 20): a column per cement fraction,
/// the uniaxial result of its smallest seed among those with frames (the first given where
/// seeds tie).
void plot_damage_sheets(const std::vector<std::string>& results, const std::vector<SampleInfo>& samples,
                        const std::vector<Frames>& frames, const std::vector<CurveAnalysis>& analyses,
                        const fs::path& out, const PlotOptions& opt, Report& rep) {
  for (const std::string& scheme : cemented_schemes(rep.campaign)) {
    std::map<double, std::size_t> chosen;  // cement fraction -> result
    for (std::size_t i = 0; i < rep.rows.size(); ++i) {
      if (rep.rows[i].scheme != scheme || rep.rows[i].test != "uniaxial" || !has_pictures(results, samples, frames, i, rep))
        continue;
      const auto [it, added] = chosen.emplace(rep.rows[i].cement_fraction, i);
      if (!added && samples[i].seed < samples[it->second].seed) it->second = i;
    }
    if (chosen.empty()) continue;
    std::vector<std::size_t> columns;
    std::vector<std::string> titles;
    for (const auto& [phi, i] : chosen) {
      columns.push_back(i);
      titles.push_back("φ = " + percent(phi) + "\n" +
                       (samples[i].seed > 0 ? "seed " + std::to_string(samples[i].seed) : rep.names[i]));
    }
    const std::string png = "damage_" + file_safe(scheme) + ".png";
    draw_damage_sheet(results, columns, titles,
                      scheme_label(scheme) + ": damage at the peak and at the end\nfirst seed of each fraction",
                      "the axial plane", frames, analyses, out / png, opt);
    rep.files.push_back(png);
  }
}

/// The Brazilian discs' pictures: load_displacement.png (P against the platens' approach,
/// ASTM D3967 §9) and damage_brazilian.png (the failure pattern: a column per disc with
/// frames, seen along the disc's axis, the section its mid-plane).
void plot_brazilian(const std::vector<std::string>& results, const std::vector<SampleInfo>& samples,
                    const std::vector<Frames>& frames, const std::vector<CurveAnalysis>& analyses,
                    const fs::path& out, const PlotOptions& opt, Report& rep) {
  std::vector<CurveSeries> curves;
  std::vector<std::size_t> pictured;
  std::vector<std::string> titles;
  for (std::size_t i = 0; i < rep.rows.size(); ++i) {
    if (rep.rows[i].test != "brazilian") continue;
    const History& h = frames[i].history;
    const SampleInfo& s = samples[i];
    // The approach is the platen strain times the platens' initial gap (pdsolve's H₀).
    const double gap = s.platen_mode == "rigid" ? s.platen_top - s.platen_bottom : s.height;
    CurveSeries c{rep.names[i], h.at("strain"), h.at("force_top"), ""};
    for (std::size_t k = 0; k < c.strain.size(); ++k)
      c.strain[k] *= gap, c.stress[k] = 0.5 * (c.stress[k] + h.at("force_bottom")[k]);
    curves.push_back(std::move(c));
    if (!has_pictures(results, samples, frames, i, rep)) continue;
    pictured.push_back(i);
    titles.push_back(rep.names[i] + "\nσ_t " + format("%.3g MPa", 1e-6 * analyses[i].ucs));
  }
  if (curves.empty()) return;
  plot_load_displacement((out / "load_displacement.png").string(), curves, opt, "Brazilian discs");
  rep.files.push_back("load_displacement.png");
  if (pictured.empty()) return;
  draw_damage_sheet(results, pictured, titles, "Brazilian discs:\ndamage at the peak and at the end\nseen along the axis",
                    "the mid-plane", frames, analyses, out / "damage_brazilian.png", opt);
  rep.files.push_back("damage_brazilian.png");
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
      write_snapshots(frames[i], analyses[i].peak_index, results[i], rel[i], rep.names[i], fs::path(dir), rep);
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
    plot_scheme_curves(curves, samples, out, opt.plot, rep);
    plot_damage_sheets(results, samples, frames, analyses, out, opt.plot, rep);
    plot_brazilian(results, samples, frames, analyses, out, opt.plot, rep);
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
