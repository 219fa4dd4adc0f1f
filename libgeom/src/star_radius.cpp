#include "geom/star_radius.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "geom/error.hpp"
#include "geom/icosphere.hpp"
#include "triangle_geometry.hpp"

namespace geom {

namespace {

constexpr int kMaxLevel = 5;

// Face lists of icosphere levels 0..kMaxLevel, made once (thread-safe static init).
const std::array<std::vector<int>, kMaxLevel + 1>& icosphere_faces() {
  static const std::array<std::vector<int>, kMaxLevel + 1> faces = [] {
    std::array<std::vector<int>, kMaxLevel + 1> f;
    for (int l = 0; l <= kMaxLevel; ++l) f[l] = icosphere(l).F;
    return f;
  }();
  return faces;
}

}  // namespace

StarRadius::StarRadius(const Mesh& mesh, const std::array<double, 3>& centre) : centre_(centre) {
  const auto& faces = icosphere_faces();
  int level = -1;
  for (int l = 0; l <= kMaxLevel; ++l)
    if (faces[l].size() == mesh.F.size() && faces[l] == mesh.F) level = l;
  if (level < 0)
    throw InputError("StarRadius: the mesh's " + std::to_string(mesh.num_faces()) +
                     " faces are not those of an icosphere of level 0.." + std::to_string(kMaxLevel) +
                     "; build it from icosphere() (e.g. generate_rocks) without reordering");
  const std::size_t nv = mesh.num_vertices();
  V_.resize(3 * nv);
  dir_.resize(3 * nv);
  for (std::size_t i = 0; i < nv; ++i) {
    for (int d = 0; d < 3; ++d) V_[3 * i + d] = mesh.V[3 * i + d] - centre_[d];
    const double r = tri::norm(&V_[3 * i]);
    if (!(r > 0))
      throw InputError("StarRadius: vertex " + std::to_string(i) + " lies at the centre; the "
                       "mesh is not star-shaped about it");
    max_radius_ = std::max(max_radius_, r);
    for (int d = 0; d < 3; ++d) dir_[3 * i + d] = V_[3 * i + d] / r;
  }
  for (int l = 0; l <= level; ++l) {
    F_.push_back(&faces[l]);
    const std::vector<int>& F = faces[l];
    std::vector<double> e(3 * F.size());
    for (std::size_t f = 0; f < F.size() / 3; ++f)
      for (int k = 0; k < 3; ++k)
        tri::cross(&dir_[3 * F[3 * f + k]], &dir_[3 * F[3 * f + (k + 1) % 3]], &e[9 * f + 3 * k]);
    edge_.push_back(std::move(e));
  }
  const std::vector<int>& F = faces[level];
  normal_.resize(F.size());
  for (std::size_t f = 0; f < F.size() / 3; ++f) {
    const double* a = &V_[3 * F[3 * f]];
    double ab[3], ac[3];
    tri::sub(&V_[3 * F[3 * f + 1]], a, ab), tri::sub(&V_[3 * F[3 * f + 2]], a, ac);
    tri::cross(ab, ac, &normal_[3 * f]);
  }
}

double StarRadius::radius(const double d[3]) const {
  // The cone of a face holds d when d lies on the inner side of its three edge planes
  // (n·d ≥ 0 for the planes' normals, edge_). A child whose three tests pass is taken at
  // once; otherwise the one whose smallest test is largest (d on an edge to within rounding,
  // where either neighbour gives the same radius).
  auto pick = [&](int level, int first, int count) {
    const double* n = &edge_[level][9 * first];
    int face = first;
    double best = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < count; ++k, n += 9) {
      const double s = std::min({tri::dot(n, d), tri::dot(n + 3, d), tri::dot(n + 6, d)});
      if (s >= 0) return first + k;
      if (s > best) best = s, face = first + k;
    }
    return face;
  };
  int face = pick(0, 0, 20);
  for (std::size_t l = 1; l < edge_.size(); ++l) face = pick(int(l), 4 * face, 4);
  const std::vector<int>& F = *F_.back();
  const double* a = &V_[3 * F[3 * face]];
  const double* n = &normal_[3 * face];
  // Ray t·d/|d| meets the plane n·x = n·a at t = (n·a) |d| / (n·d).
  return tri::dot(n, a) * tri::norm(d) / tri::dot(n, d);
}

double StarRadius::gauge(const double p[3]) const {
  const double q[3] = {p[0] - centre_[0], p[1] - centre_[1], p[2] - centre_[2]};
  const double r = tri::norm(q);
  if (r == 0) return 0;
  return r / radius(q);
}

}  // namespace geom
