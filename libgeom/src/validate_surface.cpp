#include "geom/validate_surface.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <deque>
#include <string>
#include <vector>

#include "geom/error.hpp"
#include "union_find.hpp"

namespace geom {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

std::string where(const double* p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g) [m]", p[0], p[1], p[2]);
  return buf;
}

std::string where_mid(const double* a, const double* b) {
  const double m[3] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
  return where(m);
}

// One face's use of an undirected edge.
struct EdgeUse {
  int lo, hi;    // vertex indices, lo < hi
  int face;
  bool forward;  // the face runs lo → hi
  bool operator<(const EdgeUse& o) const {
    return lo != o.lo ? lo < o.lo : hi != o.hi ? hi < o.hi : face < o.face;
  }
};

// Refuses out-of-range indices and degenerate faces (repeated or exactly collinear corners):
// PMP and Mesh_3 require none.
void check_faces(const Mesh& mesh, const std::string& name) {
  const int nf = int(mesh.num_faces());
  const int nv = int(mesh.num_vertices());
  const auto& V = mesh.V;
  const auto& F = mesh.F;
  if (nf == 0) throw InputError("surface " + name + " has no faces; give a closed triangle surface");
  if (mesh.V.size() % 3 != 0 || mesh.F.size() % 3 != 0)
    throw InputError("surface " + name + ": V and F must hold 3 entries per vertex and face");
  for (int i = 0; i < 3 * nf; ++i)
    if (F[i] < 0 || F[i] >= nv)
      throw InputError("surface " + name + ": face " + std::to_string(i / 3) + " refers to vertex " +
                       std::to_string(F[i]) + " of " + std::to_string(nv) + "; fix the face list");

  int degenerate = 0, first_degenerate = -1;
  for (int f = 0; f < nf; ++f) {
    const int* t = &F[3 * f];
    const bool bad = t[0] == t[1] || t[1] == t[2] || t[2] == t[0] ||
                     CGAL::collinear(Point(V[3 * t[0]], V[3 * t[0] + 1], V[3 * t[0] + 2]),
                                     Point(V[3 * t[1]], V[3 * t[1] + 1], V[3 * t[1] + 2]),
                                     Point(V[3 * t[2]], V[3 * t[2] + 1], V[3 * t[2] + 2]));
    if (bad && degenerate++ == 0) first_degenerate = f;
  }
  if (degenerate > 0)
    throw InputError("surface " + name + " has " + std::to_string(degenerate) +
                     " zero-area faces, e.g. face " + std::to_string(first_degenerate) + " near " +
                     where(&V[3 * F[3 * first_degenerate]]) +
                     ": remove them (read_surface does; or MeshLab's 'Remove Zero Area Faces')");
}

// Face adjacency across the undirected edges, and the fans of faces around each vertex.
struct EdgeAdjacency {
  // neighbour[3f + c]: face across the edge that starts at corner c, and whether both faces
  // run that edge the same way (inconsistent orientation).
  std::vector<int> neighbour;
  std::vector<char> same_way;
  UnionFind corners;  // corners of one vertex joined across shared edges → fans
};

