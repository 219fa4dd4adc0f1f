// Over 500 lines: every gnuplot figure shares the preamble, quoting and axes helpers of this file.
#include "pd/plot.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>

#include "geom/error.hpp"
#include "pd/atomic_output.hpp"
#include "report_detail.hpp"

namespace pd {
namespace {

namespace fs = std::filesystem;

/// A string as a gnuplot single-quoted literal (a quote is written twice).
std::string gp_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += '\'';
    q += c;
  }
  return q + "'";
}

std::string g10(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// Colour-blind-safe palette (Okabe & Ito 2008), one per linetype 1..8, cycled beyond.
const char* const kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                "#E69F00", "#56B4E9", "#F0E442", "#000000"};

/// Terminal choice, fonts, grid and colours shared by every plot.
std::string preamble(const std::string& what, const std::string& stem, const PlotOptions& opt) {
  if (opt.terminal != "auto" && opt.terminal != "pngcairo" && opt.terminal != "png")
    throw geom::InputError("plot terminal '" + opt.terminal +
                           "' is not one of auto, pngcairo, png");
  if (opt.width < 100 || opt.height < 100 || opt.font_size < 4)
    throw geom::InputError("plot size " + std::to_string(opt.width) + "×" +
                           std::to_string(opt.height) + " px, font " +
                           std::to_string(opt.font_size) + " pt is too small");
  const std::string size = std::to_string(opt.width) + "," + std::to_string(opt.height);
  const std::string font = gp_quote(opt.font + "," + std::to_string(opt.font_size));
  std::ostringstream gp;
  gp << "# " << what << " — written by pdcgm postproc.\n"
     << "# Restyle and redraw in this folder: gnuplot " << stem << ".gp\n"
     << "if (!exists(\"outfile\")) outfile = " << gp_quote(stem + ".png") << "\n"
     << "term = " << gp_quote(opt.terminal) << "\n"
     << "if (term eq 'auto') { term = (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) ? "
        "'pngcairo' : 'png' }\n"
     << "if (term eq 'pngcairo') {\n"
     << "  set terminal pngcairo size " << size << " enhanced font " << font
     << " linewidth 1.5 rounded\n"
     << "} else {\n"
     << "  set terminal png size " << size << " enhanced font " << font << " linewidth 1.5\n"
     << "}\n"
     << "set output outfile\n"
     << "set encoding utf8\n"
     << "set border linewidth 1\n"
     << "set tics out nomirror\n"
     << "set mxtics 2\n"
     << "set mytics 2\n"
     << "set grid xtics ytics linecolor rgb '#c8c8c8' linewidth 0.7 dashtype 2\n"
     << "set key Left reverse samplen 2.5 spacing 1.1\n";
  for (int k = 0; k < 8; ++k)
    gp << "set linetype " << k + 1 << " linecolor rgb '" << kPalette[k]
       << "' linewidth 2 pointtype 7 pointsize 1.6\n";
  gp << "set linetype cycle 8\n";
  return gp.str();
}

