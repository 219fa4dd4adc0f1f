#include "geom/rockgen_fit.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "geom/error.hpp"
#include "geom/spherical_harmonics_mesh.hpp"
#include "geom/spherical_harmonics_transform.hpp"

namespace geom {

namespace {

struct Moments {
  double mean = 0, std = 0;
};
Moments moments(const std::vector<double>& x) {
  Moments m;
  for (double v : x) m.mean += v;
  m.mean /= static_cast<double>(x.size());
  for (double v : x) m.std += (v - m.mean) * (v - m.mean);
  m.std = std::sqrt(m.std / static_cast<double>(x.size() - 1));
  return m;
}
double covariance(const std::vector<double>& x, const std::vector<double>& y) {
  const double mx = moments(x).mean, my = moments(y).mean;
  double s = 0;
  for (std::size_t i = 0; i < x.size(); ++i) s += (x[i] - mx) * (y[i] - my);
  return s / static_cast<double>(x.size() - 1);
}
std::array<double, 2> range_of(const std::vector<RockFitSample>& s, double ShapeMeasures::*field) {
  double lo = 1e300, hi = -1e300;
  for (const auto& p : s) {
    lo = std::min(lo, p.measures.*field);
    hi = std::max(hi, p.measures.*field);
  }
  return {std::floor(lo * 1000) / 1000, std::ceil(hi * 1000) / 1000};
}

// The least-squares line ln D_n = c0 + c1 x_n, x_n = ln n over n = n0..N (c0 = ln A, c1 = −β).
// With the design matrix X = [1, x]: (XᵀX)⁻¹ = [[Σx², −Σx], [−Σx, K]] / (K Σx² − (Σx)²).
struct PowerLawDesign {
  int n0 = 4;             // first degree of the power law
  int K = 0;              // number of degrees in the fit, N − n0 + 1
  std::vector<double> x;  // #K, ln n
  double inv00 = 0, inv01 = 0, inv11 = 0;  // (XᵀX)⁻¹
};

PowerLawDesign power_law_design(int N) {
  PowerLawDesign d;
  const int n0 = d.n0;
  const int K = N - n0 + 1;
  if (K < 3)
    throw InputError("fit_rock_shape_model: max_degree " + std::to_string(N) +
                     " leaves fewer than 3 degrees for the power law over 4..N; use N >= 6");
  d.K = K;
  std::vector<double>& x = d.x;
  x.resize(K);
  double sx = 0, sxx = 0;
  for (int i = 0; i < K; ++i) {
    x[i] = std::log(static_cast<double>(n0 + i));
    sx += x[i];
    sxx += x[i] * x[i];
  }
  const double det = K * sxx - sx * sx;
  d.inv00 = sxx / det, d.inv01 = -sx / det, d.inv11 = K / det;
  return d;
}

// What the fit measures on one particle: the shape of its level-`level` mesh, the power
// spectrum of its perturbation about the equivalent ellipsoid, and that spectrum's line.
RockFitSample fit_particle(const ShCoefficients& c, const RockFitOptions& opt, const PowerLawDesign& d) {
  const int N = opt.max_degree;
  const int n0 = d.n0, K = d.K;
  const std::vector<double>& x = d.x;
  const double inv00 = d.inv00, inv01 = d.inv01, inv11 = d.inv11;
  const double pi = std::numbers::pi;
  RockFitSample s;
  const double a00 = c.at(0, 0).real();
  const double R0 = a00 / std::sqrt(4 * pi);
  const Mesh mesh = sh_mesh(c, opt.level);
  s.measures = shape_measures(mesh);
  double rmin = 1e300;
  for (std::size_t i = 0; i < mesh.num_vertices(); ++i)
    rmin = std::min(rmin, std::hypot(mesh.V[3 * i], mesh.V[3 * i + 1], mesh.V[3 * i + 2]));
  s.r_min_fraction = rmin / R0;
  s.log_ba = std::log(s.measures.b_over_a);
  s.log_cb = std::log(s.measures.c_over_b);

  // The equivalent ellipsoid in the particle's frame: semi-axes (a, b, c) ∝ ellipsoid_axes
  // along principal_axes, about the SH origin; its expansion scaled to the same a_00.
  const auto& ax = s.measures.principal_axes;
  const auto& al = s.measures.ellipsoid_axes;
  const auto r_e = [&](const double* u) {
    double q = 0;
    for (int k = 0; k < 3; ++k) {
      const double t = (ax[k][0] * u[0] + ax[k][1] * u[1] + ax[k][2] * u[2]) / al[k];
      q += t * t;
    }
    return 1.0 / std::sqrt(q);
  };
  // Relative perturbation δ(u) = r(u) / (k r_e(u)) − 1, k = mean of r / r_e (so δ_00 = 0).
  // Order 2(N+1) integrates the degrees ≤ N of the smooth ratio with aliasing only from
  // degrees ≥ 3N+3 (the particle's series stops at 30 and 1/r_e decays geometrically).
  const ShCoefficients q = sh_transform([&](const double* u) { return sh_radius_dir(c, u) / r_e(u); }, N);
  const double k = q.at(0, 0).real() / std::sqrt(4 * pi);
  s.log_power.assign(N + 1, 0.0);
  for (int n = 1; n <= N; ++n) {
    double p = 0;
    for (int m = 0; m <= n; ++m) p += (m == 0 ? 1.0 : 2.0) * std::norm(q.at(n, m) / k);
    s.log_power[n] = std::log(p / (4 * pi));
  }
  double sy = 0, sxy = 0;
  for (int i = 0; i < K; ++i) {
    sy += s.log_power[n0 + i];
    sxy += x[i] * s.log_power[n0 + i];
  }
  const double c0 = inv00 * sy + inv01 * sxy, c1 = inv01 * sy + inv11 * sxy;
  s.log_a = c0;
  s.beta = -c1;
  double rss = 0;
  for (int i = 0; i < K; ++i) {
    const double r = s.log_power[n0 + i] - c0 - c1 * x[i];
    rss += r * r;
  }
  s.residual_var = rss / (K - 2);
  return s;
}

// The model from the per-particle values: sample means, spreads and correlations, and the
// acceptance ranges.
RockShapeModel model_of(const std::vector<RockFitSample>& samples, const PowerLawDesign& d, int N) {
  const double inv00 = d.inv00, inv01 = d.inv01, inv11 = d.inv11;
  const auto column = [&](double RockFitSample::*field) {
    std::vector<double> v;
    for (const auto& s : samples) v.push_back(s.*field);
    return v;
  };
  RockShapeModel m;
  m.max_degree = N;
  const auto lba = column(&RockFitSample::log_ba), lcb = column(&RockFitSample::log_cb);
  m.log_ba_mean = moments(lba).mean;
  m.log_ba_std = moments(lba).std;
  m.log_cb_mean = moments(lcb).mean;
  m.log_cb_std = moments(lcb).std;
  m.ba_cb_corr = covariance(lba, lcb) / (m.log_ba_std * m.log_cb_std);
  for (int n = 1; n <= 3; ++n) {
    std::vector<double> v;
    for (const auto& s : samples) v.push_back(s.log_power[n]);
    m.low_log_mean[n - 1] = moments(v).mean;
    m.low_log_std[n - 1] = moments(v).std;
  }

  // (ln A, β): population covariance = observed − estimation noise σ² (XᵀX)⁻¹ (β = −c1, so the
  // cross term changes sign), each variance kept ≥ 0.
  const auto la = column(&RockFitSample::log_a), be = column(&RockFitSample::beta);
  const double sigma2 = moments(column(&RockFitSample::residual_var)).mean;
  m.tail_residual_std = std::sqrt(sigma2);
  const double var_a = std::max(0.0, covariance(la, la) - sigma2 * inv00);
  const double var_b = std::max(0.0, covariance(be, be) - sigma2 * inv11);
  const double cov_ab = covariance(la, be) + sigma2 * inv01;
  m.log_a_mean = moments(la).mean;
  m.beta_mean = moments(be).mean;
  m.log_a_std = std::sqrt(var_a);
  m.beta_std = std::sqrt(var_b);
  m.a_beta_corr = var_a > 0 && var_b > 0 ? std::clamp(cov_ab / std::sqrt(var_a * var_b), -1.0, 1.0) : 0.0;

  double rmin = 1e300;
  for (const auto& s : samples) rmin = std::min(rmin, s.r_min_fraction);
  m.r_min_fraction = std::floor(rmin * 100) / 100;
  m.l_over_t = range_of(samples, &ShapeMeasures::l_over_t);
  m.w_over_t = range_of(samples, &ShapeMeasures::w_over_t);
  m.w_over_l = range_of(samples, &ShapeMeasures::w_over_l);
  m.t_over_w = range_of(samples, &ShapeMeasures::t_over_w);
  m.b_over_a = range_of(samples, &ShapeMeasures::b_over_a);
  m.c_over_b = range_of(samples, &ShapeMeasures::c_over_b);
  return m;
}

}  // namespace

RockFit fit_rock_shape_model(const std::vector<ShCoefficients>& particles, const RockFitOptions& opt) {
  if (particles.size() < 3)
    throw InputError("fit_rock_shape_model: " + std::to_string(particles.size()) +
                     " particles; at least 3 are needed for means, spreads and correlations");
  const int N = opt.max_degree;
  const PowerLawDesign design = power_law_design(N);
  RockFit fit;
  for (const ShCoefficients& c : particles) fit.samples.push_back(fit_particle(c, opt, design));
  fit.model = model_of(fit.samples, design, N);
  return fit;
}

}  // namespace geom
