#pragma once
/// @file curve_analysis.hpp
/// UCS and Young's modulus of one uniaxial stress–strain curve (DESIGN.md §3.6; the paper §3:
/// "σ_c is calculated based on the maximum stress the sample can tolerate and Ē is the linear
/// slope of the stress–strain curve at 50% of σ_c").
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace pd {

/// How the curve is read. Defaults are DESIGN.md §3.6.
struct CurveOptions {
  /// Lower edge of the modulus window as a fraction of σ_c: pre-peak points with
  /// σ ≥ window_low·σ_c take part in the fit (0.4, DESIGN §3.6).
  double window_low = 0.4;
  /// Upper edge of the modulus window as a fraction of σ_c (0.6, DESIGN §3.6).
  double window_high = 0.6;
  /// Window of the tangent modulus at the window's middle (0.5 σ_c, the paper's "slope at
  /// 50 % of σ_c"), as fractions of σ_c: a quadratic is fitted through the curve's first
  /// passage through [tangent_low·σ_c, tangent_high·σ_c] and differentiated where it crosses
  /// the middle (analyse_curve).
  double tangent_low = 0.4;
  double tangent_high = 0.6;
  /// The curve "reached a clear post-peak drop" when its last stress is at most this
  /// fraction of σ_c (0.9: a 10 % drop; pdsolve's --stop-after-peak 0.7 gives 0.7).
  double clear_drop = 0.9;
  /// Names the curve in error messages, e.g. "result.h5"; empty: no prefix.
  std::string source;
  /// Name of the strain array in error messages, e.g. "/history/strain".
  std::string strain_name = "strain";
  /// Name of the stress array in error messages, e.g. "/history/stress".
  std::string stress_name = "stress";
};

/// What analyse_curve finds.
struct CurveAnalysis {
  double ucs = 0;                ///< σ_c = max σ [Pa]
  std::size_t peak_index = 0;    ///< first row where σ = σ_c
  double strain_at_peak = 0;     ///< ε at peak_index [-]
  double youngs_modulus = 0;     ///< Ē, slope of the least-squares line through the window [Pa]
  double intercept = 0;          ///< that line's stress at ε = 0 [Pa]
  double r_squared = 0;          ///< coefficient of determination of the fit [-] (1 for a line)
  std::size_t fit_points = 0;    ///< number of rows in the window (≥ 2)
  std::size_t fit_first = 0;     ///< first row in the window
  std::size_t fit_last = 0;      ///< last row in the window (rows between may be outside it)
  /// Tangent modulus at ½(tangent_low + tangent_high)·σ_c (0.5 σ_c) [Pa]: the slope there of
  /// the least-squares quadratic through the tangent window's rows; NaN when the window holds
  /// fewer than 3 distinct strains.
  double tangent_modulus = std::numeric_limits<double>::quiet_NaN();
  double tangent_strain = std::numeric_limits<double>::quiet_NaN();  ///< ε where the quadratic is 0.5 σ_c [-]
  std::size_t tangent_points = 0;  ///< rows in the tangent window
  double window_low_stress = 0;  ///< window_low·σ_c [Pa]
  double window_high_stress = 0; ///< window_high·σ_c [Pa]
  double final_ratio = 0;        ///< σ(last row)/σ_c [-], the post-peak drop ratio
  bool post_peak_drop = false;   ///< final_ratio ≤ CurveOptions::clear_drop
};

/// Analyses one stress–strain curve, compression positive.
///
/// σ_c = max σ. Ē = slope of the least-squares line σ ≈ Ē ε + b through the rows of the
/// curve's first passage through [window_low·σ_c, window_high·σ_c]: the rows in it before the
/// first row above it (both edges included, with a relative slack of 1e−12 so that a point
/// meant to sit on an edge is not lost to rounding). A pre-peak drop back into the window is
/// on a damaged branch and does not count.
///
/// The tangent modulus at 0.5 σ_c (the paper's definition read literally): the rows of the
/// first passage through [tangent_low·σ_c, tangent_high·σ_c] (0.4–0.6 by default, selected as
/// for Ē) are fitted by least squares with σ ≈ c₀ + c₁ d + c₂ d², d = ε − ε̄; the strain ε₅₀
/// where the quadratic equals ½(tangent_low + tangent_high)·σ_c is found by Newton's method
/// from the curve's linearly interpolated first crossing, and the tangent is c₁ + 2 c₂ d₅₀.
/// A quadratic over the whole band rather than a line over a narrow one: every row of the
/// band smooths the dynamic curve's oscillation, and the slope is exact for a curve that is
/// quadratic over the band (for a straight line it equals Ē). Its difference from Ē measures
/// the curvature of the pre-peak curve there.
///
/// @param[in] strain  #R axial strain per output row [-] (platen approach / H₀)
/// @param[in] stress  #R axial stress per output row [Pa]
/// @param[in] opt     window, drop threshold and names for messages
/// @return the analysis
/// @throws geom::InputError (message names opt.source and the array) for: empty or mismatched
///   arrays; a NaN or infinite value ("row k of stress is NaN"); a peak σ_c ≤ 0; a curve
///   still rising at its last row (no peak: run pdsolve to a larger --max-strain); fewer than
///   2 rows (or a single strain) in the window (write more rows: pdsolve --output-every);
///   options outside 0 ≤ window_low < window_high ≤ 1, 0 < clear_drop ≤ 1.
CurveAnalysis analyse_curve(const std::vector<double>& strain, const std::vector<double>& stress,
                            const CurveOptions& opt = {});

}  // namespace pd
