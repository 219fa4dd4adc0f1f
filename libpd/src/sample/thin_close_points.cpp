#include "pd/thin_close_points.hpp"

#include <cmath>
#include <vector>

#include "geom/error.hpp"
#include "pd/neighbors.hpp"

namespace pd {

std::size_t thin_close_points(Model& m, double gap) {
  if (!(gap >= 0) || !std::isfinite(gap))
    throw geom::InputError("minimum point distance " + std::to_string(gap) + " m: must be ≥ 0 and finite");
  Points& p = m.points;
  const std::size_t N = p.size();
  if (gap == 0 || N == 0) return 0;
  const NeighborList close =
      find_neighbors(p.x, gap, [&](std::uint32_t i, std::uint32_t j, double d) { return p.body[i] != p.body[j] && d < gap; });
  std::vector<std::uint8_t> drop(N, 0);
  for (std::size_t i = 0; i < N; ++i)
    for (std::uint64_t e = close.offset[i]; e < close.offset[i + 1]; ++e)
      if (p.body[close.neighbor[e]] < p.body[i]) drop[i] = 1;
  const std::size_t B = m.bodies.size();
  std::vector<double> total(B, 0.0), left(B, 0.0);
  for (std::size_t i = 0; i < N; ++i) {
    total[p.body[i]] += p.volume[i];
    if (!drop[i]) left[p.body[i]] += p.volume[i];
  }
  for (std::size_t i = 0; i < N; ++i)
    if (left[p.body[i]] == 0) drop[i] = 0;  // keep a body whole rather than lose it
  Points kept;
  std::size_t removed = 0;
  for (std::size_t i = 0; i < N; ++i) {
    if (drop[i]) {
      ++removed;
      continue;
    }
    const int b = p.body[i];
    const double scale = left[b] > 0 ? total[b] / left[b] : 1.0;
    kept.x.insert(kept.x.end(), &p.x[3 * i], &p.x[3 * i] + 3);
    kept.volume.push_back(p.volume[i] * scale);
    kept.radius.push_back(p.radius[i]);
    kept.body.push_back(b);
    kept.surface.push_back(p.surface[i]);
    kept.normal.insert(kept.normal.end(), &p.normal[3 * i], &p.normal[3 * i] + 3);
  }
  for (std::size_t b = 0; b < B && b < m.bodies.volume_correction.size(); ++b)
    if (left[b] > 0) m.bodies.volume_correction[b] *= total[b] / left[b];
  p = std::move(kept);
  return removed;
}

}  // namespace pd
