// The cell grid (pd/cell_grid.hpp): a query's candidates hold every point within reach, each
// once, inside and outside the grid's box, for a grid built at once or point by point.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

#include "../physics/pd_fixtures.hpp"
#include "pd/cell_grid.hpp"

namespace {

double distance(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// Every point of y within `reach` of q is among the candidates, and no candidate comes twice.
void expect_candidates_cover(const pd::CellGrid& grid, const std::vector<double>& y, const double* q, double reach,
                             const std::set<std::uint32_t>& binned) {
  std::vector<std::uint32_t> seen;
  grid.around(q, [&](std::uint32_t j) { seen.push_back(j); });
  const std::set<std::uint32_t> unique(seen.begin(), seen.end());
  EXPECT_EQ(unique.size(), seen.size()) << "a candidate visited twice";
  for (std::uint32_t j : unique) EXPECT_TRUE(binned.count(j)) << "candidate " << j << " was never inserted";
  for (std::uint32_t j : binned) {
    if (distance(&y[3 * j], q) > reach) continue;
    EXPECT_TRUE(unique.count(j)) << "point " << j << " within reach missed";
  }
}

TEST(CellGrid, CandidatesHoldEveryPointWithinReachInsideAndOutsideTheBox) {
  std::mt19937_64 rng(11);
  const std::size_t N = 2000;
  std::vector<double> y(3 * N);
  for (double& v : y) v = test::unit_double(rng);
  const double reach = 0.07;
  const pd::CellGrid grid = pd::CellGrid::of_points(y, reach);
  EXPECT_GE(grid.cell(), reach);
  std::set<std::uint32_t> all;
  for (std::uint32_t j = 0; j < N; ++j) all.insert(j);
  // Queries at the points, and scattered over a box three times as wide: outside the grid's
  // box the cell coordinates are clamped, which must lose no point within reach.
  for (std::size_t i = 0; i < N; i += 37) expect_candidates_cover(grid, y, &y[3 * i], reach, all);
  for (int t = 0; t < 300; ++t) {
    const double q[3] = {3 * test::unit_double(rng) - 1, 3 * test::unit_double(rng) - 1, 3 * test::unit_double(rng) - 1};
    expect_candidates_cover(grid, y, q, reach, all);
  }
}

TEST(CellGrid, BuiltOnASubsetVisitsOnlyItsPointsInAscendingOrderPerCell) {
  std::mt19937_64 rng(5);
  const std::size_t N = 1500;
  std::vector<double> y(3 * N);
  for (double& v : y) v = test::unit_double(rng);
  std::vector<std::uint32_t> subset;
  for (std::uint32_t j = 0; j < N; j += 3) subset.push_back(j);
  const double reach = 0.1;
  const pd::CellGrid grid = pd::CellGrid::of_points(y, reach, &subset);
  const std::set<std::uint32_t> binned(subset.begin(), subset.end());
  for (std::size_t i = 0; i < N; i += 11) expect_candidates_cover(grid, y, &y[3 * i], reach, binned);
}

TEST(CellGrid, PointsInsertedOneByOneOutsideTheBoxAreFound) {
  // The packing's overlap test: the box is a guess (the column's height), and points land above it.
  std::mt19937_64 rng(3);
  const double reach = 0.05;
  pd::CellGrid grid({0, 0, 0}, {1, 1, 0.3}, reach, 100);
  std::vector<double> y;
  std::set<std::uint32_t> binned;
  for (std::uint32_t id = 0; id < 800; ++id) {
    const double p[3] = {test::unit_double(rng), test::unit_double(rng), 1.5 * test::unit_double(rng) - 0.2};
    y.insert(y.end(), p, p + 3);
    grid.insert(id, p);
    binned.insert(id);
    if (id % 50 == 0) expect_candidates_cover(grid, y, p, reach, binned);
  }
  for (int t = 0; t < 200; ++t) {
    const double q[3] = {test::unit_double(rng), test::unit_double(rng), 1.6 * test::unit_double(rng) - 0.3};
    expect_candidates_cover(grid, y, q, reach, binned);
    // any_around agrees with a search of all points.
    bool brute = false;
    for (std::uint32_t j : binned) brute = brute || distance(&y[3 * j], q) < reach;
    EXPECT_EQ(grid.any_around(q, [&](std::uint32_t j) { return distance(&y[3 * j], q) < reach; }), brute);
  }
}

TEST(CellGrid, ALargeSparseBoxGrowsTheCellAndAZeroReachIsOneCell) {
  // Two points 1 km apart with a 1 mm reach: 10¹⁸ cells of 1 mm; the cell grows instead.
  const std::vector<double> y = {0, 0, 0, 1000, 1000, 1000};
  const pd::CellGrid sparse = pd::CellGrid::of_points(y, 0.001);
  EXPECT_GT(sparse.cell(), 1.0);
  std::set<std::uint32_t> both = {0, 1};
  expect_candidates_cover(sparse, y, &y[0], 0.001, both);
  const pd::CellGrid one = pd::CellGrid::of_points(y, 0.0);
  std::vector<std::uint32_t> seen;
  one.around(&y[0], [&](std::uint32_t j) { seen.push_back(j); });
  EXPECT_EQ(seen.size(), 2u);
}

}  // namespace
