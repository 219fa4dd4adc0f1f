#pragma once
/// @file truncate.hpp
#include <vector>

#include "geom/mesh.hpp"
#include "geom/sample_cylinder.hpp"

namespace geom {

/// Where a body lies relative to the sample cylinder.
enum class Truncation { inside, outside, cut };

struct TruncateResult {
  Truncation status = Truncation::inside;
  /// inside: the body unchanged; outside: none; cut: the solids of body ∩ cylinder (usually
  /// one; a concave body cut by the cylinder may leave several pieces). Each piece's cut faces
  /// lie on the cylinder's mesh.
  std::vector<Mesh> pieces;
};

/// Cuts a body by the sample cylinder (paper §4.3: particles cut by the specimen's surface
/// keep their inside part). Every vertex inside the (convex) prism → inside; bounding boxes
/// apart → outside; otherwise the exact intersection (mesh_boolean) split into solids
/// (split_solids); an empty intersection is outside.
/// @param[in] body closed, outward surface [m]
/// @param[in] cyl  the sample cylinder
/// @throws std::runtime_error as mesh_boolean
TruncateResult truncate_to_cylinder(const Mesh& body, const SampleCylinder& cyl);

}  // namespace geom
