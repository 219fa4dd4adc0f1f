#pragma once
/// @file plot.hpp
/// PNG plots of `postproc` (DESIGN.md §6) drawn by gnuplot: stress–strain curves, UCS and
/// Young's modulus versus cement fraction. Each plot writes `<stem>.dat` (the data) and
/// `<stem>.gp` (the script) next to `<stem>.png`, so that a user can restyle the figure and
/// rerun `gnuplot <stem>.gp` in that folder. The script picks the pngcairo terminal when its
/// gnuplot has it and falls back to png (libgd).
#include <string>
#include <vector>

#include "pd/report.hpp"
#include "pd/report_csv.hpp"

namespace pd {

/// How the figures look and which gnuplot draws them.
struct PlotOptions {
  int width = 1200;                  ///< image width [px]
  int height = 900;                  ///< image height [px]
  std::string font = "DejaVu Sans";  ///< font family (Debian: fonts-dejavu-core)
  int font_size = 20;                ///< base font size [pt]
  /// "auto" (pngcairo if the gnuplot that runs the script has it, else png), "pngcairo" or
  /// "png".
  std::string terminal = "auto";
  /// The gnuplot executable: a name looked up in PATH, or a path.
  std::string gnuplot = "gnuplot";
};

/// One stress–strain curve to draw.
struct CurveSeries {
  /// Legend entry, e.g. "bonds, φ = 15 %". Curves with the same label share a colour and one
  /// legend entry (the samples of one sweep point).
  std::string label;
  std::vector<double> strain;  ///< #R axial strain [-] (drawn in %)
  std::vector<double> stress;  ///< #R axial stress [Pa] (drawn in MPa)
};

/// Which quantity plot_vs_cement draws.
enum class CementPlot { ucs, youngs_modulus };

/// True when `gnuplot` (a name in PATH, or a path) is an executable file.
bool gnuplot_available(const std::string& gnuplot = "gnuplot");

/// All stress–strain curves in one plot: strain [%] against stress [MPa], one line per
/// result, coloured and labelled by CurveSeries::label.
/// @param[in] png_path  output image, e.g. "report/stress_strain.png" (its folder must exist)
/// @param[in] curves    #C curves, each with strain.size() == stress.size() ≥ 1
/// @param[in] opt       look and gnuplot executable
/// @throws geom::InputError for no curves, mismatched or non-finite arrays, "gnuplot not
///   found: install gnuplot-nox", or gnuplot failing (its messages are in the error)
void plot_stress_strain(const std::string& png_path, const std::vector<CurveSeries>& curves,
                        const PlotOptions& opt = {});

/// UCS (MPa) or Young's modulus (GPa) against cement volume fraction (%): per scheme the
/// mean ± sample std of the rows of each cement fraction (error bars; none for a group of
/// one), joined by lines, plus the measured points (black squares with their std) if given;
/// the legend below the axes, with each scheme's n. The axes fit the CGM points (x just
/// past them, y from 0): pure materials (scheme "none" rows, measured points at fraction 0 or
/// 1), an order of magnitude stronger, are listed with their values in a note above the axes
/// instead, unless there is nothing else to draw. Rows are grouped by scheme and
/// cement_fraction whatever `--group-by` says; rows whose value is NaN are left out.
/// @param[in] png_path  output image, e.g. "report/ucs_vs_cement.png"
/// @param[in] rows      #R analysed results
/// @param[in] quantity  CementPlot::ucs or CementPlot::youngs_modulus
/// @param[in] measured  #P measured points (may be empty); points without this quantity are
///   skipped
/// @param[in] opt       look and gnuplot executable
/// @throws geom::InputError when there is nothing to draw, or as plot_stress_strain
void plot_vs_cement(const std::string& png_path, const std::vector<ResultRow>& rows,
                    CementPlot quantity, const std::vector<MeasuredPoint>& measured = {},
                    const PlotOptions& opt = {});

}  // namespace pd
