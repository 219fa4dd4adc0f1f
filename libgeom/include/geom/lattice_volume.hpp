#pragma once
/// @file lattice_volume.hpp
#include <array>
#include <cstddef>
#include <vector>

#include "geom/mesh.hpp"
#include "geom/sample_cylinder.hpp"

namespace geom {

/// Lattice points of a sample cylinder and how many of them lie in some body.
struct LatticeCount {
  std::size_t in_region = 0;  ///< lattice points inside the cylinder's prism
  std::size_t inside = 0;     ///< of those, points inside some body
  double fraction() const { return in_region ? double(inside) / double(in_region) : 0.0; }
};

/// Counts the points origin + h·(i, j, k) + offset·h of a lattice that lie in the sample
/// cylinder (SampleCylinder::contains) and in some body (SurfaceQuery::inside, Embree ray
/// parity): an estimate of the bodies' volume fraction, independent of any Boolean, to
/// cross-check the exact volumes. Its error is of order (surface area · h)/√(#points on the
/// surface) per body: ~1e-4 of the sample for cement at h = 0.5 mm. OpenMP over layers; the
/// count does not depend on the thread count.
/// @param[in] bodies closed, outward surfaces [m] (disjoint or touching)
/// @param[in] region the sample cylinder
/// @param[in] h      lattice spacing [m], > 0
/// @param[in] offset lattice offset in units of h, each in [0, 1)
/// @throws InputError for a non-positive spacing
LatticeCount lattice_volume(const std::vector<Mesh>& bodies, const SampleCylinder& region, double h,
                            const std::array<double, 3>& offset = {0.5, 0.5, 0.5});

}  // namespace geom
