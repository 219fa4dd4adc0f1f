#include "geom/fill_points.hpp"

#include <cmath>
#include <string>

#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "geom/surface_query.hpp"
#include "lattice_scan.hpp"

namespace geom {

PointSample fill_points(const std::vector<Mesh>& rocks, const SampleCylinder& cyl, const LatticeOptions& opt) {
  const double h = opt.spacing;
  if (!(h > 0) || !std::isfinite(h))
    throw InputError("lattice spacing " + std::to_string(h) + " m must be positive");
  // The rocks, then the prism as body R: inside(p) returns the smallest index of the bodies
  // holding p, so a rock whenever p is in one; closest(p) finds the nearest of all surfaces.
  std::vector<Mesh> bounds = rocks;
  bounds.push_back(cyl.mesh());
  const int R = static_cast<int>(rocks.size());
  const SurfaceQuery query(bounds);
  const double Rp = cyl.polygon_radius();
  const double lo[3] = {cyl.cx - Rp, cyl.cy - Rp, cyl.z0}, hi[3] = {cyl.cx + Rp, cyl.cy + Rp, cyl.z0 + cyl.height};
  PointSample out = detail::lattice_scan(lo, hi, opt, query, [&](const double* p) {
    if (!cyl.contains(p)) return false;
    const int b = query.inside(p);
    return b < 0 || b >= R;
  });
  if (out.size() == 0)
    throw InputError("fill_points: no lattice point at spacing " + std::to_string(h) +
                     " m lies in the sample's void; choose a spacing well below the pores");
  double volume = cyl.volume();
  for (const Mesh& r : rocks) volume -= enclosed_volume(r);
  out.uncorrected_volume_error = (double(out.size()) * h * h * h - volume) / volume;
  return out;
}

}  // namespace geom
