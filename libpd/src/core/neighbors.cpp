#include "pd/neighbors.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <string>

#include "geom/error.hpp"
#include "pd/cell_grid.hpp"

namespace pd {

namespace {

// Points per work chunk. Fixed (not derived from the thread count) so that the work split,
// and with it any order of results, never depends on the number of threads.
constexpr std::size_t kChunk = 512;

// The number of points N of x (#N×3), after checking x and the search radius.
std::size_t checked_size(std::span<const double> x, double radius) {
  if (x.size() % 3 != 0)
    throw geom::InputError("find_neighbors: positions have " + std::to_string(x.size()) +
                           " values, not a multiple of 3 (#N×3 expected)");
  const std::size_t N = x.size() / 3;
  if (N >= std::numeric_limits<std::uint32_t>::max())
    throw geom::InputError("find_neighbors: " + std::to_string(N) +
                           " points exceed the 32-bit neighbour index: split the model");
  if (!(radius > 0) || !std::isfinite(radius))
    throw geom::InputError("find_neighbors: search radius " + std::to_string(radius) +
                           " m must be positive and finite");
  return N;
}

// Mirrors the upper halves (chunk_j: each chunk's j > i in (i, j) order, upper_count: #N
// entries of each i) into the full symmetric CSR of out (offset sized #N+1, zero); frees
// the chunks. Walking i upwards, all entries (k, i) with k < i are placed before i's own
// upper entries, so every row comes out ascending.
void mirror_upper(std::vector<std::vector<std::uint32_t>>& chunk_j, const std::vector<std::uint32_t>& upper_count,
                  NeighborList& out) {
  const std::size_t N = upper_count.size(), nchunk = chunk_j.size();
  std::vector<std::uint64_t> degree(upper_count.begin(), upper_count.end());
  for (const auto& js : chunk_j)
    for (std::uint32_t j : js) ++degree[j];
  for (std::size_t i = 0; i < N; ++i) out.offset[i + 1] = out.offset[i] + degree[i];
  out.neighbor.resize(out.offset[N]);
  std::vector<std::uint64_t> pos(out.offset.begin(), out.offset.end() - 1);
  std::size_t i = 0;
  for (std::size_t ch = 0; ch < nchunk; ++ch) {
    const auto& js = chunk_j[ch];
    const std::size_t i_end = std::min(N, (ch + 1) * kChunk);
    std::size_t p = 0;
    for (; i < i_end; ++i)
      for (std::uint32_t q = 0; q < upper_count[i]; ++q, ++p) {
        const std::uint32_t j = js[p];
        out.neighbor[pos[i]++] = j;
        out.neighbor[pos[j]++] = static_cast<std::uint32_t>(i);
      }
    std::vector<std::uint32_t>().swap(chunk_j[ch]);
  }
}

}  // namespace

NeighborList find_neighbors(std::span<const double> x, double radius, const PairFilter& keep) {
  const std::size_t N = checked_size(x, radius);
  NeighborList out;
  out.offset.assign(N + 1, 0);
  if (N == 0) return out;

  for (std::size_t i = 0; i < 3 * N; ++i)
    if (!std::isfinite(x[i]))
      throw geom::InputError("find_neighbors: point " + std::to_string(i / 3) + " has a non-finite coordinate");
  // Every neighbour lies in the 27 cells around a point's cell.
  const CellGrid grid = CellGrid::of_points(x, radius);

  // Upper half (j > i) per point, chunk by chunk; each chunk's list is in (i, j) order.
  const double r2 = radius * radius;
  const std::size_t nchunk = (N + kChunk - 1) / kChunk;
  std::vector<std::vector<std::uint32_t>> chunk_j(nchunk);
  std::vector<std::uint32_t> upper_count(N, 0);
  // An exception thrown by `keep` (on any thread) is re-thrown here, the first one only.
  std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t ch = 0; ch < nchunk; ++ch) {
    try {
      std::vector<std::uint32_t>& js = chunk_j[ch];
      const std::size_t i_end = std::min(N, (ch + 1) * kChunk);
      for (std::size_t i = ch * kChunk; i < i_end; ++i) {
        const std::size_t row_begin = js.size();
        grid.around(&x[3 * i], [&](std::uint32_t j) {
          if (j <= i) return;
          const double d0 = x[3 * j] - x[3 * i], d1 = x[3 * j + 1] - x[3 * i + 1], d2 = x[3 * j + 2] - x[3 * i + 2];
          const double dd = d0 * d0 + d1 * d1 + d2 * d2;
          if (dd > r2) return;
          if (keep && !keep(static_cast<std::uint32_t>(i), j, std::sqrt(dd))) return;
          js.push_back(j);
        });
        std::sort(js.begin() + static_cast<std::ptrdiff_t>(row_begin), js.end());
        upper_count[i] = static_cast<std::uint32_t>(js.size() - row_begin);
      }
    } catch (...) {
#pragma omp critical(pd_find_neighbors_failure)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);

  mirror_upper(chunk_j, upper_count, out);
  return out;
}

}  // namespace pd
