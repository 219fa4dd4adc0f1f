#pragma once
/// @file boolean_subtract.hpp
#include <memory>
#include <vector>

#include "geom/mesh.hpp"

namespace geom {

/// Subtracts a fixed set of closed surfaces (the rocks) from many others (the cement
/// pieces), each locally: subtract(a) takes only the cutters whose bounding box meets a's,
/// sorts them into layers of mutually disjoint surfaces (greedy, in index order), and
/// removes each layer — its cutters concatenated into one multi-shell surface — with one
/// mesh_boolean (rounded to doubles in between). Which cutters meet each other (boxes
/// overlap and CGAL do_intersect, exact predicates, with the bounded-side test: rocks of a
/// packing in contact, pressed a little into each other) is found once, here. Rocks that
/// do not overlap make one layer, whatever their number.
class Subtractor {
 public:
  /// @param[in] cutters closed, outward, self-intersection-free surfaces [m] (copied)
  explicit Subtractor(const std::vector<Mesh>& cutters);
  ~Subtractor();
  Subtractor(const Subtractor&) = delete;
  Subtractor& operator=(const Subtractor&) = delete;

  /// a ∖ (∪ cutters). Thread-safe (const): call it for several surfaces at once.
  /// @param[in]  a       closed surface [m]
  /// @param[out] touched optional: indices of the cutters whose box met a's (sorted)
  /// @return the difference, possibly several shells, possibly empty
  /// @throws std::runtime_error as mesh_boolean
  Mesh subtract(const Mesh& a, std::vector<int>* touched = nullptr) const;

  /// Number of cutters that meet another one.
  int overlapping() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace geom
