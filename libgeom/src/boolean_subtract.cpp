#include "geom/boolean_subtract.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/intersection.h>
#include <CGAL/Surface_mesh.h>

#include "boolean_util.hpp"
#include <algorithm>

#include "geom/boolean.hpp"

namespace geom {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<K::Point_3>;

SurfaceMesh to_cgal(const Mesh& m) {
  SurfaceMesh s;
  std::vector<SurfaceMesh::Vertex_index> v(m.num_vertices());
  for (std::size_t i = 0; i < m.num_vertices(); ++i)
    v[i] = s.add_vertex(K::Point_3(m.V[3 * i], m.V[3 * i + 1], m.V[3 * i + 2]));
  for (std::size_t f = 0; f < m.num_faces(); ++f) s.add_face(v[m.F[3 * f]], v[m.F[3 * f + 1]], v[m.F[3 * f + 2]]);
  return s;
}

}  // namespace

struct Subtractor::Impl {
  std::vector<Mesh> cutters;
  std::vector<detail::Box> box;
  std::vector<std::vector<int>> overlaps;  // per cutter, the cutters it meets (sorted)
};

Subtractor::Subtractor(const std::vector<Mesh>& cutters) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.cutters = cutters;
  const int n = static_cast<int>(cutters.size());
  m.box.resize(n);
  for (int i = 0; i < n; ++i) m.box[i] = detail::box_of(cutters[i]);
  // Which cutters meet (boxes overlap and CGAL do_intersect, exact predicates, with the
  // bounded-side test): rocks of a packing in contact, pressed a little into each other.
  std::vector<std::pair<int, int>> near;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (cutters[i].num_faces() && cutters[j].num_faces() && m.box[i].near(m.box[j])) near.emplace_back(i, j);
  std::vector<SurfaceMesh> cgal(n);
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i) cgal[i] = to_cgal(cutters[i]);
  std::vector<char> hit(near.size(), 0);
#pragma omp parallel for schedule(dynamic, 8)
  for (std::size_t k = 0; k < near.size(); ++k)
    hit[k] = CGAL::Polygon_mesh_processing::do_intersect(cgal[near[k].first], cgal[near[k].second],
                                                         CGAL::parameters::do_overlap_test_of_bounded_sides(true));
  m.overlaps.resize(n);
  for (std::size_t k = 0; k < near.size(); ++k)
    if (hit[k]) m.overlaps[near[k].first].push_back(near[k].second), m.overlaps[near[k].second].push_back(near[k].first);
  for (auto& o : m.overlaps) std::sort(o.begin(), o.end());
}

Subtractor::~Subtractor() = default;

int Subtractor::overlapping() const {
  int k = 0;
  for (const auto& o : impl_->overlaps) k += !o.empty();
  return k;
}

Mesh Subtractor::subtract(const Mesh& a, std::vector<int>* touched) const {
  const Impl& m = *impl_;
  if (touched) touched->clear();
  if (a.num_faces() == 0) return {};
  const detail::Box ab = detail::box_of(a);
  // The cutters near a, in layers of mutually disjoint ones (greedy, in index order).
  std::vector<int> layer(m.cutters.size(), -1);
  std::vector<Mesh> cut;
  for (std::size_t k = 0; k < m.cutters.size(); ++k) {
    if (m.cutters[k].num_faces() == 0 || !m.box[k].near(ab)) continue;
    if (touched) touched->push_back(int(k));
    std::vector<char> taken(cut.size(), 0);
    for (int j : m.overlaps[k])
      if (layer[j] >= 0) taken[layer[j]] = 1;
    int l = 0;
    while (l < int(taken.size()) && taken[l]) ++l;
    if (l == int(cut.size())) cut.emplace_back();
    layer[k] = l;
    detail::append(cut[l], m.cutters[k]);
  }
  Mesh out = a;
  for (const Mesh& c : cut) {
    out = mesh_boolean(out, c, BooleanOp::subtract);
    if (out.num_faces() == 0) break;
  }
  return out;
}

}  // namespace geom