/// PATH lookup of an executable; "" when not found.
std::string find_executable(const std::string& name) {
  if (name.empty()) return "";
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t a = 0;
  while (a <= dirs.size()) {
    std::size_t b = dirs.find(':', a);
    if (b == std::string::npos) b = dirs.size();
    // An empty PATH entry means the current folder.
    std::string cand = b > a ? dirs.substr(a, b - a) : std::string(".");
    cand += '/';
    cand += name;
    struct stat st {};
    if (::stat(cand.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(cand.c_str(), X_OK) == 0)
      return cand;
    a = b + 1;
  }
  return "";
}

/// Writes <stem><data_ext> (the data) and <stem>.gp in the PNG's folder and runs gnuplot
/// there on a temporary output name, renamed to <stem>.png once gnuplot has succeeded.
void draw(const std::string& png_path, const std::string& data, const std::string& script,
          const PlotOptions& opt, const std::string& data_ext = ".dat") {
  const fs::path png(png_path);
  const fs::path dir = png.parent_path().empty() ? fs::path(".") : png.parent_path();
  const std::string stem = png.stem().string();
  const fs::path dat = dir / (stem + data_ext), gp = dir / (stem + ".gp");
  write_file_atomic(dat.string(), data);
  write_file_atomic(gp.string(), script);

  const std::string exe = find_executable(opt.gnuplot);
  if (exe.empty())
    throw geom::InputError("gnuplot not found: install gnuplot-nox (apt-get install "
                           "gnuplot-nox) or name its path; the plot data and script are in " +
                           dir.string() + " (" + stem + data_ext + ", " + stem + ".gp)");

  const std::string tmp_name = stem + ".png.tmp";
  const fs::path tmp = dir / tmp_name, log = dir / (stem + ".gnuplot.log");
  const std::string set_out = "outfile=" + gp_quote(tmp_name);
  const std::string gp_name = stem + ".gp";
  const std::string dir_s = dir.string(), log_s = fs::absolute(log).string();
  // Everything the child needs is built before fork(): after it only async-signal-safe calls.
  std::vector<char*> argv{const_cast<char*>("gnuplot"), const_cast<char*>("-e"),
                          const_cast<char*>(set_out.c_str()),
                          const_cast<char*>(gp_name.c_str()), nullptr};
  const pid_t pid = ::fork();
  if (pid < 0)
    throw geom::InputError(std::string("cannot start gnuplot: fork failed (") +
                           std::strerror(errno) + ")");
  if (pid == 0) {
    const int out = ::open(log_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    if (out < 0 || in < 0 || ::chdir(dir_s.c_str()) != 0) ::_exit(126);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(out, 2);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::string messages;
  {
    std::error_code ec;
    if (fs::exists(log, ec)) messages = detail::trim(detail::read_file(log.string(), "gnuplot log"));
    fs::remove(log, ec);
  }
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::error_code ec;
  const bool made = fs::exists(tmp, ec) && fs::file_size(tmp, ec) > 0;
  if (!ok || !made) {
    fs::remove(tmp, ec);
    std::string why = !WIFEXITED(status)  ? "was killed"
                      : ok                ? "wrote no image"
                                          : "exited with status " +
                                                std::to_string(WEXITSTATUS(status));
    if (messages.size() > 2000) messages = "…" + messages.substr(messages.size() - 2000);
    throw geom::InputError("gnuplot " + why + " drawing " + png_path + " (script " +
                           gp.string() + ")" + (messages.empty() ? "" : ":\n" + messages));
  }
  fs::rename(tmp, png, ec);
  if (ec)
    throw geom::InputError("cannot rename " + tmp.string() + " to " + png_path + " (" +
                           ec.message() + ")");
}

void check_curve(const CurveSeries& c, std::size_t i) {
  const std::string name = "curve " + std::to_string(i) + " ('" + c.label + "')";
  if (c.strain.empty() || c.strain.size() != c.stress.size())
    throw geom::InputError(name + " has " + std::to_string(c.strain.size()) + " strains and " +
                           std::to_string(c.stress.size()) +
                           " stresses; give the same non-zero number");
  for (std::size_t k = 0; k < c.strain.size(); ++k)
    if (!std::isfinite(c.strain[k]) || !std::isfinite(c.stress[k]))
      throw geom::InputError(name + ": row " + std::to_string(k) + " is not finite");
}

/// A string as a gnuplot double-quoted literal, in which "\n" breaks the line.
std::string gp_dquote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '\n') {
      q += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

/// Characters in the widest line of a text (UTF-8 continuation bytes not counted), to size
/// the room it needs: fonts in points render at about a pixel a point, an average glyph of
/// DejaVu Sans about 0.62 em wide (measured on a sheet title).
double widest_line(const std::string& t) {
  std::size_t most = 0, n = 0;
  for (char c : t) {
    if (c == '\n') n = 0;
    else if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) most = std::max(most, ++n);
  }
  return double(most);
}
constexpr double kGlyphEm = 0.62;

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

}  // namespace

bool gnuplot_available(const std::string& gnuplot) { return !find_executable(gnuplot).empty(); }

std::string scheme_label(const std::string& scheme) {
  if (scheme == "bonds") return "scheme 1: bonds";
  if (scheme == "clogs") return "scheme 2: bonds + clogs";
  if (scheme == "clogs-defects") return "scheme 3: bonds + clogs + defects";
  if (scheme == "none") return "pure materials (scheme none)";
  return scheme.empty() ? "(no scheme)" : scheme;
}

void plot_curves(const std::string& png_path, const std::vector<CurveSeries>& curves, const PlotOptions& opt,
                 const std::string& title, const CurveAxes& axes) {
  if (curves.empty())
    throw geom::InputError(std::string("no ") + axes.name + " to plot in " + png_path);
  const std::string stem = fs::path(png_path).stem().string();
  // Data: one block per curve (gnuplot `index`), in the axes' units.
  std::ostringstream dat;
  dat << "# pdcgm postproc: " << axes.name << ", one block per result (gnuplot index)\n";
  std::map<std::string, int> colour;  // family -> linetype
  std::map<std::string, int> dash;    // label -> its place in its family (0, 1, …)
  std::map<std::string, int> family_size;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const auto& c = curves[i];
    check_curve(c, i);
    const std::string& family = c.family.empty() ? c.label : c.family;
    colour.emplace(family, int(colour.size()) + 1);
    if (!dash.count(c.label)) dash[c.label] = family_size[family]++;
    if (i) dat << "\n\n";
    dat << "# " << i << ": " << c.label << "\n# " << axes.columns << "\n";
    for (std::size_t k = 0; k < c.strain.size(); ++k)
      dat << g10(axes.x_scale * c.strain[k]) << ' ' << g10(axes.y_scale * c.stress[k]) << '\n';
  }
  std::ostringstream gp;
  // The legend below holds as many entries a row as its longest label allows (the label and
  // its line sample, ≈ 110 px); beyond two rows the image grows by its rows instead of
  // squeezing the axes (a sweep of 6 fractions × 3 seeds: 6 rows of 3).
  PlotOptions look = opt;
  double longest = 0;
  for (const auto& [label, place] : dash) longest = std::max(longest, widest_line(label));
  const int per_row = std::max(1, int((opt.width - 100) / (kGlyphEm * opt.font_size * longest + 110)));
  const int legend_rows = int((dash.size() + std::size_t(per_row) - 1) / std::size_t(per_row));
  if (legend_rows > 2) look.height += int(1.3 * opt.font_size * (legend_rows - 2));
  gp << preamble(axes.heading, stem, look)
     << "set xlabel '" << axes.xlabel << "'\n"
     << "set ylabel '" << axes.ylabel << "'\n"
     << "set xrange [0:*]\n"
     << "set yrange [*<0:*]\n"
     << "set offsets 0, graph 0.02, graph 0.05, 0\n"
     // Below the axes the legend never hides a curve, however many there are.
     << "set key below center horizontal nobox\n";
  if (!title.empty()) gp << "set title " << gp_dquote(title) << " noenhanced\n";
  gp << "plot \\\n";
  const std::string dat_name = gp_quote(stem + ".dat");
  std::map<std::string, bool> titled;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const std::string& family = curves[i].family.empty() ? curves[i].label : curves[i].family;
    const int lt = colour[family];
    // A family's labels differ in their dash pattern, and so do the families beyond the
    // eight colours.
    const int dt = 1 + (dash[curves[i].label] + (lt - 1) / 8) % 5;
    gp << "  " << (i ? "''" : dat_name) << " index " << i << " using 1:2 with lines linetype "
       << lt << " dashtype " << dt << ' ';
    if (!titled[curves[i].label]) {
      gp << "title " << gp_quote(curves[i].label) << " noenhanced";
      titled[curves[i].label] = true;
    } else {
      gp << "notitle";
    }
    gp << (i + 1 < curves.size() ? ", \\\n" : "\n");
  }
  draw(png_path, dat.str(), gp.str(), look);
}

