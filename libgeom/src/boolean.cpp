#include "geom/boolean.hpp"

#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>

#include <stdexcept>
#include <string>

#include "boolean_cgal.hpp"

namespace geom {

namespace PMP = CGAL::Polygon_mesh_processing;

Mesh mesh_boolean(const Mesh& a, const Mesh& b, BooleanOp op) {
  if (a.num_faces() == 0) return op == BooleanOp::unite ? b : Mesh{};
  if (b.num_faces() == 0) return op == BooleanOp::intersect ? Mesh{} : a;
  detail::ExactMesh ea = detail::to_exact(a), eb = detail::to_exact(b), out;
  const char* name = op == BooleanOp::unite ? "union" : op == BooleanOp::intersect ? "intersection" : "difference";
  bool ok = false;
  try {
    const auto np = CGAL::parameters::throw_on_self_intersection(true);
    switch (op) {
      case BooleanOp::unite: ok = PMP::corefine_and_compute_union(ea, eb, out, np, np); break;
      case BooleanOp::intersect: ok = PMP::corefine_and_compute_intersection(ea, eb, out, np, np); break;
      case BooleanOp::subtract: ok = PMP::corefine_and_compute_difference(ea, eb, out, np, np); break;
    }
  } catch (const PMP::Corefinement::Self_intersection_exception&) {
    throw std::runtime_error(std::string("mesh_boolean: ") + name + " of surfaces with " +
                             std::to_string(a.num_faces()) + " and " + std::to_string(b.num_faces()) +
                             " faces: an operand intersects itself");
  }
  if (!ok)
    throw std::runtime_error(std::string("mesh_boolean: the ") + name + " of surfaces with " +
                             std::to_string(a.num_faces()) + " and " + std::to_string(b.num_faces()) +
                             " faces is not a 2-manifold (CGAL corefinement)");
  // Where operands share planes or edges, the corefined result can hold exactly zero-area
  // faces (three collinear corners); flipped or collapsed away here, in exact arithmetic.
  PMP::remove_degenerate_faces(out);
  return detail::from_exact(out);
}

}  // namespace geom