// Builds the adjacency from the edge uses grouped by undirected edge; refuses border edges
// (open surface) and edges shared by more than two faces.
EdgeAdjacency edge_adjacency(const Mesh& mesh, const std::string& name) {
  const int nf = int(mesh.num_faces());
  const auto& V = mesh.V;
  const auto& F = mesh.F;
  std::vector<EdgeUse> uses;
  uses.reserve(3 * nf);
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      const int u = F[3 * f + c], w = F[3 * f + (c + 1) % 3];
      uses.push_back({std::min(u, w), std::max(u, w), f, u < w});
    }
  std::sort(uses.begin(), uses.end());
  int border = 0, nonmanifold = 0;
  std::size_t first_border = 0, first_nonmanifold = 0;
  EdgeAdjacency adj{std::vector<int>(3 * nf, -1), std::vector<char>(3 * nf, 0), UnionFind(3 * nf)};
  auto corner_of = [&](int f, int lo, int hi) {
    for (int c = 0; c < 3; ++c) {
      const int u = F[3 * f + c], w = F[3 * f + (c + 1) % 3];
      if (std::min(u, w) == lo && std::max(u, w) == hi) return c;
    }
    return -1;
  };
  auto corner_at = [&](int f, int v) {
    for (int c = 0; c < 3; ++c)
      if (F[3 * f + c] == v) return 3 * f + c;
    return -1;
  };
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    if (j - i == 1) {
      if (border++ == 0) first_border = i;
    } else if (j - i > 2) {
      if (nonmanifold++ == 0) first_nonmanifold = i;
    } else {
      const EdgeUse &a = uses[i], &b = uses[i + 1];
      const int ca = corner_of(a.face, a.lo, a.hi), cb = corner_of(b.face, b.lo, b.hi);
      adj.neighbour[3 * a.face + ca] = b.face;
      adj.neighbour[3 * b.face + cb] = a.face;
      adj.same_way[3 * a.face + ca] = adj.same_way[3 * b.face + cb] = a.forward == b.forward;
      adj.corners.unite(corner_at(a.face, a.lo), corner_at(b.face, a.lo));
      adj.corners.unite(corner_at(a.face, a.hi), corner_at(b.face, a.hi));
    }
    i = j;
  }
  if (border > 0) {
    const EdgeUse& e = uses[first_border];
    throw InputError("surface " + name + " is open: it has " + std::to_string(border) +
                     " border edges, e.g. near " + where_mid(&V[3 * e.lo], &V[3 * e.hi]) +
                     ": close the holes, e.g. with MeshLab's 'Close Holes'");
  }
  if (nonmanifold > 0) {
    const EdgeUse& e = uses[first_nonmanifold];
    throw InputError("surface " + name + " is non-manifold: " + std::to_string(nonmanifold) +
                     " edges are shared by more than two faces, e.g. near " +
                     where_mid(&V[3 * e.lo], &V[3 * e.hi]) +
                     ": remove duplicate faces and split touching parts (MeshLab 'Repair "
                     "non Manifold Edges')");
  }
  return adj;
}

// A vertex whose faces form more than one fan is pinched (two surfaces touch there).
void check_fans(const Mesh& mesh, UnionFind& corners, const std::string& name) {
  const int nf = int(mesh.num_faces());
  const int nv = int(mesh.num_vertices());
  const auto& V = mesh.V;
  const auto& F = mesh.F;
  std::vector<int> fan_root(nv, -1);
  int pinched = 0, first_pinched = -1;
  for (int k = 0; k < 3 * nf; ++k) {
    const int v = F[k], r = corners.find(k);
    if (fan_root[v] < 0) {
      fan_root[v] = r;
    } else if (fan_root[v] != r && fan_root[v] != -2) {
      fan_root[v] = -2;
      if (pinched++ == 0) first_pinched = v;
    }
  }
  if (pinched > 0)
    throw InputError("surface " + name + " is non-manifold: " + std::to_string(pinched) +
                     " vertices are shared by separate fans of faces, e.g. at " +
                     where(&V[3 * first_pinched]) +
                     ": split the surfaces that touch there (MeshLab 'Repair non Manifold "
                     "Vertices')");
}

// What orient_consistently found.
struct Orientation {
  int components = 0;        // connected components (1: more are refused)
  int reoriented_faces = 0;  // faces reversed to agree with face 0
};

// Consistent orientation by breadth-first search from face 0 of each component; refuses a
// non-orientable surface and several components, then reverses the faces that disagree.
Orientation orient_consistently(Mesh& mesh, const EdgeAdjacency& adj, const std::string& name) {
  const int nf = int(mesh.num_faces());
  const auto& V = mesh.V;
  auto& F = mesh.F;
  Orientation out;
  std::vector<signed char> flip(nf, -1);
  int& components = out.components;
  for (int seed = 0; seed < nf; ++seed) {
    if (flip[seed] >= 0) continue;
    ++components;
    flip[seed] = 0;
    std::deque<int> queue{seed};
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop_front();
      for (int c = 0; c < 3; ++c) {
        const int g = adj.neighbour[3 * f + c];
        const signed char want = static_cast<signed char>(flip[f] ^ adj.same_way[3 * f + c]);
        if (flip[g] < 0) {
          flip[g] = want;
          queue.push_back(g);
        } else if (flip[g] != want) {
          throw InputError("surface " + name +
                           " is not orientable (Moebius-like), e.g. near " +
                           where(&V[3 * F[3 * f]]) + ": it cannot bound a solid; rebuild it");
        }
      }
    }
  }
  if (components > 1)
    throw InputError("surface " + name + " consists of " + std::to_string(components) +
                     " separate closed surfaces; give one particle per surface (split them, "
                     "e.g. with MeshLab's 'Split in Connected Components')");
  for (int f = 0; f < nf; ++f)
    if (flip[f]) {
      std::swap(F[3 * f + 1], F[3 * f + 2]);
      ++out.reoriented_faces;
    }
  return out;
}

