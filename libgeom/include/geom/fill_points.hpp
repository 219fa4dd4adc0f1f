#pragma once
/// @file fill_points.hpp
/// Material points of a cement that fills every void of a sample cylinder (`cement
/// --fill-voids`, the paper's two-phase sample of scheme 1 at φ = 50 %: docs/cement.md).
#include <vector>

#include "geom/lattice_points.hpp"
#include "geom/mesh.hpp"
#include "geom/point_sample.hpp"
#include "geom/sample_cylinder.hpp"

namespace geom {

/// Keeps the lattice points inside the cylinder's prism (SampleCylinder::contains) and in no
/// rock (SurfaceQuery::inside, Embree ray parity), each with volume h³ and radius h/2: the
/// void, as points, without any Boolean. A point closer than h to a rock surface or to the
/// prism's boundary is a surface point, with the outward normal (c − p)/|c − p| of the cement
/// for its closest point c on them, as lattice_points gives it for one body. Volumes are not
/// corrected: volume_correction = 1 and uncorrected_volume_error = (N h³ − V)/V with
/// V = π R² H − Σ enclosed volume of the rocks. Points are ordered by k, then j, then i
/// (z slowest); the result does not depend on the thread count.
///
/// @param[in] rocks #R closed, outward rock surfaces inside the cylinder (truncated pieces,
///                  whose cut faces lie on the prism, or whole rocks), disjoint or touching [m]
/// @param[in] cyl   the sample cylinder
/// @param[in] opt   lattice spacing h and origin (`cement`: the sample's bottom centre)
/// @return the points
/// @throws InputError for a non-positive spacing, more than 2³¹ candidates, or no point left
///         (the spacing far larger than the voids)
PointSample fill_points(const std::vector<Mesh>& rocks, const SampleCylinder& cyl, const LatticeOptions& opt);

}  // namespace geom
