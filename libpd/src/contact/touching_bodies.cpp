#include "pd/touching_bodies.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <unordered_map>

namespace pd {

std::vector<int> touching_bodies(const Points& p, double factor) {
  const std::size_t N = p.size();
  if (N == 0) return {};
  const double r_max = *std::max_element(p.radius.begin(), p.radius.end());
  const double cell = 2.0 * factor * r_max;  // any touching pair lies in adjacent cells
  auto key = [](long long i, long long j, long long k) {
    return (i * 73856093LL) ^ (j * 19349663LL) ^ (k * 83492791LL);
  };
  auto idx = [&](double v) { return static_cast<long long>(std::floor(v / cell)); };
  std::unordered_multimap<long long, std::size_t> grid;
  grid.reserve(N);
  for (std::size_t i = 0; i < N; ++i)
    grid.emplace(key(idx(p.x[3 * i]), idx(p.x[3 * i + 1]), idx(p.x[3 * i + 2])), i);
  std::set<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < N; ++i) {
    const long long ci = idx(p.x[3 * i]), cj = idx(p.x[3 * i + 1]), ck = idx(p.x[3 * i + 2]);
    for (long long a = -1; a <= 1; ++a)
      for (long long b = -1; b <= 1; ++b)
        for (long long c = -1; c <= 1; ++c) {
          auto range = grid.equal_range(key(ci + a, cj + b, ck + c));
          for (auto it = range.first; it != range.second; ++it) {
            std::size_t j = it->second;
            if (p.body[j] <= p.body[i]) continue;
            double d2 = 0;
            for (int k = 0; k < 3; ++k) d2 += std::pow(p.x[3 * i + k] - p.x[3 * j + k], 2);
            double reach = factor * (p.radius[i] + p.radius[j]);
            if (d2 <= reach * reach) pairs.emplace(p.body[i], p.body[j]);
          }
        }
  }
  std::vector<int> out;
  for (auto [a, b] : pairs) out.insert(out.end(), {a, b});
  return out;
}

}  // namespace pd
