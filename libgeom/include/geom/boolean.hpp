#pragma once
/// @file boolean.hpp
/// Exact Boolean operations on closed triangle surfaces (CGAL corefinement).
#include "geom/mesh.hpp"

namespace geom {

enum class BooleanOp { unite, intersect, subtract };

/// a ∪ b, a ∩ b or a ∖ b of two closed, outward-oriented, self-intersection-free surfaces
/// (each may have several shells), by CGAL PMP corefinement with the exact-constructions
/// kernel (Epeck): every intersection point is computed exactly, coplanar and coincident
/// faces included, and the result's vertices are then rounded to the nearest double (DESIGN
/// §1: chained exact operations slow down as the exact numbers grow; rounding between steps
/// keeps each one as fast as the first). The rounding moves vertices by ~1e-16 relative, so a
/// face of the result that lies on an input face stays on it to that precision. Two exact
/// vertices closer than that round to one point and leave a zero-area face; generic input
/// (no shared planes at coordinates that doubles cannot hold, e.g. the jittered, randomly
/// turned operands of cement_geometry) makes this as unlikely as an exact coincidence.
/// Exactly degenerate (zero-area) faces of the result, which shared planes and edges of the
/// operands produce, are removed before the rounding (CGAL remove_degenerate_faces).
/// An empty operand is allowed (∅ ∪ b = b, ∅ ∩ b = ∅, a ∖ ∅ = a).
/// @param[in] a, b closed surfaces [m]
/// @param[in] op   the operation
/// @return the closed result, outward-oriented; empty when the result is empty
/// @throws std::runtime_error when CGAL reports self-intersecting input or a result that is
///         not a 2-manifold (the message names the operation and the face counts)
Mesh mesh_boolean(const Mesh& a, const Mesh& b, BooleanOp op);

}  // namespace geom
