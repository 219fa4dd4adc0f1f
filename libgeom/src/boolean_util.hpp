#pragma once
// Internal to libgeom: bounding boxes and concatenation of meshes, for the Boolean helpers
// and the cement geometry.
#include <algorithm>
#include <array>
#include <limits>
#include <vector>

#include "geom/mesh.hpp"

namespace geom::detail {

struct Box {
  std::array<double, 3> lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::infinity()};
  std::array<double, 3> hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()};
  void add(const double* p) {
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], p[d]), hi[d] = std::max(hi[d], p[d]);
  }
  void add(const Box& b) {
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], b.lo[d]), hi[d] = std::max(hi[d], b.hi[d]);
  }
  bool empty() const { return lo[0] > hi[0]; }
  /// Boxes closer than `margin` (or overlapping).
  bool near(const Box& b, double margin = 0) const {
    for (int d = 0; d < 3; ++d)
      if (lo[d] > b.hi[d] + margin || b.lo[d] > hi[d] + margin) return false;
    return true;
  }
  bool contains(const double* p, double margin = 0) const {
    for (int d = 0; d < 3; ++d)
      if (p[d] < lo[d] - margin || p[d] > hi[d] + margin) return false;
    return true;
  }
};

inline Box box_of(const Mesh& m) {
  Box b;
  for (std::size_t v = 0; v < m.num_vertices(); ++v) b.add(&m.V[3 * v]);
  return b;
}

/// Appends the vertices and faces of `b` to `a` (disjoint shells side by side).
inline void append(Mesh& a, const Mesh& b) {
  const int offset = static_cast<int>(a.num_vertices());
  a.V.insert(a.V.end(), b.V.begin(), b.V.end());
  a.F.reserve(a.F.size() + b.F.size());
  for (int f : b.F) a.F.push_back(f + offset);
}

}  // namespace geom::detail
