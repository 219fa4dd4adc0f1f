// The gnuplot figures' shared script and run (plot_detail.hpp), and the curve plots.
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
#include "plot_detail.hpp"
#include "report_detail.hpp"

namespace pd {

namespace fs = std::filesystem;

namespace detail {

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

namespace {

/// Colour-blind-safe palette (Okabe & Ito 2008), one per linetype 1..8, cycled beyond.
const char* const kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                "#E69F00", "#56B4E9", "#F0E442", "#000000"};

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

}  // namespace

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

void draw(const std::string& png_path, const std::string& data, const std::string& script,
          const PlotOptions& opt, const std::string& data_ext) {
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

}  // namespace detail

namespace {

// The figures' shared helpers (plot_detail.hpp).
using namespace detail;

/// Marker shapes of a family's point series in turn (its lines' dash patterns' counterpart).
constexpr int kFilledPoints[] = {7, 5, 9, 11, 13};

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
    const int variant = dash[curves[i].label] + (lt - 1) / 8;
    gp << "  " << (i ? "''" : dat_name) << " index " << i << " using 1:2 ";
    if (curves[i].style == CurveStyle::points)
      // Filled circle, square, triangle, inverted triangle, diamond (gnuplot's 7, 5, 9, 11, 13).
      gp << "with points linetype " << lt << " pointtype " << kFilledPoints[variant % 5] << ' ';
    else
      gp << "with lines linetype " << lt << " dashtype " << 1 + variant % 5 << ' ';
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

}  // namespace pd
