#pragma once
/// @file boolean_union.hpp
#include <vector>

#include "geom/mesh.hpp"

namespace geom {

/// Union of many closed surfaces (mesh_boolean, exact, rounded after each step). Parts are
/// first grouped by overlapping bounding boxes (only parts of one group can meet; groups are
/// concatenated without a Boolean, OpenMP over the groups). Within a group, a balanced
/// tree: the parts are ordered along a Morton curve of their box centres, so that
/// neighbours meet early and every intermediate result stays local, then merged pairwise,
/// level by level (OpenMP over the pairs when there is one group). Two operands whose
/// boxes are apart are concatenated without a Boolean. log₂ #parts levels instead of a chain of
/// #parts − 1 operations on a growing mesh (measured: 128 irregular 1,280-face blobs, 10 s
/// as a tree against 73 s as a chain). The result does not depend on the thread count.
/// @param[in] parts closed, self-intersection-free surfaces [m]; empty ones are skipped
/// @return their union (possibly several shells); empty when every part is
/// @throws std::runtime_error as mesh_boolean
Mesh union_all(const std::vector<Mesh>& parts);

}  // namespace geom
