#pragma once
/// @file triaxial_report.hpp
/// postproc's part for triaxial results (docs/postproc.md "Triaxial: the Mohr–Coulomb
/// envelope"): the peaks, the envelope fitted to them, their tables and plots.
#include <span>
#include <string>
#include <vector>

#include "pd/plot.hpp"

namespace pd {

/// The Mohr–Coulomb envelope σ₁ = σ_c' + k σ₃ with k = (1 + sin φ)/(1 − sin φ) and
/// σ_c' = 2 c cos φ/(1 − sin φ) (Jaeger, Cook & Zimmerman 2007, eq. 4.11).
struct MohrCoulombFit {
  std::size_t n = 0;         ///< peaks fitted
  double k = 0;              ///< slope dσ₁/dσ₃ [-]
  double sigma_c = 0;        ///< intercept σ_c' [Pa]
  double friction_angle = 0; ///< φ = asin((k − 1)/(k + 1)) [rad]
  double cohesion = 0;       ///< c = σ_c' (1 − sin φ)/(2 cos φ) [Pa]
  double rms_residual = 0;   ///< root mean square of σ₁ − (σ_c' + k σ₃) [Pa]
};

/// Least squares of σ₁ = σ_c' + k σ₃ over the peaks, then φ and c from k and σ_c'.
/// @param[in] sigma3  #P confining pressures [Pa]
/// @param[in] sigma1  #P peak axial stresses [Pa]
/// @throws geom::InputError for sizes that differ, fewer than two distinct σ₃, or k ≤ 1
///         (no friction angle: the strength does not rise with the pressure)
MohrCoulombFit fit_mohr_coulomb(std::span<const double> sigma3, std::span<const double> sigma1);

/// One triaxial result's peak: the /history row of the highest σ₁.
struct TriaxialPeak {
  std::string name;            ///< the result's name in the report
  std::string group;           ///< what it is fitted with: "scheme, cement fraction"
  double confining_pressure = 0;  ///< σ₃ at the peak [Pa]
  double peak_stress = 0;         ///< σ₁ [Pa]
  double strain_at_peak = 0;      ///< [-]
};

/// Writes `triaxial.csv` (a row per peak) and `mohr_coulomb.csv` (a row per group with two or
/// more distinct σ₃: n, σ_c', k, φ [deg], c), and with `plots` `q_strain.png` (q against the
/// axial strain, one curve per result) and `mohr_coulomb.png` (the peaks as markers and the
/// fitted lines in the σ₃–σ₁ plane); appends the files to `files`.
/// @param[in] peaks     #T peaks
/// @param[in] curves    #T q–ε curves (CurveSeries::stress holds q)
/// @param[in] dir       the report folder
/// @param[in] plots     draw the PNGs
/// @param[in] opt       their look
/// @param[in,out] files the report's files
/// @throws geom::InputError as fit_mohr_coulomb (a group whose strength falls with p is
///         written without a fit and named in `warnings`, not thrown) or for I/O failures
void write_triaxial_report(const std::vector<TriaxialPeak>& peaks, const std::vector<CurveSeries>& curves,
                           const std::string& dir, bool plots, const PlotOptions& opt, std::vector<std::string>& files,
                           std::vector<std::string>& warnings);

}  // namespace pd
