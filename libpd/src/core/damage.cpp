#include "pd/damage.hpp"

#include "parallel.hpp"

namespace pd {

std::vector<double> point_damage(const Bonds& bonds, Influence omega, double horizon) {
  const std::size_t N = bonds.points();
  std::vector<double> phi(N, 0.0);
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i) {
    double all = 0, intact = 0;
    const std::uint64_t split = bonds.offset[i] + bonds.intact_count[i];
    for (std::uint64_t k = bonds.offset[i]; k < bonds.offset[i + 1]; ++k) {
      const double v = bonds.weight[k] / influence(omega, bonds.xi_len[k], horizon);
      all += v;
      if (k < split) intact += v;
    }
    phi[i] = all > 0 ? 1.0 - intact / all : 0.0;
  }
  return phi;
}

std::size_t broken_bond_count(const Bonds& bonds) {
  std::size_t directed = 0;
  for (std::size_t i = 0; i < bonds.points(); ++i)
    directed += bonds.offset[i + 1] - bonds.offset[i] - bonds.intact_count[i];
  return directed / 2;
}

}  // namespace pd
