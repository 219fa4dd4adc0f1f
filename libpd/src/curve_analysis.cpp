#include "pd/curve_analysis.hpp"

#include <cmath>
#include <cstdio>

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

}  // namespace

CurveAnalysis analyse_curve(const std::vector<double>& strain, const std::vector<double>& stress,
                            const CurveOptions& opt) {
  const std::string pre = prefix(opt);
  if (!(opt.window_low >= 0 && opt.window_low < opt.window_high && opt.window_high <= 1))
    throw geom::InputError(pre + "modulus window " + num(opt.window_low) + "–" +
                           num(opt.window_high) +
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
  std::vector<std::size_t> rows;
  for (std::size_t k = 0; k <= a.peak_index && stress[k] <= hi; ++k)
    if (stress[k] >= lo) rows.push_back(k);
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
  return a;
}

}  // namespace pd
