#pragma once
/// @file pack_fraction.hpp
/// The rock volume fraction of a packing in its central region (docs/pack.md §5).
#include <cstddef>
#include <vector>

#include "geom/mesh.hpp"

namespace pd {

/// A vertical cylinder about the z axis: r ≤ radius, bottom ≤ z ≤ top.
struct FractionRegion {
  double radius = 0;  ///< [m]
  double bottom = 0;  ///< [m]
  double top = 0;     ///< [m]
  /// Whether the region has a volume (radius > 0 and top > bottom).
  bool empty() const { return !(radius > 0) || !(top > bottom); }
};

/// The central region of a packing in a mould of diameter D: one mean particle size d̄ away
/// from the wall and from the lowest and highest particle centroids,
/// r ≤ D/2 − d̄, z_lo + d̄ ≤ z ≤ z_hi − d̄ (z_lo, z_hi: lowest and highest centroid height).
/// @param[in] mould_diameter  D [m]
/// @param[in] mean_size       d̄ [m]
/// @param[in] centroid_z      #B centroid heights [m]
FractionRegion central_region(double mould_diameter, double mean_size, const std::vector<double>& centroid_z);

struct RockFraction {
  double fraction = 0;        ///< inside / samples (NaN for an empty region)
  std::size_t samples = 0;    ///< lattice points in the region
  std::size_t inside = 0;     ///< of them inside some particle
};

/// Volume fraction of the union of closed surfaces in a region, by counting the points of a
/// cubic lattice of spacing h (cell centres of a grid through the origin) that lie in the
/// region and inside some surface (Embree ray parity, geom::SurfaceQuery). Overlapping
/// particles count once. Error: O(h/d) per particle surface crossing the region's cells,
/// averaging out over many particles (0.1–0.3 % at h = d̄/40, measured on spheres).
/// Deterministic (integer counts).
/// @param[in] surfaces  #B closed outward surfaces [m]
/// @param[in] region    where to measure
/// @param[in] spacing   h [m]
/// @throws geom::InputError for a non-positive spacing or more than 2³¹ samples
RockFraction rock_fraction(const std::vector<geom::Mesh>& surfaces, const FractionRegion& region, double spacing);

}  // namespace pd
