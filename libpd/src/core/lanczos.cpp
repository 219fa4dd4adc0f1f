#include "pd/lanczos.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pd {

double tridiagonal_largest_eigenvalue(std::span<const double> alpha, std::span<const double> beta) {
  const std::size_t n = alpha.size();
  if (n == 0) return 0;
  auto off = [&](std::size_t k) { return k < beta.size() ? std::abs(beta[k]) : 0.0; };
  // Gershgorin: every eigenvalue lies in [lo, hi].
  double lo = alpha[0], hi = alpha[0];
  for (std::size_t k = 0; k < n; ++k) {
    const double r = (k > 0 ? off(k - 1) : 0.0) + (k + 1 < n ? off(k) : 0.0);
    lo = std::min(lo, alpha[k] - r);
    hi = std::max(hi, alpha[k] + r);
  }
  // Eigenvalues above x: the sign changes of the Sturm sequence of T − x I (LDLᵀ pivots).
  auto above = [&](double x) {
    std::size_t count = 0;
    double d = 1;
    for (std::size_t k = 0; k < n; ++k) {
      const double b = k > 0 ? off(k - 1) : 0.0;
      d = alpha[k] - x - (k > 0 ? b * b / d : 0.0);
      if (d == 0) d = -1e-300 * (std::abs(x) + 1);  // a zero pivot counts as below
      count += d < 0;
    }
    return n - count;
  };
  // The largest eigenvalue is the x where `above` drops from 1 to 0.
  for (int it = 0; it < 200 && hi - lo > 0; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (above(mid) >= 1 ? lo : hi) = mid;
  }
  return hi;
}

LanczosResult largest_eigenvalue(std::vector<double> start,
                                 const std::function<void(std::span<const double>, std::span<double>)>& apply,
                                 const std::function<double(std::span<const double>, std::span<const double>)>& dot,
                                 const LanczosOptions& opt) {
  const std::size_t n = start.size();
  const double norm = std::sqrt(dot(start, start));
  if (!(norm > 0)) throw std::invalid_argument("largest_eigenvalue: the start vector is zero");
  std::vector<double> q = std::move(start), q_prev(n, 0.0), w(n);
  for (double& x : q) x /= norm;
  std::vector<double> alpha, beta;
  LanczosResult out;
  double beta_prev = 0, last_check = 0;
  for (int it = 1; it <= opt.max_iterations; ++it) {
    apply(q, w);
    for (std::size_t k = 0; k < n; ++k) w[k] -= beta_prev * q_prev[k];
    const double a = dot(w, q);
    for (std::size_t k = 0; k < n; ++k) w[k] -= a * q[k];
    const double b = std::sqrt(std::max(0.0, dot(w, w)));
    alpha.push_back(a);
    out.iterations = it;
    // An invariant Krylov space (b ≈ 0 against the spectrum's scale): T holds λ_max of it exactly.
    const double scale = std::abs(a) + beta_prev;
    const bool invariant = !(b > 1e-13 * scale);
    if (invariant || it % opt.check_every == 0 || it == opt.max_iterations) {
      const double lambda = tridiagonal_largest_eigenvalue(alpha, beta);
      out.eigenvalue = lambda;
      if (invariant || (it >= opt.min_iterations && std::abs(lambda - last_check) <= opt.tolerance * std::abs(lambda))) {
        out.converged = true;
        break;
      }
      last_check = lambda;
    }
    beta.push_back(b);
    q_prev.swap(q);
    for (std::size_t k = 0; k < n; ++k) q[k] = w[k] / b;
    beta_prev = b;
  }
  return out;
}

}  // namespace pd
