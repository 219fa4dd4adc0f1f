// plot_vs_cement (plot.hpp): UCS or Young's modulus against the cement volume fraction, one
// series per scheme, with the measured points.
#include "pd/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "geom/error.hpp"
#include "plot_detail.hpp"

namespace pd {

namespace {

namespace fs = std::filesystem;

// The figures' shared helpers (plot_detail.hpp).
using namespace detail;

/// One point of plot_vs_cement: a group's mean ± sample std over n rows, or a measured point
/// (n = 0).
struct CementPoint {
  double phi = 0;   ///< cement volume fraction [-]
  double mean = 0;  ///< [Pa]
  double sd = 0;    ///< [Pa]; NaN: none (n < 2, or not measured)
  std::size_t n = 0;
  std::string label;  ///< the members' file stems (for the note on uncemented bodies)
};

/// The sweep points of one scheme, in increasing cement fraction.
struct CementSeries {
  std::string scheme;
  std::vector<CementPoint> points;
  std::size_t min_n = 0, max_n = 0;  ///< over the points
};

/// The groups of (scheme, cement fraction) with a value of the quantity, one series per
/// scheme (group_results sorts them by scheme, then fraction).
std::vector<CementSeries> cement_series(const std::vector<ResultRow>& rows, CementPlot quantity) {
  std::vector<CementSeries> out;
  for (const auto& g : group_results(rows, {"scheme", "cement_fraction"})) {
    const Statistic& s = quantity == CementPlot::ucs ? g.ucs : g.youngs_modulus;
    const double phi = rows[g.members.front()].cement_fraction;
    if (s.n == 0 || !std::isfinite(phi)) continue;
    if (out.empty() || out.back().scheme != g.key[0]) out.push_back({g.key[0], {}, s.n, s.n});
    CementSeries& series = out.back();
    CementPoint p{phi, s.mean, s.stddev, s.n, ""};
    for (std::size_t m : g.members) {
      const std::string name = fs::path(rows[m].file).stem().string();
      if (p.label.find(name) == std::string::npos) p.label += (p.label.empty() ? "" : ", ") + name;
    }
    series.points.push_back(p);
    series.min_n = std::min(series.min_n, s.n);
    series.max_n = std::max(series.max_n, s.n);
  }
  return out;
}

/// "(n = 3)" for a series whose points have one n, "(n = 1–3, labelled)" otherwise.
std::string n_text(const CementSeries& s) {
  if (s.min_n == s.max_n) return "(n = " + std::to_string(s.min_n) + ")";
  return "(n = " + std::to_string(s.min_n) + "–" + std::to_string(s.max_n) + ", labelled)";
}

/// A line of the note on what is off the axes: "pure-cement (φ = 100 %): 85.03 MPa, n = 1".
std::string reference_text(const std::string& label, const CementPoint& p, double scale,
                           const std::string& unit) {
  char buf[160];
  std::snprintf(buf, sizeof buf, " (φ = %.4g %%): %.4g", 100.0 * p.phi, scale * p.mean);
  std::string s = label + buf;
  if (!std::isnan(p.sd)) {
    std::snprintf(buf, sizeof buf, " ± %.2g", scale * p.sd);
    s += buf;
  }
  s += " " + unit;
  if (p.n > 0) s += ", n = " + std::to_string(p.n);
  return s;
}

/// What plot_vs_cement draws on its axes and what it names in the note above them.
struct CementPicture {
  std::vector<CementSeries> cgm;   ///< the series drawn (the CGM schemes')
  std::vector<CementPoint> inside;  ///< the measured points drawn (CGM samples')
  std::vector<std::string> note;    ///< a line per pure material off the axes
};

CementPicture cement_picture(const std::vector<ResultRow>& rows, CementPlot quantity,
                             const std::vector<MeasuredPoint>& measured, double scale, const std::string& unit) {
  const bool ucs = quantity == CementPlot::ucs;
  CementPicture out;
  std::vector<CementSeries>& cgm = out.cgm;
  std::vector<CementSeries> uncemented;
  for (CementSeries& s : cement_series(rows, quantity))
    (s.scheme == "none" ? uncemented : cgm).push_back(std::move(s));
  std::vector<CementPoint>& inside = out.inside;
  std::vector<CementPoint> pure;  // measured pure materials
  for (const auto& p : measured) {
    const double v = ucs ? p.ucs : p.youngs_modulus;
    if (std::isnan(v)) continue;
    const CementPoint c{p.cement_fraction, v, ucs ? p.ucs_std : p.youngs_modulus_std, 0, "measured"};
    (p.cement_fraction > 0 && p.cement_fraction < 1 ? inside : pure).push_back(c);
  }
  // The CGM samples hold 0.2–20 MPa where pure cement holds 85: the uncemented bodies and
  // measured pure materials would press them to the floor, so they are named in a note
  // instead. Without CGM results they are what there is to draw.
  if (cgm.empty()) {
    cgm = std::move(uncemented);
    uncemented.clear();
    inside.insert(inside.end(), pure.begin(), pure.end());
    pure.clear();
  }
  for (const CementSeries& s : uncemented)
    for (const CementPoint& p : s.points) out.note.push_back(reference_text(p.label, p, scale, unit));
  for (const CementPoint& p : pure) out.note.push_back(reference_text(p.label, p, scale, unit));
  return out;
}

}  // namespace

void plot_vs_cement(const std::string& png_path, const std::vector<ResultRow>& rows,
                    CementPlot quantity, const std::vector<MeasuredPoint>& measured,
                    const PlotOptions& opt) {
  const bool ucs = quantity == CementPlot::ucs;
  const double scale = ucs ? 1e-6 : 1e-9;  // Pa -> MPa or GPa
  const std::string stem = fs::path(png_path).stem().string();
  const std::string unit = ucs ? "MPa" : "GPa";
  const std::string col = ucs ? "ucs" : "modulus";

  CementPicture picture = cement_picture(rows, quantity, measured, scale, unit);
  const std::vector<CementSeries>& cgm = picture.cgm;
  const std::vector<CementPoint>& inside = picture.inside;
  const std::vector<std::string>& note = picture.note;
  if (cgm.empty() && inside.empty())
    throw geom::InputError("nothing to plot in " + png_path + ": no result has a " +
                           (ucs ? "UCS" : "Young's modulus") +
                           " with a cement fraction, and no measured point has one");

  // The data: one block per scheme, then the measured points.
  std::ostringstream dat;
  dat << "# pdcgm postproc: " << (ucs ? "UCS" : "Young's modulus")
      << " against cement volume fraction; one block per scheme (gnuplot index), then the "
         "measured points; std NaN where n < 2 (no error bar)\n";
  double x_lo = INFINITY, x_hi = -INFINITY;
  int blocks = 0;
  auto block = [&](const std::string& title, const std::vector<CementPoint>& points, bool with_n) {
    if (blocks++) dat << "\n\n";
    dat << "# " << title << "\n# cement_fraction[%] " << col << "[" << unit << "] " << col
        << "_std[" << unit << "]" << (with_n ? " n" : "") << "\n";
    for (const CementPoint& p : points) {
      dat << g10(100.0 * p.phi) << ' ' << g10(scale * p.mean) << ' '
          << (std::isnan(p.sd) ? "NaN" : g10(scale * p.sd));
      if (with_n) dat << ' ' << p.n;
      dat << '\n';
      x_lo = std::min(x_lo, 100.0 * p.phi);
      x_hi = std::max(x_hi, 100.0 * p.phi);
    }
  };
  for (const CementSeries& s : cgm) block(s.scheme, s.points, true);
  if (!inside.empty()) block("measured", inside, false);

  // The script: the axes span the data; the legend and the note sit outside them.
  const double pad = x_hi > x_lo ? 0.06 * (x_hi - x_lo) : std::max(1.0, 0.1 * x_hi);
  // A little past the outermost points (6 % of the span; 0–100 % data give −6 to 106 %), so
  // that a point at 0 or 100 % is not drawn over the border; never below 0 for data above it.
  const double x_min = x_lo > 0 ? std::max(0.0, x_lo - pad) : x_lo - pad, x_max = x_hi + pad;
  std::ostringstream gp;
  gp << preamble(ucs ? "UCS against cement volume fraction"
                     : "Young's modulus against cement volume fraction",
                 stem, opt)
     << "set xlabel 'Cement volume fraction φ [%]'\n"
     << "set ylabel " << (ucs ? "'UCS σ_c [MPa]'" : "'Young''s modulus Ē [GPa]'") << "\n"
     << "set xrange [" << g10(x_min) << ":" << g10(x_max) << "]\n"
     // From 0 up, unless a value is negative (a failed fit must show, not break the plot).
     << "set yrange [*<0:*]\n"
     << "set offsets 0, 0, graph 0.08, 0\n"
     << "set bars 1.5\n"
     << "set key below center vertical maxrows 4 nobox\n";
  // Say what the bars are where there are any.
  if (std::any_of(cgm.begin(), cgm.end(), [](const CementSeries& s) { return s.max_n > 1; }))
    gp << "set key title \"\\nbars: ± one sample standard deviation over the n results\" noenhanced\n";
  if (!note.empty()) {
    std::string title = "Pure materials, off these axes:";
    for (const auto& line : note) title += "\n" + line;
    gp << "set title " << gp_dquote(title) << " noenhanced font '," << opt.font_size * 4 / 5 << "'\n";
  }
  // Points of pure materials (a report of the calibration cylinders) say which they are.
  for (const CementSeries& s : cgm)
    if (s.scheme == "none")
      for (const CementPoint& p : s.points)
        // Beside the point, on the side towards the middle (not past the border).
        gp << "set label " << gp_quote(p.label) << " at " << g10(100.0 * p.phi) << ", "
           << g10(scale * p.mean)
           << (100.0 * p.phi > 0.5 * (x_lo + x_hi) ? " right offset character -1" : " left offset character 1")
           << ", character 0.8 noenhanced\n";
  std::vector<std::string> parts;
  const std::string dat_name = gp_quote(stem + ".dat");
  auto source = [&](int b) { return (parts.empty() ? dat_name : std::string("''")) + " index " + std::to_string(b); };
  for (std::size_t b = 0; b < cgm.size(); ++b) {
    const CementSeries& s = cgm[b];
    const std::string lt = " linetype " + std::to_string(b + 1);
    const std::string style = s.scheme == "none" ? "points" : "linespoints";
    parts.push_back(source(int(b)) + " using 1:2 with " + style + lt + " title " +
                    gp_quote(scheme_label(s.scheme) + " " + n_text(s)) + " noenhanced");
    // Error bars only where n > 1: a group of one has no spread to show.
    if (s.max_n > 1)
      parts.push_back(source(int(b)) + " using 1:($4 > 1 ? $2 : NaN):3 with yerrorbars" + lt +
                      " pointsize 0 notitle");
    // Sweep points of different n: each says its own.
    if (s.min_n != s.max_n)
      parts.push_back(source(int(b)) + " using 1:2:(sprintf('n = %d', $4)) with labels offset 0,1.3"
                      " textcolor lt " + std::to_string(b + 1) + " notitle");
  }
  if (!inside.empty()) {
    const int b = int(cgm.size());
    const std::string black = " linecolor rgb '#000000' linewidth 1.5";
    parts.push_back(source(b) + " using 1:2 with points" + black + " pointtype 5 pointsize 1.8 title 'measured'");
    if (std::any_of(inside.begin(), inside.end(), [](const CementPoint& p) { return !std::isnan(p.sd); }))
      parts.push_back(source(b) + " using 1:2:3 with yerrorbars" + black + " pointsize 0 notitle");
  }
  gp << "plot \\\n";
  for (std::size_t k = 0; k < parts.size(); ++k) gp << "  " << parts[k] << (k + 1 < parts.size() ? ", \\\n" : "\n");
  draw(png_path, dat.str(), gp.str(), opt);
}

}  // namespace pd
