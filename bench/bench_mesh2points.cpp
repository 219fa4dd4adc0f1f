// mesh2points throughput (issue "Foundation" benchmark): the 24 NIST MA111 particles at
// --spacing 1.5 mm, tet mode, OpenMP over particles — points per second and wall time.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "pd/particles_from_surfaces.hpp"

namespace {

std::vector<std::string> nist_stls() {
  std::vector<std::string> files;
  const std::filesystem::path dir = std::filesystem::path(PDCGM_NIST_DIR) / "stl";
  if (std::string(PDCGM_NIST_DIR).empty() || !std::filesystem::is_directory(dir)) return files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".stl") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

void BM_Mesh2PointsNist(benchmark::State& state) {
  const auto files = nist_stls();
  if (files.empty()) {
    state.SkipWithError("NIST data absent (PDCGM_NIST_DIR)");
    return;
  }
  pd::ParticleOptions opt;
  opt.unit = 1e-3;
  opt.spacing = 0.0015;
  opt.method = state.range(0) == 0 ? "tet" : "lattice";
  std::size_t points = 0;
  for (auto _ : state) {
    pd::Model m = pd::particles_from_surfaces(files, opt);
    points = m.points.size();
    benchmark::DoNotOptimize(m.points.x.data());
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["surfaces"] = static_cast<double>(files.size());
  state.counters["points_per_s"] =
      benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_Mesh2PointsNist)->Arg(0)->Arg(1)->ArgName("lattice")->Unit(benchmark::kSecond)->UseRealTime()->Iterations(3);
