#pragma once
// Internal to libgeom: the lattice walk shared by lattice_points (the points of one closed
// surface) and fill_points (the points of the void of a sample cylinder).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "geom/error.hpp"
#include "geom/lattice_points.hpp"
#include "geom/point_sample.hpp"
#include "geom/surface_query.hpp"

namespace geom::detail {

/// The cube centres origin + h·(i+½, j+½, k+½) inside the box [lo, hi] for which keep(p) is
/// true, each with volume h³ and radius h/2. A point closer than h to a surface of `query`
/// is a surface point, with normal (c − p)/|c − p| for its closest surface point c (the face
/// normal when p lies on the surface); interior points carry a zero normal. Ordered by k,
/// then j, then i (z slowest); OpenMP over z-layers, each thread filling its own layers, which
/// are joined in order: the result does not depend on the thread count. Volumes are not
/// corrected (volume_correction 1, uncorrected_volume_error left 0 for the caller).
/// @param[in] lo,hi  box [m]
/// @param[in] opt    spacing h and origin
/// @param[in] query  the surfaces that bound the kept region (for the surface flags, normals)
/// @param[in] keep   bool(const double p[3]), thread-safe
/// @throws InputError for more than 2³¹ candidates
template <class Keep>
PointSample lattice_scan(const double lo[3], const double hi[3], const LatticeOptions& opt,
                         const SurfaceQuery& query, Keep keep) {
  const double h = opt.spacing;
  std::int64_t first[3], count[3];
  for (int k = 0; k < 3; ++k) {
    first[k] = std::int64_t(std::ceil((lo[k] - opt.origin[k]) / h - 0.5));
    const std::int64_t last = std::int64_t(std::floor((hi[k] - opt.origin[k]) / h - 0.5));
    count[k] = std::max<std::int64_t>(0, last - first[k] + 1);
  }
  if (double(count[0]) * double(count[1]) * double(count[2]) > 2147483647.0)
    throw InputError("lattice spacing " + std::to_string(h) +
                     " m gives more than 2^31 lattice candidates; choose a larger spacing");
  std::vector<PointSample> layers(static_cast<std::size_t>(count[2]));
#pragma omp parallel for schedule(dynamic)
  for (std::int64_t kz = 0; kz < count[2]; ++kz) {
    PointSample& layer = layers[std::size_t(kz)];
    for (std::int64_t ky = 0; ky < count[1]; ++ky)
      for (std::int64_t kx = 0; kx < count[0]; ++kx) {
        const double p[3] = {opt.origin[0] + h * (double(first[0] + kx) + 0.5),
                             opt.origin[1] + h * (double(first[1] + ky) + 0.5),
                             opt.origin[2] + h * (double(first[2] + kz) + 0.5)};
        if (!keep(p)) continue;
        layer.x.insert(layer.x.end(), p, p + 3);
        layer.volume.push_back(h * h * h);
        layer.radius.push_back(0.5 * h);
        const SurfaceQuery::Closest c = query.closest(p, h);
        double n[3] = {0, 0, 0};
        if (c.body >= 0) {
          // Outward: from p (inside) to its closest surface point; on the surface, the face's.
          if (c.distance > 1e-9 * h) {
            for (int k = 0; k < 3; ++k) n[k] = (c.point[k] - p[k]) / c.distance;
          } else {
            for (int k = 0; k < 3; ++k) n[k] = c.normal[k];
          }
        }
        layer.surface.push_back(c.body >= 0 ? 1 : 0);
        layer.normal.insert(layer.normal.end(), n, n + 3);
      }
  }
  PointSample out;
  for (const PointSample& l : layers) {
    out.x.insert(out.x.end(), l.x.begin(), l.x.end());
    out.volume.insert(out.volume.end(), l.volume.begin(), l.volume.end());
    out.radius.insert(out.radius.end(), l.radius.begin(), l.radius.end());
    out.surface.insert(out.surface.end(), l.surface.begin(), l.surface.end());
    out.normal.insert(out.normal.end(), l.normal.begin(), l.normal.end());
  }
  out.volume_correction = 1.0;
  return out;
}

}  // namespace geom::detail