void plot_stress_strain(const std::string& png_path, const std::vector<CurveSeries>& curves,
                        const PlotOptions& opt, const std::string& title) {
  plot_curves(png_path, curves, opt, title,
              {"stress–strain curves", "Stress–strain curves", "strain[%] stress[MPa]", "Axial strain ε [%]",
               "Axial stress σ [MPa]", 100.0, 1e-6});
}

void plot_load_displacement(const std::string& png_path, const std::vector<CurveSeries>& curves,
                            const PlotOptions& opt, const std::string& title) {
  plot_curves(png_path, curves, opt, title,
              {"load–displacement curves", "Load–displacement curves", "displacement[mm] load[kN]",
               "Platen displacement [mm]", "Load P [kN]", 1e3, 1e-3});
}

void plot_vs_cement(const std::string& png_path, const std::vector<ResultRow>& rows,
                    CementPlot quantity, const std::vector<MeasuredPoint>& measured,
                    const PlotOptions& opt) {
  const bool ucs = quantity == CementPlot::ucs;
  const double scale = ucs ? 1e-6 : 1e-9;  // Pa -> MPa or GPa
  const std::string stem = fs::path(png_path).stem().string();
  const std::string unit = ucs ? "MPa" : "GPa";
  const std::string col = ucs ? "ucs" : "modulus";

  // 1. What is drawn on the axes and what is named in the note above them.
  std::vector<CementSeries> cgm, uncemented;
  for (CementSeries& s : cement_series(rows, quantity))
    (s.scheme == "none" ? uncemented : cgm).push_back(std::move(s));
  std::vector<CementPoint> inside, pure;  // measured CGM points; measured pure materials
  for (const auto& p : measured) {
    const double v = ucs ? p.ucs : p.youngs_modulus;
    if (std::isnan(v)) continue;
    const CementPoint c{p.cement_fraction, v, ucs ? p.ucs_std : p.youngs_modulus_std, 0, "measured"};
    (p.cement_fraction > 0 && p.cement_fraction < 1 ? inside : pure).push_back(c);
  }
  // The CGM samples hold 0.2–20 MPa where pure cement holds 85: the uncemented bodies and
  // measured pure materials would press them to the floor, so they are named in a note
  // instead. Without CGM results they are what there is to draw.
  std::vector<std::string> note;
  if (cgm.empty()) {
    cgm = std::move(uncemented);
    uncemented.clear();
    inside.insert(inside.end(), pure.begin(), pure.end());
    pure.clear();
  }
  for (const CementSeries& s : uncemented)
    for (const CementPoint& p : s.points) note.push_back(reference_text(p.label, p, scale, unit));
  for (const CementPoint& p : pure) note.push_back(reference_text(p.label, p, scale, unit));
  if (cgm.empty() && inside.empty())
    throw geom::InputError("nothing to plot in " + png_path + ": no result has a " +
                           (ucs ? "UCS" : "Young's modulus") +
                           " with a cement fraction, and no measured point has one");

  // 2. The data: one block per scheme, then the measured points.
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

  // 3. The script: the axes span the data; the legend and the note sit outside them.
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

namespace {

/// A tic step of 1, 2 or 5 × 10^k that gives at most `most` steps over `span`.
double nice_step(double span, int most) {
  const double raw = span / most;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

}  // namespace

void plot_damage_sheet(const std::string& png_path, const DamageSheet& sheet, const PlotOptions& opt) {
  const std::size_t rows = sheet.row_titles.size(), cols = sheet.column_titles.size();
  if (rows == 0 || cols == 0 || sheet.pictures.size() != rows * cols ||
      (!sheet.captions.empty() && sheet.captions.size() != rows * cols))
    throw geom::InputError("damage sheet " + png_path + ": " + std::to_string(sheet.pictures.size()) +
                           " pictures and " + std::to_string(sheet.captions.size()) + " captions for " +
                           std::to_string(rows) + " rows × " + std::to_string(cols) +
                           " columns; give one per place");
  // 1. The shared ranges [mm]: the largest extent of any picture.
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const DamageRaster& r : sheet.pictures) {
    if (r.width == 0) continue;
    x_lo = std::min(x_lo, 1e3 * r.left);
    x_hi = std::max(x_hi, 1e3 * (r.left + r.width * r.pixel));
    y_lo = std::min(y_lo, 1e3 * r.bottom);
    y_hi = std::max(y_hi, 1e3 * (r.bottom + r.height * r.pixel));
  }
  if (!(x_hi > x_lo)) throw geom::InputError("damage sheet " + png_path + ": no picture to draw");

  // 2. The layout in pixels: pictures of a fixed width, their height to scale, the titles
  // outside them; then in screen fractions for gnuplot's margins.
  // Text is sized by lines, and the title's width by widest_line.
  const int fs = std::max(8, opt.font_size * 3 / 5), title_fs = fs * 5 / 4;
  const double ch = 1.5 * fs, title_ch = 1.5 * title_fs;  // a line of text [px]
  auto lines = [](const std::string& t) { return double(1 + std::count(t.begin(), t.end(), '\n')); };
  double column_lines = 1, caption_lines = 1;
  for (const auto& t : sheet.column_titles) column_lines = std::max(column_lines, lines(t));
  for (const auto& t : sheet.captions) caption_lines = std::max(caption_lines, lines(t));
  const double pw = 200, ph = pw * (y_hi - y_lo) / (x_hi - x_lo);
  const double title_block = 0.6 * ch + lines(sheet.title) * title_ch + 0.4 * ch;
  const double top = title_block + (column_lines + 0.4) * ch, bottom = 3.5 * ch, right = 6 * ch;
  const double caption = caption_lines * ch + 0.3 * ch, row_gap = 0.6 * ch, col_gap = 1.0 * ch;
  const double grid = cols * pw + (cols - 1) * col_gap;
  // Wide enough for the title; the grid centred in what the title adds.
  const double spare = std::max(0.0, kGlyphEm * title_fs * widest_line(sheet.title) + 2 * ch - (7.5 * ch + grid + right));
  const double left = 7.5 * ch + 0.5 * spare;
  const double W = left + grid + right + 0.5 * spare;
  const double H = top + rows * (caption + ph) + (rows - 1) * row_gap + bottom;
  auto sx = [&](double px) { return g10(px / W); };
  auto sy = [&](double px) { return g10(1 - px / H); };  // px from the top
  auto col_x = [&](std::size_t c) { return left + c * (pw + col_gap); };
  auto row_y = [&](std::size_t r) { return top + r * (caption + ph + row_gap) + caption; };  // picture top

  // 3. The pictures, one byte a pixel, one after the other.
  std::string raw;
  std::vector<std::size_t> offset;
  for (const DamageRaster& r : sheet.pictures) {
    offset.push_back(raw.size());
    for (float phi : r.damage)
      raw += char(std::isnan(phi) ? 255 : int(std::lround(254.0 * std::clamp(double(phi), 0.0, 1.0))));
  }

  PlotOptions look = opt;
  look.width = int(std::ceil(W));
  look.height = int(std::ceil(H));
  look.font_size = fs;
  const std::string stem = fs::path(png_path).stem().string();
  std::ostringstream gp;
  gp << preamble("Damage pictures", stem, look)
     << "# " << stem << ".raw: the pictures one after the other, each a row-major array of bytes from\n"
     << "# its bottom row, round(254 × damage), 255 where no point is.\n"
     << "unset grid\nunset key\nunset mxtics\nunset mytics\n"
     << "set palette defined (0 '#c8c8c8', 0.02 '#ffeda0', 0.25 '#feb24c', 0.5 '#f03b20', 1 '#67000d')\n"
     << "set cbrange [0:1]\nset cbtics 0.2\n"
     << "set cblabel 'damage [–] (0: intact, 1: every bond broken)' noenhanced\n"
     << "set xrange [" << g10(x_lo) << ":" << g10(x_hi) << "]\n"
     << "set yrange [" << g10(y_lo) << ":" << g10(y_hi) << "]\n"
     << "set xtics " << g10(nice_step(x_hi - x_lo, 4)) << "\n"
     << "set ytics " << g10(nice_step(y_hi - y_lo, 6)) << "\n"
     << "set multiplot\n";
  // The sheet's titles once, at fixed places on the page.
  // A label's position is the middle of its first line; further lines go below it.
  gp << "set label " << gp_dquote(sheet.title) << " at screen " << sx(0.5 * W) << ", screen "
     << sy(0.6 * ch + 0.5 * title_ch) << " center font '," << title_fs << "' noenhanced\n";
  for (std::size_t c = 0; c < cols; ++c)
    gp << "set label " << gp_dquote(sheet.column_titles[c]) << " at screen " << sx(col_x(c) + 0.5 * pw)
       << ", screen " << sy(title_block + 0.5 * ch) << " center noenhanced\n";
  for (std::size_t r = 0; r < rows; ++r)
    gp << "set label " << gp_dquote(sheet.row_titles[r]) << " at screen " << sx(left - 6.3 * ch)
       << ", screen " << sy(row_y(r) + 0.5 * ph) << " center rotate by 90 noenhanced\n";
  bool first = true, bar = false;
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < cols; ++c) {
      const std::size_t k = r * cols + c;
      const DamageRaster& p = sheet.pictures[k];
      const std::string cap = sheet.captions.empty() ? "" : sheet.captions[k];
      gp << "set lmargin at screen " << sx(col_x(c)) << "; set rmargin at screen " << sx(col_x(c) + pw)
         << "\nset tmargin at screen " << sy(row_y(r)) << "; set bmargin at screen " << sy(row_y(r) + ph) << "\n"
         << "set title " << gp_dquote(p.width == 0 ? cap + (cap.empty() ? "" : "\n") + "no frame" : cap)
         << " offset 0,-0.6 noenhanced\n"
         << (r + 1 == rows ? "set format x '%g'; set xlabel 'across the axis [mm]'\n" : "set format x ''; unset xlabel\n")
         << (c == 0 ? "set format y '%g'; set ylabel 'height [mm]'\n" : "set format y ''; unset ylabel\n");
      // One colour bar for the sheet, beside the first row.
      if (!bar && p.width > 0) {
        gp << "set colorbox user origin screen " << sx(left + grid + 0.8 * ch) << ", screen " << sy(row_y(0) + ph)
           << " size screen " << g10(0.9 * ch / W) << ", screen " << g10(ph / H) << "\n";
        bar = true;
      } else {
        gp << "unset colorbox\n";
      }
      if (p.width == 0) {
        // An empty place keeps its frame and title; the plot draws nothing in it.
        gp << "plot NaN notitle\n";
      } else {
        const double px = 1e3 * p.pixel;
        gp << "plot " << gp_quote(stem + ".raw") << " binary array=(" << p.width << "," << p.height << ") skip="
           << offset[k] << " format='%uchar' dx=" << g10(px) << " dy=" << g10(px) << " origin=("
           << g10(1e3 * p.left + 0.5 * px) << "," << g10(1e3 * p.bottom + 0.5 * px)
           << ") using ($1 > 254.5 ? NaN : $1 / 254.0) with image notitle\n";
      }
      if (first) {
        gp << "unset label\n";
        first = false;
      }
    }
  gp << "unset multiplot\n";
  draw(png_path, raw, gp.str(), look, ".raw");
}

}  // namespace pd
