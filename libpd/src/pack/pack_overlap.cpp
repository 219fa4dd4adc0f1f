#include "pd/pack_overlap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "geom/surface_query.hpp"

namespace pd {

PackingOverlap packing_overlap(const std::vector<geom::Mesh>& surfaces, const Mould& mould) {
  PackingOverlap out;
  const int B = static_cast<int>(surfaces.size());
  if (B == 0) return out;
  std::vector<std::array<double, 6>> box(B);
  for (int b = 0; b < B; ++b) {
    auto& bb = box[b];
    for (int d = 0; d < 3; ++d) bb[d] = std::numeric_limits<double>::infinity(), bb[3 + d] = -bb[d];
    const auto& V = surfaces[b].V;
    for (std::size_t v = 0; v < V.size(); v += 3)
      for (int d = 0; d < 3; ++d) bb[d] = std::min(bb[d], V[v + d]), bb[3 + d] = std::max(bb[3 + d], V[v + d]);
  }
  const geom::SurfaceQuery query(surfaces);
  const double R = 0.5 * mould.diameter;
  // Per body: its deepest vertex in another body, then the maxima in body order.
  std::vector<double> depth(B, 0.0), outside(B, 0.0);
  std::vector<int> into(B, -1);
#pragma omp parallel for schedule(dynamic, 1)
  for (int a = 0; a < B; ++a) {
    const auto& V = surfaces[a].V;
    for (std::size_t v = 0; v < V.size(); v += 3) {
      const double* p = &V[v];
      const double rho = std::sqrt(p[0] * p[0] + p[1] * p[1]);
      outside[a] = std::max({outside[a], rho - R, mould.floor_z - p[2]});
      for (int b = 0; b < B; ++b) {
        if (b == a) continue;
        const auto& bb = box[b];
        if (p[0] < bb[0] || p[1] < bb[1] || p[2] < bb[2] || p[0] > bb[3] || p[1] > bb[4] || p[2] > bb[5]) continue;
        if (!query.inside(p, b)) continue;
        const double d = query.closest(p, std::numeric_limits<double>::infinity(), b).distance;
        if (d > depth[a]) depth[a] = d, into[a] = b;
      }
    }
  }
  for (int a = 0; a < B; ++a) {
    if (depth[a] > out.max_penetration) out.max_penetration = depth[a], out.body_a = a, out.body_b = into[a];
    out.max_mould_penetration = std::max(out.max_mould_penetration, outside[a]);
  }
  return out;
}

}  // namespace pd
