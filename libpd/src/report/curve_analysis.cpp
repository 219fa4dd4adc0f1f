#include "pd/curve_analysis.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "geom/error.hpp"
#include "format_number.hpp"

namespace pd {
namespace {

std::string prefix(const CurveOptions& opt) { return opt.source.empty() ? "" : opt.source + ": "; }

using detail::num;

void check_finite(const std::vector<double>& a, const std::string& name, const CurveOptions& opt) {
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::isnan(a[k]))
      throw geom::InputError(prefix(opt) + "row " + std::to_string(k) + " of " + name +
                             " is NaN; the solver diverged or the file is damaged — rerun pdsolve");
    if (std::isinf(a[k]))
      throw geom::InputError(prefix(opt) + "row " + std::to_string(k) + " of " + name +
                             " is infinite; the solver diverged — rerun pdsolve with a smaller "
                             "time step or strain rate");
  }
}

/// Rows of the curve's first passage through [lo, hi] up to the peak: those in it before the
/// first row above it (DESIGN §3.6).
std::vector<std::size_t> first_passage(const std::vector<double>& stress, std::size_t peak, double lo, double hi) {
  std::vector<std::size_t> rows;
  for (std::size_t k = 0; k <= peak && stress[k] <= hi; ++k)
    if (stress[k] >= lo) rows.push_back(k);
  return rows;
}

/// The tangent at σ = target of the least-squares quadratic through `rows` (analyse_curve).
/// Sets a.tangent_modulus and a.tangent_strain; leaves them NaN when fewer than 3 distinct
/// strains make the fit singular or the quadratic does not rise through the target.
void quadratic_tangent(const std::vector<double>& strain, const std::vector<double>& stress,
                       const std::vector<std::size_t>& rows, double target, CurveAnalysis& a) {
  a.tangent_points = rows.size();
  if (rows.size() < 3) return;
  double xm = 0;
  for (std::size_t k : rows) xm += strain[k];
  xm /= double(rows.size());
  // Normal equations in the centred d = ε − ε̄ (the digits of strains far from 0 are kept).
  double s0 = double(rows.size()), s1 = 0, s2 = 0, s3 = 0, s4 = 0, t0 = 0, t1 = 0, t2 = 0;
  for (std::size_t k : rows) {
    const double d = strain[k] - xm, d2 = d * d, y = stress[k];
    s1 += d, s2 += d2, s3 += d2 * d, s4 += d2 * d2;
    t0 += y, t1 += d * y, t2 += d2 * y;
  }
  // [s0 s1 s2; s1 s2 s3; s2 s3 s4] c = t by Cramer's rule.
  auto det3 = [](double a11, double a12, double a13, double a21, double a22, double a23, double a31, double a32,
                 double a33) {
    return a11 * (a22 * a33 - a23 * a32) - a12 * (a21 * a33 - a23 * a31) + a13 * (a21 * a32 - a22 * a31);
  };
  const double D = det3(s0, s1, s2, s1, s2, s3, s2, s3, s4);
  // Singular when fewer than 3 distinct strains: D is then 0 up to rounding of s2³.
  if (!(std::abs(D) > 1e-12 * s0 * s2 * s4) || !std::isfinite(D)) return;
  const double c0 = det3(t0, s1, s2, t1, s2, s3, t2, s3, s4) / D;
  const double c1 = det3(s0, t0, s2, s1, t1, s3, s2, t2, s4) / D;
  const double c2 = det3(s0, s1, t0, s1, s2, t1, s2, s3, t2) / D;
  // Start at the curve's first crossing of the target, linearly interpolated between rows.
  double e = strain[rows.front()];
  for (std::size_t k = 1; k <= rows.back(); ++k)
    if (stress[k - 1] < target && stress[k] >= target) {
      const double w = (target - stress[k - 1]) / (stress[k] - stress[k - 1]);
      e = strain[k - 1] + w * (strain[k] - strain[k - 1]);
      break;
    }
  double d = e - xm;
  for (int it = 0; it < 20; ++it) {
    const double slope = c1 + 2 * c2 * d;
    if (!(slope > 0)) return;  // the fitted curve does not rise there: no tangent
    const double step = (c0 + c1 * d + c2 * d * d - target) / slope;
    d -= step;
    if (std::abs(step) <= 1e-14 * (std::abs(d) + std::abs(xm))) break;
  }
  const double slope = c1 + 2 * c2 * d;
  if (!(slope > 0) || !std::isfinite(slope)) return;
  a.tangent_modulus = slope;
  a.tangent_strain = xm + d;
}

}  // namespace

