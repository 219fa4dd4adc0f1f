#pragma once
// A cubic lattice and its bonds built by brute force (every pair within the horizon, weight
// ω·h³ with no partial volumes), for closed-form checks of the per-point laws.
#include <cmath>
#include <cstdint>
#include <vector>

#include "pd/bonds.hpp"
#include "pd/influence.hpp"

namespace pd_test {

/// The lattice tests' spacing and horizon [m].
inline constexpr double kSpacing = 1e-3, kHorizon = 3e-3;

struct Lattice {
  std::vector<double> x;  // #N×3 [m]
  pd::Bonds bonds;
};

// n×n×n points of spacing h from the origin; bonds of length ≤ horizon, in both directions.
inline Lattice cubic_lattice(int n, double h, double horizon, pd::Influence omega = pd::Influence::unit) {
  Lattice l;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) l.x.insert(l.x.end(), {i * h, j * h, k * h});
  const std::size_t N = l.x.size() / 3;
  l.bonds.offset.push_back(0);
  for (std::size_t a = 0; a < N; ++a) {
    for (std::size_t b = 0; b < N; ++b) {
      if (a == b) continue;
      double r2 = 0;
      for (int c = 0; c < 3; ++c) r2 += (l.x[3 * b + c] - l.x[3 * a + c]) * (l.x[3 * b + c] - l.x[3 * a + c]);
      const double r = std::sqrt(r2);
      if (r > horizon * (1 + 1e-12)) continue;
      l.bonds.neighbor.push_back(static_cast<std::uint32_t>(b));
      l.bonds.xi_len.push_back(static_cast<float>(r));
      l.bonds.weight.push_back(static_cast<float>(pd::influence(omega, r, horizon) * h * h * h));
      l.bonds.type.push_back(1);
    }
    l.bonds.offset.push_back(l.bonds.neighbor.size());
    l.bonds.intact_count.push_back(static_cast<std::uint32_t>(l.bonds.offset[a + 1] - l.bonds.offset[a]));
  }
  return l;
}

}  // namespace pd_test
