// plot_damage_sheet (plot.hpp): a grid of damage pictures with shared axes and one colour bar.
#include "pd/plot.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "geom/error.hpp"
#include "plot_detail.hpp"

namespace pd {

namespace {

namespace fs = std::filesystem;

// The figures' shared helpers (plot_detail.hpp).
using namespace detail;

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
