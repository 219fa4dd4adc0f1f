// The neighbour (bond family) search on the cell grid (pd/cell_grid.hpp): a jittered lattice
// cube of 60³ = 216,000 points, spacing h = 1 mm, horizon δ = 3.015 h (≈ 110 neighbours a
// point, the solver's ratio), no pair filter. Arg = OpenMP threads.
//
// Counters: points_per_second (points searched per second of wall clock), pairs_per_second
// (neighbour-list entries found per second).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cstdint>
#include <random>
#include <vector>

#include "pd/neighbors.hpp"

namespace {

constexpr int kSide = 60;
constexpr double kH = 1e-3;

std::vector<double> jittered_cube() {
  std::mt19937_64 rng(1);
  std::vector<double> x;
  x.reserve(3 * kSide * kSide * kSide);
  // ±10 % of h: no two points at exactly the horizon, as in a tetrahedral discretisation.
  auto jitter = [&] { return 0.2 * kH * (static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5); };
  for (int k = 0; k < kSide; ++k)
    for (int j = 0; j < kSide; ++j)
      for (int i = 0; i < kSide; ++i) x.insert(x.end(), {i * kH + jitter(), j * kH + jitter(), k * kH + jitter()});
  return x;
}

void BM_FindNeighbors(benchmark::State& state) {
  const std::vector<double> x = jittered_cube();
  omp_set_num_threads(static_cast<int>(state.range(0)));
  std::size_t pairs = 0;
  for (auto _ : state) {
    const pd::NeighborList nl = pd::find_neighbors(x, 3.015 * kH);
    pairs = nl.neighbor.size();
    benchmark::DoNotOptimize(nl.neighbor.data());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["points_per_second"] = benchmark::Counter(n * static_cast<double>(x.size() / 3), benchmark::Counter::kIsRate);
  state.counters["pairs_per_second"] = benchmark::Counter(n * static_cast<double>(pairs), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_FindNeighbors)->Arg(1)->Arg(2)->Iterations(3)->UseRealTime()->Unit(benchmark::kMillisecond);
