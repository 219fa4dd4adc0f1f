#pragma once
/// @file touching_bodies.hpp
#include <vector>

#include "pd/model.hpp"

namespace pd {

/// Pairs of distinct bodies (a < b) that have points within touching distance:
/// |x_i − x_j| ≤ factor · (r_i + r_j), found with the cell grid (pd/cell_grid.hpp).
/// @param[in] points  material points (x, radius, body)
/// @param[in] factor  tolerance on touching, ≥ 1 (1.05: 5 % slack for discretisation)
/// @return #P×2 body indices, sorted lexicographically
std::vector<int> touching_bodies(const Points& points, double factor = 1.05);

}  // namespace pd
