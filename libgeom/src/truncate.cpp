#include "geom/truncate.hpp"

#include "boolean_util.hpp"
#include "geom/boolean.hpp"
#include "geom/boolean_solids.hpp"

namespace geom {

TruncateResult truncate_to_cylinder(const Mesh& body, const SampleCylinder& cyl) {
  TruncateResult r;
  bool all_inside = true;
  for (std::size_t v = 0; v < body.num_vertices() && all_inside; ++v) all_inside = cyl.contains(&body.V[3 * v]);
  if (all_inside) {
    r.status = Truncation::inside;
    r.pieces = {body};
    return r;
  }
  const Mesh c = cyl.mesh();
  if (!detail::box_of(body).near(detail::box_of(c))) {
    r.status = Truncation::outside;
    return r;
  }
  r.pieces = split_solids(mesh_boolean(body, c, BooleanOp::intersect));
  r.status = r.pieces.empty() ? Truncation::outside : Truncation::cut;
  return r;
}

}  // namespace geom
