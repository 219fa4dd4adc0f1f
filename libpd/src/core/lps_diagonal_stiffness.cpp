#include "pd/lps_diagonal_stiffness.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "parallel.hpp"

namespace pd {

std::vector<double> lps_diagonal_stiffness(std::span<const double> x, std::span<const double> volume,
                                           std::span<const double> weighted_volume,
                                           std::span<const double> bulk_modulus,
                                           std::span<const double> shear_modulus, const Bonds& bonds) {
  const std::size_t N = bonds.points();
  std::vector<double> lambda(N, 0.0);
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i) {
    const double m = weighted_volume[i];
    if (!(m > 0) || bonds.intact_count[i] == 0) continue;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    Eigen::Matrix3d B = Eigen::Matrix3d::Zero();  // b_i S + the neighbours' terms
    const double b = 15.0 * shear_modulus[i] / m;
    for (std::uint64_t k = bonds.offset[i]; k < bonds.offset[i] + bonds.intact_count[i]; ++k) {
      const std::size_t j = bonds.neighbor[k];
      Eigen::Vector3d M(x[3 * j] - x[3 * i], x[3 * j + 1] - x[3 * i + 1], x[3 * j + 2] - x[3 * i + 2]);
      const double len = M.norm();
      M /= len;
      const double w = bonds.weight[k], w_ji = w * volume[i] / volume[j], mj = weighted_volume[j];
      g += (w * len) * M;
      double c = b;
      if (mj > 0) {
        const double a = w_ji * len * len / mj;
        c += 9.0 * bulk_modulus[j] * a / mj + 15.0 * shear_modulus[j] / mj * (1.0 - a);
      }
      B += (w * c) * (M * M.transpose());
    }
    B += (9.0 * bulk_modulus[i] - 15.0 * shear_modulus[i]) / (m * m) * (g * g.transpose());
    lambda[i] = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(B, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  }
  return lambda;
}

}  // namespace pd
