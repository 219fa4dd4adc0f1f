#include "pd/surface_correction.hpp"

// GCC 12 warns about the deliberately undefined operands inside its own AVX-512 headers,
// which Eigen pulls in; the warning is about the compiler's header, not this code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop
#include <cmath>
#include <numbers>

namespace pd {

namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

const double kSqrt2 = std::numbers::sqrt2;

// Mandel vector of n⊗n.
Vec6 mandel_nn(const double n[3]) {
  Vec6 v;
  v << n[0] * n[0], n[1] * n[1], n[2] * n[2], kSqrt2 * n[1] * n[2], kSqrt2 * n[0] * n[2],
      kSqrt2 * n[0] * n[1];
  return v;
}

Mat6 unpack(const double* p) {
  Mat6 m;
  int q = 0;
  for (int r = 0; r < 6; ++r)
    for (int c = r; c < 6; ++c) m(r, c) = m(c, r) = p[q++];
  return m;
}

}  // namespace

AffineLps affine_lps_setup(std::span<const double> x, const Bonds& bonds,
                           std::span<const double> weighted_volume, double kappa_max) {
  const std::size_t N = bonds.points();
  AffineLps out;
  out.p_inv.assign(21 * N, 0.0);
  out.lps_mode.assign(N, 1);
  out.stiffness_factor.assign(N, 1.0);
  Vec6 t;
  t << 1, 1, 1, 0, 0, 0;
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t i = 0; i < N; ++i) {
    const double m = weighted_volume[i];
    // No bonds here (m > 0 only for a subdomain's ghost, whose row is its owner's): plain LPS.
    if (!(m > 0) || bonds.intact_count[i] == 0) continue;
    Mat6 P = Mat6::Zero();
    for (std::uint64_t k = bonds.offset[i]; k < bonds.offset[i] + bonds.intact_count[i]; ++k) {
      const std::size_t j = bonds.neighbor[k];
      double n[3], len = 0;
      for (int a = 0; a < 3; ++a) {
        n[a] = x[3 * j + a] - x[3 * i + a];
        len += n[a] * n[a];
      }
      len = std::sqrt(len);
      for (double& v : n) v /= len;
      const Vec6 N6 = mandel_nn(n);
      const double xl = bonds.xi_len[k];
      P += (bonds.weight[k] * xl * xl) * (N6 * N6.transpose());
    }
    const Mat6 P_iso = (m / 15.0) * (t * t.transpose() + 2.0 * Mat6::Identity());
    Eigen::GeneralizedSelfAdjointEigenSolver<Mat6> es(P_iso, P, Eigen::EigenvaluesOnly);
    if (es.info() != Eigen::Success) continue;
    const double kappa = es.eigenvalues().maxCoeff();
    if (!(kappa > 0) || !(kappa <= kappa_max)) continue;
    const Mat6 P_inv = P.ldlt().solve(Mat6::Identity());
    int q = 0;
    for (int r = 0; r < 6; ++r)
      for (int c = r; c < 6; ++c) out.p_inv[21 * i + q++] = 0.5 * (P_inv(r, c) + P_inv(c, r));
    out.lps_mode[i] = 0;
    out.stiffness_factor[i] = std::max(1.0, kappa);
  }
  return out;
}

void affine_lps_point_state(const double* p_inv, const double* moment, double K, double G, double b,
                            double* strain, double* t) {
  const Mat6 Pi = unpack(p_inv);
  Vec6 M;
  M << moment[0], moment[1], moment[2], kSqrt2 * moment[3], kSqrt2 * moment[4], kSqrt2 * moment[5];
  const Vec6 eps = Pi * M;  // ε̂ (Mandel)
  // σ̂ = C ε̂ for isotropic C: (K − 2G/3) tr ε̂ I + 2G ε̂.
  const double tr = eps[0] + eps[1] + eps[2];
  Vec6 sigma = 2.0 * G * eps;
  for (int a = 0; a < 3; ++a) sigma[a] += (K - 2.0 * G / 3.0) * tr;
  const Vec6 T = Pi * sigma - b * eps;
  for (int a = 0; a < 3; ++a) {
    strain[a] = eps[a];
    t[a] = T[a];
  }
  // Mandel off-diagonals are √2 X_ab; the quadratic-form coefficients are 2 X_ab.
  for (int a = 3; a < 6; ++a) {
    strain[a] = kSqrt2 * eps[a];
    t[a] = kSqrt2 * T[a];
  }
}

double affine_lps_energy_density(const double* strain, double K, double G, double b, double residual_sum) {
  const double tr = strain[0] + strain[1] + strain[2];
  double dev2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double d = strain[a] - tr / 3.0;
    dev2 += d * d;
  }
  for (int a = 3; a < 6; ++a) dev2 += 0.5 * strain[a] * strain[a];  // 2 ε_ab² from (2ε_ab)²/2
  return 0.5 * K * tr * tr + G * dev2 + 0.5 * b * residual_sum;
}

}  // namespace pd
