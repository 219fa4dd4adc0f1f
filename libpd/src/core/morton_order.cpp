#include "pd/morton_order.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace pd {

namespace {

// Spreads the low 21 bits of v so that bit k lands on bit 3k.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

std::vector<std::uint32_t> morton_order(std::span<const double> x) {
  const std::size_t N = x.size() / 3;
  std::vector<std::uint32_t> order(N);
  std::iota(order.begin(), order.end(), 0u);
  if (N == 0) return order;
  std::array<double, 3> lo{}, hi{};
  for (int c = 0; c < 3; ++c) lo[c] = hi[c] = x[c];
  for (std::size_t i = 0; i < N; ++i)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], x[3 * i + c]);
      hi[c] = std::max(hi[c], x[3 * i + c]);
    }
  // One common scale for the three axes keeps the cells cubic.
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const double scale = extent > 0 ? 2097151.0 / extent : 0.0;
  std::vector<std::uint64_t> code(N);
  for (std::size_t i = 0; i < N; ++i) {
    std::uint64_t c = 0;
    for (int d = 0; d < 3; ++d) {
      const double q = std::clamp((x[3 * i + d] - lo[d]) * scale, 0.0, 2097151.0);
      c |= spread_bits(static_cast<std::uint64_t>(q)) << d;
    }
    code[i] = c;
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return code[a] < code[b]; });
  return order;
}

}  // namespace pd
