#pragma once
/// @file plot_detail.hpp (private)
/// What every gnuplot figure of plot.hpp (plot*.cpp) shares: quoting, number format, the
/// preamble of the script, and the run of gnuplot that draws it.
#include <algorithm>
#include <cstddef>
#include <string>

#include "pd/plot.hpp"

namespace pd::detail {

/// A string as a gnuplot single-quoted literal (a quote is written twice).
std::string gp_quote(const std::string& s);

/// A string as a gnuplot double-quoted literal, in which "\n" breaks the line.
std::string gp_dquote(const std::string& s);

/// A number as "%.10g".
std::string g10(double v);

/// Terminal choice, fonts, grid and colours shared by every plot.
std::string preamble(const std::string& what, const std::string& stem, const PlotOptions& opt);

/// Writes <stem><data_ext> (the data) and <stem>.gp in the PNG's folder and runs gnuplot
/// there on a temporary output name, renamed to <stem>.png once gnuplot has succeeded.
void draw(const std::string& png_path, const std::string& data, const std::string& script,
          const PlotOptions& opt, const std::string& data_ext = ".dat");

/// Characters in the widest line of a text (UTF-8 continuation bytes not counted), to size
/// the room it needs: fonts in points render at about a pixel a point, an average glyph of
/// DejaVu Sans about 0.62 em wide (measured on a sheet title).
inline double widest_line(const std::string& t) {
  std::size_t most = 0, n = 0;
  for (char c : t) {
    if (c == '\n') n = 0;
    else if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) most = std::max(most, ++n);
  }
  return double(most);
}
inline constexpr double kGlyphEm = 0.62;

}  // namespace pd::detail
