#pragma once
/// @file plot.hpp
/// PNG plots of `postproc` (DESIGN.md §6) drawn by gnuplot: stress–strain curves, UCS and
/// Young's modulus versus cement fraction, sheets of damage pictures. Each plot writes
/// `<stem>.dat` (the data; `<stem>.raw`, bytes, for the damage sheets) and `<stem>.gp` (the
/// script) next to `<stem>.png`, so that a user can restyle the figure and rerun
/// `gnuplot <stem>.gp` in that folder. The script picks the pngcairo terminal when its
/// gnuplot has it and falls back to png (libgd).
#include <string>
#include <vector>

#include "pd/damage_raster.hpp"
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

/// How plot_curves draws a series.
enum class CurveStyle {
  lines,  ///< a line through the points in their order (a curve)
  points  ///< a marker at each point, no line (scattered values, e.g. peaks at repeated σ₃)
};

/// One stress–strain curve to draw.
struct CurveSeries {
  /// Legend entry, e.g. "bonds, φ = 15 %". Curves with the same label share a colour and one
  /// legend entry (the samples of one sweep point).
  std::string label;
  std::vector<double> strain;  ///< #R axial strain [-] (drawn in %)
  std::vector<double> stress;  ///< #R axial stress [Pa] (drawn in MPa)
  /// Curves of one family share a colour and differ in their dash pattern, each label its own
  /// legend entry (e.g. family "φ = 15 %", labels "φ = 15 %, seed 1", "…, seed 2"); empty:
  /// the label is the family.
  std::string family;
  /// Lines (the default, every curve plot) or markers only: the Mohr–Coulomb plot's peaks,
  /// where several packings at each σ₃ would make a line zig-zag. Markers of one family share
  /// its colour and differ in their shape, as lines differ in their dash pattern.
  CurveStyle style = CurveStyle::lines;
};

/// Which quantity plot_vs_cement draws.
enum class CementPlot { ucs, youngs_modulus };

/// True when `gnuplot` (a name in PATH, or a path) is an executable file.
bool gnuplot_available(const std::string& gnuplot = "gnuplot");

/// The paper's name of a cementation scheme (§4.3) for titles and legends: "bonds" →
/// "scheme 1: bonds", "clogs" → "scheme 2: bonds + clogs", "clogs-defects" → "scheme 3:
/// bonds + clogs + defects", "none" → "pure materials (scheme none)"; another name as it is.
std::string scheme_label(const std::string& scheme);

/// Stress–strain curves in one plot: strain [%] against stress [MPa], one line per result,
/// coloured by CurveSeries::family (or label) and labelled by CurveSeries::label, the legend
/// below the axes.
/// @param[in] png_path  output image, e.g. "report/stress_strain.png" (its folder must exist)
/// @param[in] curves    #C curves, each with strain.size() == stress.size() ≥ 1
/// @param[in] opt       look and gnuplot executable
/// @param[in] title     drawn above the axes ("" = none), e.g. "scheme 1: bonds"
/// @throws geom::InputError for no curves, mismatched or non-finite arrays, "gnuplot not
///   found: install gnuplot-nox", or gnuplot failing (its messages are in the error)
void plot_stress_strain(const std::string& png_path, const std::vector<CurveSeries>& curves,
                        const PlotOptions& opt = {}, const std::string& title = "");

/// What a curve plot shows: its name, the axes' labels and the scale of each column.
struct CurveAxes {
  const char* name;     ///< "stress–strain curves"
  const char* heading;  ///< the plot's name in the preamble
  const char* columns;  ///< the .dat's column names
  const char* xlabel;
  const char* ylabel;
  double x_scale, y_scale;  ///< drawn = value × scale
};

/// Curves in one plot, as plot_stress_strain with the quantities and labels of `axes`
/// (CurveSeries::strain on x, CurveSeries::stress on y, each times its scale), each drawn as
/// its CurveSeries::style says.
/// @throws geom::InputError as plot_stress_strain
void plot_curves(const std::string& png_path, const std::vector<CurveSeries>& curves, const PlotOptions& opt,
                 const std::string& title, const CurveAxes& axes);

/// Load–displacement curves (a Brazilian disc's, ASTM D3967 §9): as plot_stress_strain, with
/// CurveSeries::strain the platens' approach [m] (drawn in mm) and CurveSeries::stress the
/// load P [N] (drawn in kN).
/// @throws geom::InputError as plot_stress_strain
void plot_load_displacement(const std::string& png_path, const std::vector<CurveSeries>& curves,
                            const PlotOptions& opt = {}, const std::string& title = "");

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

/// A sheet of damage pictures (render_damage) in a grid: the paper's Fig. 20, one sheet
/// per scheme, a column per sample, a row per view.
struct DamageSheet {
  std::string title;                       ///< above the grid
  std::vector<std::string> column_titles;  ///< #C, e.g. "φ = 15 %\nseed 1"
  std::vector<std::string> row_titles;     ///< #R, e.g. "peak\nseen through"
  /// #R×#C row-major; pictures of one sheet share the axes' ranges (the largest extent is
  /// used); one of width 0 leaves its place empty, captioned "no frame".
  std::vector<DamageRaster> pictures;
  std::vector<std::string> captions;       ///< #R×#C above each picture (e.g. its ε, σ), or empty
};

/// Draws a damage sheet: each picture coloured by φ from grey (0) through yellow and red to
/// dark red (1), no point white, lateral coordinate and height in mm (the outer panels carry
/// the tics), one colour bar beside the grid. The pictures are written, one byte a pixel
/// (round(254 φ); 255 no point), to `<stem>.raw`, which the script reads.
/// @param[in] png_path  output image, e.g. "report/damage_bonds.png"
/// @param[in] sheet     the grid
/// @param[in] opt       look (its font size is scaled to the panels) and gnuplot executable
/// @throws geom::InputError for a grid whose sizes disagree, no picture at all, or as
///   plot_stress_strain
void plot_damage_sheet(const std::string& png_path, const DamageSheet& sheet, const PlotOptions& opt = {});

}  // namespace pd
