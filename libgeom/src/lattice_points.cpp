#include "geom/lattice_points.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "geom/surface_query.hpp"
#include "lattice_scan.hpp"

namespace geom {

PointSample lattice_points(const Mesh& mesh, const LatticeOptions& opt) {
  const double h = opt.spacing;
  if (!(h > 0) || !std::isfinite(h))
    throw InputError("lattice spacing " + std::to_string(h) + " m must be positive");
  const double volume = enclosed_volume(mesh);
  if (!(volume > 0))
    throw InputError("lattice_points: the surface encloses a volume of " + std::to_string(volume) +
                     " m^3; validate it first (validate_surface orients it outward)");
  double lo[3] = {mesh.V[0], mesh.V[1], mesh.V[2]}, hi[3] = {lo[0], lo[1], lo[2]};
  for (std::size_t i = 0; i < mesh.V.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], mesh.V[i]);
    hi[i % 3] = std::max(hi[i % 3], mesh.V[i]);
  }
  SurfaceQuery query({mesh});
  PointSample out = detail::lattice_scan(lo, hi, opt, query, [&](const double* p) { return query.inside(p, 0); });
  if (out.size() == 0)
    throw InputError("lattice_points: no lattice point at spacing " + std::to_string(h) +
                     " m falls inside the body; choose a spacing well below the body size");
  out.uncorrected_volume_error = (double(out.size()) * h * h * h - volume) / volume;
  return out;
}

}  // namespace geom