// The surface as a CGAL mesh for the geometric checks; face i of sm is face i of mesh.
struct CgalSurface {
  std::vector<Point> points;
  SurfaceMesh sm;
};

CgalSurface cgal_surface(const Mesh& mesh, const std::string& name) {
  const int nf = int(mesh.num_faces());
  const int nv = int(mesh.num_vertices());
  const auto& V = mesh.V;
  const auto& F = mesh.F;
  CgalSurface s;
  s.points.resize(nv);
  for (int v = 0; v < nv; ++v) s.points[v] = Point(V[3 * v], V[3 * v + 1], V[3 * v + 2]);
  std::vector<std::array<int, 3>> polygons(nf);
  for (int f = 0; f < nf; ++f) polygons[f] = {F[3 * f], F[3 * f + 1], F[3 * f + 2]};
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons))
    throw InputError("surface " + name + " cannot be turned into a polygon mesh (CGAL); repair it");
  PMP::polygon_soup_to_polygon_mesh(s.points, polygons, s.sm);
  return s;
}

// Refuses a self-intersecting surface, naming the first pair of faces found and where they meet.
void check_self_intersections(const Mesh& mesh, const CgalSurface& surface, const std::string& name) {
  if (!PMP::does_self_intersect(surface.sm)) return;
  const auto& F = mesh.F;
  const auto& points = surface.points;
  std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
  PMP::self_intersections(surface.sm, std::back_inserter(pairs));
  std::string detail;
  if (!pairs.empty()) {
    const int fa = int(pairs.front().first), fb = int(pairs.front().second);
    auto tri = [&](int f) {
      return K::Triangle_3(points[F[3 * f]], points[F[3 * f + 1]], points[F[3 * f + 2]]);
    };
    // Locate the meeting: centroid of the intersection's points, else of face A.
    double at[3] = {0, 0, 0};
    int n = 0;
    auto add = [&](const Point& p) {
      at[0] += p.x(), at[1] += p.y(), at[2] += p.z();
      ++n;
    };
    if (auto x = CGAL::intersection(tri(fa), tri(fb))) {
      if (const Point* p = boost::get<Point>(&*x)) add(*p);
      else if (const K::Segment_3* s = boost::get<K::Segment_3>(&*x)) add(s->source()), add(s->target());
      else if (const K::Triangle_3* t = boost::get<K::Triangle_3>(&*x)) for (int k = 0; k < 3; ++k) add(t->vertex(k));
      else if (const auto* ps = boost::get<std::vector<Point>>(&*x)) for (const auto& p : *ps) add(p);
    }
    if (n == 0)
      for (int k = 0; k < 3; ++k) add(points[F[3 * fa + k]]);
    for (double& c : at) c /= n;
    detail = ", e.g. faces " + std::to_string(fa) + " and " + std::to_string(fb) + " near " + where(at);
  }
  throw InputError("surface " + name + " intersects itself (" + std::to_string(pairs.size()) +
                   " face pairs" + detail +
                   "): repair it, e.g. MeshLab 'Select Self Intersecting Faces' then remesh, or "
                   "CGAL's autorefine");
}

}  // namespace

SurfaceReport validate_surface(Mesh& mesh, const std::string& name) {
  check_faces(mesh, name);
  EdgeAdjacency adj = edge_adjacency(mesh, name);
  check_fans(mesh, adj.corners, name);
  const Orientation orientation = orient_consistently(mesh, adj, name);
  const CgalSurface surface = cgal_surface(mesh, name);
  check_self_intersections(mesh, surface, name);

  const int nf = int(mesh.num_faces());
  const int nv = int(mesh.num_vertices());
  auto& F = mesh.F;
  SurfaceReport report;
  report.reoriented_faces = orientation.reoriented_faces;
  double volume = PMP::volume(surface.sm);
  if (!(volume != 0.0))
    throw InputError("surface " + name + " encloses zero volume; give a closed surface of a solid");
  if (volume < 0) {
    for (int f = 0; f < nf; ++f) std::swap(F[3 * f + 1], F[3 * f + 2]);
    volume = -volume;
    report.flipped = true;
  }
  report.faces = nf;
  std::vector<char> used(nv, 0);
  for (int v : F) used[v] = 1;
  report.vertices = int(std::count(used.begin(), used.end(), 1));
  report.volume = volume;
  report.area = PMP::area(surface.sm);
  report.components = orientation.components;
  return report;
}

}  // namespace geom
