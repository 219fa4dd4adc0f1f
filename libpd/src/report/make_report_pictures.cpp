// make_report's pictures (docs/postproc.md): the stress–strain curves per scheme, the damage
// sheets per scheme, and the Brazilian discs' load–displacement curves and failure pattern.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>

#include "make_report_detail.hpp"
#include "pd/damage_raster.hpp"
#include "pd/report_names.hpp"

namespace pd::detail {

namespace fs = std::filesystem;

namespace {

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

}  // namespace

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

namespace {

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

}  // namespace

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

}  // namespace pd::detail
