#pragma once
/// @file pack_overlap.hpp
/// How far particles of a packing overlap each other and the mould, measured on their
/// surfaces (docs/pack.md §5).
#include <vector>

#include "geom/mesh.hpp"
#include "pd/mould.hpp"

namespace pd {

struct PackingOverlap {
  /// Largest depth of a vertex of one surface inside another: its distance to that
  /// surface [m] (0 when no vertex lies inside another body).
  double max_penetration = 0;
  int body_a = -1, body_b = -1;  ///< the surface whose vertex it is, the one it lies in
  /// Largest distance of a vertex outside the mould: beyond the wall or below the floor [m].
  double max_mould_penetration = 0;
};

/// Checks every vertex of every surface against the surfaces whose bounding boxes contain it
/// (Embree inside test, then the distance to the closest point of that surface) and against
/// the mould. OpenMP over surfaces; deterministic (maxima).
/// @param[in] surfaces  #B closed outward surfaces [m]
/// @param[in] mould     the mould
PackingOverlap packing_overlap(const std::vector<geom::Mesh>& surfaces, const Mould& mould);

}  // namespace pd
