// CGAL Mesh_3 lives in this one translation unit only (compile time).
#include "geom/tetrahedralise.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_polyhedron_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/Random.h>
#include <CGAL/exude_mesh_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/perturb_mesh_3.h>

#include <array>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "geom/surface_query.hpp"
#include "triangle_geometry.hpp"

namespace geom {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polyhedron = CGAL::Mesh_polyhedron_3<K>::type;
using Domain = CGAL::Polyhedral_mesh_domain_with_features_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr, Domain::Corner_index, Domain::Curve_index>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;
namespace params = CGAL::parameters;

void point_of(const Tr& tr, Tr::Cell_handle c, int i, double* out) {
  const auto& p = tr.point(c, i).point();
  out[0] = p.x(), out[1] = p.y(), out[2] = p.z();
}

// The input surface as the polyhedron Mesh_3's domain is built on.
Polyhedron polyhedron_of(const Mesh& mesh) {
  std::vector<K::Point_3> points(mesh.num_vertices());
  for (std::size_t v = 0; v < points.size(); ++v)
    points[v] = K::Point_3(mesh.V[3 * v], mesh.V[3 * v + 1], mesh.V[3 * v + 2]);
  std::vector<std::array<int, 3>> polygons(mesh.num_faces());
  for (std::size_t f = 0; f < polygons.size(); ++f)
    polygons[f] = {mesh.F[3 * f], mesh.F[3 * f + 1], mesh.F[3 * f + 2]};
  Polyhedron poly;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, poly);
  return poly;
}

// Mesh_3 of the polyhedron at spacing h into c3t3.
void refine(const Polyhedron& poly, const TetOptions& opt, CGAL::Random& rng, C3t3& c3t3) {
  const double h = opt.spacing;
  try {
    Domain domain(poly, &rng);
    if (opt.feature_angle > 0) domain.detect_features(opt.feature_angle);
    const double facet_size = opt.facet_size_ratio * h;
    Criteria criteria(params::edge_size = facet_size, params::facet_angle = opt.facet_angle,
                      params::facet_size = facet_size,
                      params::facet_distance = opt.facet_distance_ratio * h,
                      params::cell_radius_edge_ratio = opt.radius_edge_ratio,
                      params::cell_size = h);
    // Refinement, then the optional sliver steps one by one (what make_mesh_3 would do, but
    // one template instantiation each instead of one per on/off combination).
    c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_perturb(), params::no_exude());
    if (opt.perturb)
      CGAL::perturb_mesh_3(c3t3, domain, params::time_limit = 0,
                           params::sliver_bound = opt.perturb_sliver_bound);
    if (opt.exude)
      CGAL::exude_mesh_3(c3t3, params::time_limit = 0, params::sliver_bound = opt.exude_sliver_bound);
  } catch (const CGAL::Failure_exception& e) {
    throw std::runtime_error(std::string("CGAL Mesh_3 failed: ") + e.what());
  }
}

// One point per tetrahedron of the complex, in cell order.
struct CellPoints {
  std::unordered_map<const void*, int> index;  // cell → its point
  double raw_volume = 0;                       // Σ tetrahedron volumes, before the correction
};

// Appends to out the insphere centre, volume and insphere radius of each cell in the complex.
CellPoints insphere_points(const C3t3& c3t3, PointSample& out) {
  const Tr& tr = c3t3.triangulation();
  const std::size_t n = c3t3.number_of_cells_in_complex();
  out.x.reserve(3 * n);
  out.volume.reserve(n);
  out.radius.reserve(n);
  CellPoints cells;
  cells.index.reserve(n);
  double raw_volume = 0;  // summed in cell order: reproducible
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    double v[4][3];
    for (int i = 0; i < 4; ++i) point_of(tr, c, i, v[i]);
    double e1[3], e2[3], e3[3], cr[3];
    tri::sub(v[1], v[0], e1), tri::sub(v[2], v[0], e2), tri::sub(v[3], v[0], e3);
    tri::cross(e1, e2, cr);
    const double volume = std::abs(tri::dot(cr, e3)) / 6.0;
    // Insphere: centre = Σ A_i v_i / Σ A_i (A_i the area of the face opposite v_i),
    // radius = 3 V / Σ A_i.
    double area[4], total = 0;
    for (int i = 0; i < 4; ++i) {
      const double* a = v[(i + 1) % 4];
      const double* b = v[(i + 2) % 4];
      const double* d = v[(i + 3) % 4];
      double ab[3], ad[3], nn[3];
      tri::sub(b, a, ab), tri::sub(d, a, ad), tri::cross(ab, ad, nn);
      area[i] = 0.5 * tri::norm(nn);
      total += area[i];
    }
    double centre[3] = {0, 0, 0};
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) centre[k] += area[i] * v[i][k];
    for (int k = 0; k < 3; ++k) centre[k] /= total;
    cells.index.emplace(&*c, int(out.volume.size()));
    out.x.insert(out.x.end(), centre, centre + 3);
    out.volume.push_back(volume);
    out.radius.push_back(3.0 * volume / total);
    raw_volume += volume;
  }
  cells.raw_volume = raw_volume;
  return cells;
}

