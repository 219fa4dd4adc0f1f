#include "pd/touching_bodies.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "pd/cell_grid.hpp"

namespace pd {

std::vector<int> touching_bodies(const Points& p, double factor) {
  const std::size_t N = p.size();
  if (N == 0) return {};
  const double r_max = *std::max_element(p.radius.begin(), p.radius.end());
  // Any touching pair lies within 2 factor r_max.
  const CellGrid grid = CellGrid::of_points(p.x, 2.0 * factor * r_max);
  std::set<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < N; ++i)
    grid.around(&p.x[3 * i], [&](std::uint32_t j) {
      if (p.body[j] <= p.body[i]) return;
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += std::pow(p.x[3 * i + k] - p.x[3 * j + k], 2);
      const double reach = factor * (p.radius[i] + p.radius[j]);
      if (d2 <= reach * reach) pairs.emplace(p.body[i], p.body[j]);
    });
  std::vector<int> out;
  for (auto [a, b] : pairs) out.insert(out.end(), {a, b});
  return out;
}

}  // namespace pd
