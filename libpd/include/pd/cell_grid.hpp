#pragma once
/// @file cell_grid.hpp
/// The one cell grid of libpd: points binned in cubic cells, so that the points near a
/// position are found by looking at 27 cells instead of at all points. Used by the neighbour
/// (bond family) search, the contact's candidate search, the touching-bodies test, the
/// packing's overlap test of a trial position and the thinning of a surface to a spacing.
///
/// A query visits every point of the 27 cells around a position: a superset of the points
/// within `reach` of it. The callers apply their own distance test and either sort what they
/// keep or only ask whether anything is there, so nothing they compute depends on the order
/// in which the grid hands out the candidates.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace pd {

class CellGrid {
 public:
  /// An empty grid over the box [lo, hi] for queries that reach at most `reach`.
  ///
  /// The cell edge is `reach`, grown by 1.5× until the box holds at most max(8·expected, 2²⁰)
  /// cells (a few points in a large box would otherwise need a huge table). Positions outside
  /// the box go to its boundary cells: clamping the cell coordinates never moves two cells
  /// further apart, so the 27 cells around a query still hold every point within reach (only
  /// the boundary cells get fuller). A reach ≤ 0 gives one cell: every query visits every point.
  /// @param[in] lo, hi    box corners [m] (hi ≥ lo in each coordinate)
  /// @param[in] reach     the largest distance a query asks about [m]
  /// @param[in] expected  about how many points will be inserted
  CellGrid(const std::array<double, 3>& lo, const std::array<double, 3>& hi, double reach, std::size_t expected)
      : lo_(lo) {
    if (!(reach > 0) || !std::isfinite(reach)) {
      cell_ = std::numeric_limits<double>::infinity();
      dim_ = {1, 1, 1};
    } else {
      cell_ = reach;
      const double max_cells = std::max(8.0 * static_cast<double>(expected), 1048576.0);
      for (;;) {
        double total = 1;
        for (int c = 0; c < 3; ++c) {
          const double span = std::max(0.0, hi[c] - lo[c]);
          dim_[c] = static_cast<std::int64_t>(std::floor(span / cell_)) + 1;
          total *= static_cast<double>(dim_[c]);
        }
        if (total <= max_cells) break;
        cell_ *= 1.5;
      }
    }
    head_.assign(static_cast<std::size_t>(dim_[0] * dim_[1] * dim_[2]), kNone);
  }

  /// All points of y, or those of `subset`, binned in a grid over their bounding box.
  /// @param[in] y       #N×3 positions [m], finite
  /// @param[in] reach   the largest distance a query asks about [m]
  /// @param[in] subset  the points to bin, or null: all of them
  static CellGrid of_points(std::span<const double> y, double reach, const std::vector<std::uint32_t>* subset = nullptr) {
    const std::size_t n = subset ? subset->size() : y.size() / 3;
    auto point = [&](std::size_t u) { return subset ? (*subset)[u] : static_cast<std::uint32_t>(u); };
    std::array<double, 3> lo{}, hi{};
    for (int c = 0; c < 3; ++c) {
      lo[c] = n ? std::numeric_limits<double>::infinity() : 0.0;
      hi[c] = n ? -std::numeric_limits<double>::infinity() : 0.0;
    }
    for (std::size_t u = 0; u < n; ++u)
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], y[3 * point(u) + c]);
        hi[c] = std::max(hi[c], y[3 * point(u) + c]);
      }
    CellGrid grid(lo, hi, reach, n);
    // Inserted last to first: each cell's list then runs in ascending point order.
    for (std::size_t u = n; u-- > 0;) grid.insert(point(u), &y[3 * point(u)]);
    return grid;
  }

  /// Bins point `id` at position q (an id is inserted once).
  void insert(std::uint32_t id, const double* q) {
    if (next_.size() <= id) next_.resize(static_cast<std::size_t>(id) + 1, kNone);
    std::uint32_t& head = head_[cell_index(q)];
    next_[id] = head;
    head = id;
  }

  /// Calls visit(id) for every point in the 27 cells around q.
  template <class F>
  void around(const double* q, F&& visit) const {
    any_around(q, [&](std::uint32_t id) {
      visit(id);
      return false;
    });
  }

  /// Whether hit(id) is true for some point in the 27 cells around q (stops at the first).
  template <class F>
  bool any_around(const double* q, F&& hit) const {
    std::int64_t c[3];
    for (int d = 0; d < 3; ++d) c[d] = coordinate(q, d);
    for (std::int64_t z = std::max<std::int64_t>(c[2] - 1, 0); z <= std::min(c[2] + 1, dim_[2] - 1); ++z)
      for (std::int64_t y = std::max<std::int64_t>(c[1] - 1, 0); y <= std::min(c[1] + 1, dim_[1] - 1); ++y)
        for (std::int64_t x = std::max<std::int64_t>(c[0] - 1, 0); x <= std::min(c[0] + 1, dim_[0] - 1); ++x)
          for (std::uint32_t id = head_[static_cast<std::size_t>((z * dim_[1] + y) * dim_[0] + x)]; id != kNone;
               id = next_[id])
            if (hit(id)) return true;
    return false;
  }

  /// The cell edge [m]: ≥ the reach asked for.
  double cell() const { return cell_; }

 private:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  // The clamped cell coordinate of q along d (NaN goes to cell 0).
  std::int64_t coordinate(const double* q, int d) const {
    const double v = std::floor((q[d] - lo_[d]) / cell_);
    if (!(v > 0)) return 0;
    return v >= static_cast<double>(dim_[d] - 1) ? dim_[d] - 1 : static_cast<std::int64_t>(v);
  }
  std::size_t cell_index(const double* q) const {
    return static_cast<std::size_t>((coordinate(q, 2) * dim_[1] + coordinate(q, 1)) * dim_[0] + coordinate(q, 0));
  }

  std::array<double, 3> lo_;
  double cell_;
  std::array<std::int64_t, 3> dim_{};
  std::vector<std::uint32_t> head_;  // #cells: the last point inserted into each cell, or kNone
  std::vector<std::uint32_t> next_;  // per id: the point inserted into its cell before it, or kNone
};

}  // namespace pd
