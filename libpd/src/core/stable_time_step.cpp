#include "pd/stable_time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "parallel.hpp"
#include "pd/contact_law.hpp"

namespace pd {

std::vector<double> bond_stiffness_density(const Bonds& bonds, std::span<const double> bulk_modulus,
                                           double horizon, Influence omega) {
  const std::size_t N = bonds.points();
  std::vector<double> k(N, 0.0);
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i) {
    // DESIGN §3.5: Σ_j V'_j c_b/|ξ|, c_b = 18K/(πδ⁴).
    const double cb = contact_law::micromodulus(bulk_modulus[i], horizon);
    double kappa = 0;
    for (std::uint64_t e = bonds.offset[i]; e < bonds.offset[i] + bonds.intact_count[i]; ++e) {
      const double len = bonds.xi_len[e];
      kappa += bonds.weight[e] / influence(omega, len, horizon) * cb / len;
    }
    k[i] = kappa;
  }
  return k;
}

double stable_time_step(const Bonds& bonds, std::span<const double> density,
                        std::span<const double> bulk_modulus, double horizon, Influence omega,
                        std::span<const double> extra_stiffness) {
  return stable_time_step(density, bond_stiffness_density(bonds, bulk_modulus, horizon, omega), extra_stiffness);
}

double stable_time_step(std::span<const double> density, std::span<const double> bond_stiffness,
                        std::span<const double> extra_stiffness) {
  const std::size_t N = bond_stiffness.size();
  std::vector<double> dt(N, std::numeric_limits<double>::infinity());
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i) {
    double kappa = bond_stiffness[i];
    if (!extra_stiffness.empty()) kappa += extra_stiffness[i];
    if (kappa > 0) dt[i] = std::sqrt(2.0 * density[i] / kappa);
  }
  if (dt.empty()) return std::numeric_limits<double>::infinity();
  // The minimum is exact in any order.
  return *std::min_element(dt.begin(), dt.end());
}

}  // namespace pd
