#pragma once
// Internal to libgeom: conversion between geom::Mesh (doubles) and CGAL Surface_mesh with
// the exact-constructions kernel, for the Boolean operations (boolean*.cpp).
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <vector>

#include "geom/mesh.hpp"

namespace geom::detail {

using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactMesh = CGAL::Surface_mesh<ExactKernel::Point_3>;

inline ExactMesh to_exact(const Mesh& m) {
  ExactMesh s;
  s.reserve(m.num_vertices(), 3 * m.num_faces() / 2, m.num_faces());
  std::vector<ExactMesh::Vertex_index> v(m.num_vertices());
  for (std::size_t i = 0; i < m.num_vertices(); ++i)
    v[i] = s.add_vertex(ExactKernel::Point_3(m.V[3 * i], m.V[3 * i + 1], m.V[3 * i + 2]));
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    s.add_face(v[m.F[3 * f]], v[m.F[3 * f + 1]], v[m.F[3 * f + 2]]);
  return s;
}

// Rounds every vertex to the nearest double (DESIGN §1: round back between steps, so that
// the exact numbers do not grow along a chain of operations).
inline Mesh from_exact(const ExactMesh& s) {
  Mesh m;
  m.V.reserve(3 * s.number_of_vertices());
  m.F.reserve(3 * s.number_of_faces());
  std::vector<int> id(s.num_vertices(), -1);
  int k = 0;
  for (auto v : s.vertices()) {
    id[v.idx()] = k++;
    const auto& p = s.point(v);
    m.V.push_back(CGAL::to_double(p.x()));
    m.V.push_back(CGAL::to_double(p.y()));
    m.V.push_back(CGAL::to_double(p.z()));
  }
  for (auto f : s.faces())
    for (auto h : CGAL::halfedges_around_face(s.halfedge(f), s)) m.F.push_back(id[s.target(h).idx()]);
  return m;
}

}  // namespace geom::detail