CurveAnalysis analyse_curve(const std::vector<double>& strain, const std::vector<double>& stress,
                            const CurveOptions& opt) {
  const std::string pre = prefix(opt);
  if (!(opt.window_low >= 0 && opt.window_low < opt.window_high && opt.window_high <= 1))
    throw geom::InputError(pre + "modulus window " + num(opt.window_low) + "–" +
                           num(opt.window_high) +
                           " σ_c is not a range inside [0, 1]; use e.g. 0.4–0.6");
  if (!(opt.tangent_low >= 0 && opt.tangent_low < opt.tangent_high && opt.tangent_high <= 1))
    throw geom::InputError(pre + "tangent window " + num(opt.tangent_low) + "–" + num(opt.tangent_high) +
                           " σ_c is not a range inside [0, 1]; use e.g. 0.4–0.6");
  if (!(opt.clear_drop > 0 && opt.clear_drop <= 1))
    throw geom::InputError(pre + "clear-drop ratio " + num(opt.clear_drop) +
                           " is outside (0, 1]; use e.g. 0.9");
  if (stress.empty() || strain.empty())
    throw geom::InputError(pre + "the stress–strain curve is empty (" + opt.strain_name + ": " +
                           std::to_string(strain.size()) + " rows, " + opt.stress_name + ": " +
                           std::to_string(stress.size()) +
                           " rows); run pdsolve with output rows (--output-every)");
  if (strain.size() != stress.size())
    throw geom::InputError(pre + opt.strain_name + " has " + std::to_string(strain.size()) +
                           " rows but " + opt.stress_name + " has " +
                           std::to_string(stress.size()) + "; the file is damaged — rerun pdsolve");
  check_finite(strain, opt.strain_name, opt);
  check_finite(stress, opt.stress_name, opt);

  const std::size_t R = stress.size();
  CurveAnalysis a;
  // UCS: σ_c = max σ (DESIGN §3.6); the first row that attains it.
  for (std::size_t k = 1; k < R; ++k)
    if (stress[k] > stress[a.peak_index]) a.peak_index = k;
  a.ucs = stress[a.peak_index];
  a.strain_at_peak = strain[a.peak_index];
  if (!(a.ucs > 0))
    throw geom::InputError(pre + "the peak of " + opt.stress_name + " is " + num(a.ucs) +
                           " Pa (≤ 0): stress must be compression-positive and the sample "
                           "loaded; check the platen motion");
  if (a.peak_index == R - 1)
    throw geom::InputError(pre + "no peak: the stress still rises at the last row (row " +
                           std::to_string(R - 1) + ", " + num(a.ucs) + " Pa at strain " +
                           num(a.strain_at_peak) +
                           "); run pdsolve to a larger --max-strain");
  a.final_ratio = stress[R - 1] / a.ucs;
  a.post_peak_drop = a.final_ratio <= opt.clear_drop;

  // Young's modulus: least-squares line through the rows of the curve's first passage through
  // window_low·σ_c ≤ σ ≤ window_high·σ_c (DESIGN §3.6, the paper's "slope at 50 % of σ_c").
  // Rows after the curve first rose above the window are left out: a pre-peak load drop that
  // falls back into it is on a damaged branch (a slow-rate CGM sample dropped from 1.01 to
  // 1.0 MPa at 0.03 % strain, and its later rows halved the slope: 1.82 instead of 3.50 GPa).
  // The slack keeps a point meant to lie on an edge (e.g. 0.4·σ_c computed another way).
  a.window_low_stress = opt.window_low * a.ucs;
  a.window_high_stress = opt.window_high * a.ucs;
  const double slack = 1e-12 * a.ucs;
  const double lo = a.window_low_stress - slack, hi = a.window_high_stress + slack;
  const std::vector<std::size_t> rows = first_passage(stress, a.peak_index, lo, hi);
  const std::string window = num(opt.window_low) + "–" + num(opt.window_high) + " σ_c (" +
                             num(a.window_low_stress) + "–" + num(a.window_high_stress) + " Pa)";
  if (rows.size() < 2)
    throw geom::InputError(pre + std::to_string(rows.size()) +
                           " row(s) of the curve lie in the modulus window " + window +
                           " before the peak; Young's modulus needs at least 2 — write more "
                           "output rows (pdsolve --output-every with a smaller N)");
  a.fit_points = rows.size();
  a.fit_first = rows.front();
  a.fit_last = rows.back();

  // Centred sums (two passes): the slope of data far from the origin keeps its digits.
  double xm = 0, ym = 0;
  for (std::size_t k : rows) {
    xm += strain[k];
    ym += stress[k];
  }
  xm /= double(rows.size());
  ym /= double(rows.size());
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t k : rows) {
    const double dx = strain[k] - xm, dy = stress[k] - ym;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  if (!(sxx > 0))
    throw geom::InputError(pre + "all " + std::to_string(rows.size()) +
                           " rows in the modulus window " + window + " have the same strain " +
                           num(xm) + "; the slope is undefined — write more output rows "
                           "(pdsolve --output-every with a smaller N)");
  a.youngs_modulus = sxy / sxx;
  a.intercept = ym - a.youngs_modulus * xm;
  // R² = 1 − SS_res/SS_tot = Sxy²/(Sxx·Syy) for a least-squares line; a flat window (all
  // stresses equal, Syy = 0) is fitted exactly.
  a.r_squared = syy > 0 ? (sxy * sxy) / (sxx * syy) : 1.0;

  // The tangent at 0.5 σ_c (its window's middle): see the header.
  const std::vector<std::size_t> tangent_rows =
      first_passage(stress, a.peak_index, opt.tangent_low * a.ucs - slack, opt.tangent_high * a.ucs + slack);
  quadratic_tangent(strain, stress, tangent_rows, 0.5 * (opt.tangent_low + opt.tangent_high) * a.ucs, a);
  return a;
}

}  // namespace pd