// Sets out.surface and out.normal from the boundary facets of the complex.
void boundary_normals(const C3t3& c3t3, const CellPoints& cells, PointSample& out) {
  const Tr& tr = c3t3.triangulation();
  const std::size_t np = out.volume.size();
  out.surface.assign(np, 0);
  out.normal.assign(3 * np, 0.0);
  // Boundary facets: the cell inside the complex owns it; its outward normal points away from
  // the owner's vertex opposite the facet. Summing the cross products (2 × area × unit normal)
  // gives the area-weighted mean direction.
  for (auto f = c3t3.facets_in_complex_begin(); f != c3t3.facets_in_complex_end(); ++f) {
    Tr::Facet facet = *f;
    if (!c3t3.is_in_complex(facet.first)) facet = tr.mirror_facet(facet);
    const auto it = cells.index.find(&*facet.first);
    if (it == cells.index.end()) continue;  // facet between two outside cells: not a body boundary
    const int i = facet.second;
    double v[4][3];
    for (int k = 0; k < 4; ++k) point_of(tr, facet.first, k, v[k]);
    const double* a = v[(i + 1) % 4];
    const double* b = v[(i + 2) % 4];
    const double* d = v[(i + 3) % 4];
    double ab[3], ad[3], nn[3], ai[3];
    tri::sub(b, a, ab), tri::sub(d, a, ad), tri::cross(ab, ad, nn), tri::sub(v[i], a, ai);
    const double s = tri::dot(nn, ai) > 0 ? -1.0 : 1.0;
    const int p = it->second;
    out.surface[p] = 1;
    for (int k = 0; k < 3; ++k) out.normal[3 * p + k] += s * nn[k];
  }
  // A cell whose boundary facets face opposite ways (a sliver with two of them: their cross
  // products cancel) has no mean direction: its normal stays zero, "no direction", as
  // pdsolve reads it. Divided by the zero length it was NaN (a cut rock piece of a quickstart-
  // like sample, found by CementSample.SameSeedSameSampleAnyThreads: NaN ≠ NaN).
  for (std::size_t p = 0; p < np; ++p) {
    if (!out.surface[p]) continue;
    const double len = tri::norm(&out.normal[3 * p]);
    for (int k = 0; k < 3; ++k) out.normal[3 * p + k] = len > 0 ? out.normal[3 * p + k] / len : 0.0;
  }
}

// Where the input surface is concave, Mesh_3's boundary facets (chords) bulge outside it by
// up to facet_distance, and the insphere centre of a flat boundary tetrahedron can lie in
// the bulge. Such a point is moved to the mirror position inside the input surface, at
// depth max(its distance outside, its radius) below the closest surface point (a shift
// of about facet_distance + radius, far below the spacing). Checked in double precision
// against the input surface; the depth is halved until the point is inside.
void move_inside(const Mesh& mesh, PointSample& out) {
  const std::size_t np = out.volume.size();
  SurfaceQuery query({mesh});
  for (std::size_t p = 0; p < np; ++p) {
    double* x = &out.x[3 * p];
    if (query.inside(x, 0)) continue;
    const SurfaceQuery::Closest c = query.closest(x, std::numeric_limits<double>::infinity(), 0);
    double dir[3];
    if (c.distance > 0) {
      for (int k = 0; k < 3; ++k) dir[k] = (x[k] - c.point[k]) / c.distance;
    } else {
      for (int k = 0; k < 3; ++k) dir[k] = c.normal[k];
    }
    double depth = std::max(c.distance, out.radius[p]);
    for (int attempt = 0; attempt < 30; ++attempt, depth *= 0.5) {
      const double y[3] = {c.point[0] - depth * dir[0], c.point[1] - depth * dir[1],
                           c.point[2] - depth * dir[2]};
      if (query.inside(y, 0)) {
        x[0] = y[0], x[1] = y[1], x[2] = y[2];
        ++out.moved_inside;
        break;
      }
    }
  }
}

}  // namespace

PointSample tet_points(const Mesh& mesh, const TetOptions& opt) {
  const double h = opt.spacing;
  if (!(h > 0) || !std::isfinite(h))
    throw InputError("tet spacing " + std::to_string(h) + " m must be positive");
  const double enclosed = enclosed_volume(mesh);
  if (!(enclosed > 0))
    throw InputError("tet_points: the surface encloses a volume of " + std::to_string(enclosed) +
                     " m^3; validate it first (validate_surface orients it outward)");

  // Deterministic Mesh_3: its generators are seeded here, on the calling thread (CGAL's
  // default random is thread-local), and no step has a time limit (a limit would make the
  // result depend on the machine's speed).
  CGAL::get_default_random() = CGAL::Random(unsigned(opt.seed));
  CGAL::Random rng(unsigned(opt.seed));
  const Polyhedron poly = polyhedron_of(mesh);
  C3t3 c3t3;
  refine(poly, opt, rng, c3t3);
  if (c3t3.number_of_cells_in_complex() == 0)
    throw InputError("tet_points: Mesh_3 made no tetrahedra at spacing " + std::to_string(h) +
                     " m; choose a spacing well below the body size");

  PointSample out;
  const CellPoints cells = insphere_points(c3t3, out);
  boundary_normals(c3t3, cells, out);
  move_inside(mesh, out);
  // Mass conservation (DESIGN.md §1): Σ volume = enclosed volume of the input surface.
  const double raw_volume = cells.raw_volume;
  out.volume_correction = enclosed / raw_volume;
  out.uncorrected_volume_error = (raw_volume - enclosed) / enclosed;
  for (double& v : out.volume) v *= out.volume_correction;
  return out;
}

}  // namespace geom
