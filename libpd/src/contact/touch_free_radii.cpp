#include "pd/touch_free_radii.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "pd/neighbors.hpp"

namespace pd {

std::vector<double> touch_free_radii(std::span<const double> x, std::span<const double> radius,
                                     std::span<const int> body, std::span<const std::uint8_t> surface,
                                     double floor) {
  std::vector<double> out(radius.begin(), radius.end());
  std::vector<std::uint32_t> s;  // surface points
  for (std::size_t i = 0; i < radius.size(); ++i)
    if (surface[i]) s.push_back(static_cast<std::uint32_t>(i));
  if (s.empty()) return out;
  std::vector<double> xs(3 * s.size());
  double r_max = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    for (int q = 0; q < 3; ++q) xs[3 * k + q] = x[3 * s[k] + q];
    r_max = std::max(r_max, radius[s[k]]);
  }
  if (!(r_max > 0)) return out;
  // Pairs of different bodies closer than touching: r_i + r_j ≤ 2 r_max bounds the search.
  const NeighborList close = find_neighbors(xs, 2 * r_max, [&](std::uint32_t a, std::uint32_t b, double d) {
    return body[s[a]] != body[s[b]] && d < radius[s[a]] + radius[s[b]];
  });
  for (std::size_t k = 0; k < s.size(); ++k) {
    const std::uint32_t i = s[k];
    for (std::uint64_t e = close.offset[k]; e < close.offset[k + 1]; ++e) {
      const std::uint32_t j = s[close.neighbor[e]];
      double d = 0;
      for (int q = 0; q < 3; ++q) d += (x[3 * j + q] - x[3 * i + q]) * (x[3 * j + q] - x[3 * i + q]);
      out[i] = std::min(out[i], std::max(0.5 * std::sqrt(d), floor * radius[i]));
    }
  }
  return out;
}

}  // namespace pd
