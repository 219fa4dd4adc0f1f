#include "geom/lattice_volume.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "geom/error.hpp"
#include "geom/surface_query.hpp"

namespace geom {

LatticeCount lattice_volume(const std::vector<Mesh>& bodies, const SampleCylinder& cyl, double h,
                            const std::array<double, 3>& offset) {
  if (!(h > 0) || !std::isfinite(h))
    throw InputError("lattice_volume: spacing " + std::to_string(h) + " m must be positive");
  LatticeCount out;
  std::vector<Mesh> solid;
  for (const Mesh& b : bodies)
    if (b.num_faces() > 0) solid.push_back(b);
  std::optional<SurfaceQuery> query;
  if (!solid.empty()) query.emplace(solid);
  const double R = cyl.polygon_radius();
  const double lo[3] = {cyl.cx - R + offset[0] * h, cyl.cy - R + offset[1] * h, cyl.z0 + offset[2] * h};
  const int nxy = static_cast<int>(std::ceil(2 * R / h)) + 1;
  const int nz = static_cast<int>(std::ceil(cyl.height / h)) + 1;
  std::vector<std::size_t> region(nz, 0), inside(nz, 0);
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nxy; ++j)
      for (int i = 0; i < nxy; ++i) {
        const double p[3] = {lo[0] + i * h, lo[1] + j * h, lo[2] + k * h};
        if (!cyl.contains(p)) continue;
        ++region[k];
        if (query && query->inside(p) >= 0) ++inside[k];
      }
  for (int k = 0; k < nz; ++k) out.in_region += region[k], out.inside += inside[k];
  return out;
}

}  // namespace geom
