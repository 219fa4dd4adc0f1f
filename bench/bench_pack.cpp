// pack (issue "pack"): wall time to rest of the rigid model, 70 NIST particles (rockgen rocks
// when data/particles/nist-ma111 is absent) with ≈2k surface points each (lattice, 0.6 mm), μ 0.5,
// gravity; and of the pd model on a smaller case (4 rockgen rocks, 3 mm lattice points,
// particles softened by 1e-3 with the contact stiffness scaled alike: at granite's own
// modulus the step is 2e-7 s and a pour needs ~5e6 steps). Run with --threads via
// OMP_NUM_THREADS=2 for the "2 cores". The particles are made outside the timing.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "geom/rockgen.hpp"
#include "geom/write_stl.hpp"
#include "pd/pack.hpp"
#include "pd/particles_from_surfaces.hpp"

namespace {

std::vector<std::string> rock_files(int count, std::uint64_t seed, const std::string& dir) {
  geom::RockgenOptions ro;
  ro.count = count;
  ro.seed = seed;
  const auto rocks = geom::generate_rocks(ro);
  std::filesystem::create_directories(dir);
  std::vector<std::string> files;
  for (std::size_t i = 0; i < rocks.size(); ++i) {
    files.push_back(dir + "/rock-" + std::to_string(1000 + i).substr(1) + ".stl");
    geom::write_stl(rocks[i], files.back(), "bench_pack rock");
  }
  return files;
}

// The 24 NIST particles, or 24 rockgen rocks, at a lattice spacing h.
pd::Model particles(double h) {
  pd::ParticleOptions po;
  po.method = "lattice";
  po.spacing = h;
  std::vector<std::string> files;
  const std::filesystem::path nist = std::filesystem::path(PDCGM_NIST_DIR) / "stl";
  if (!std::string(PDCGM_NIST_DIR).empty() && std::filesystem::exists(nist)) {
    for (const auto& e : std::filesystem::directory_iterator(nist)) files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    po.unit = 1e-3;
  } else {
    files = rock_files(24, 1, "bench_pack_rocks");
  }
  return pd::particles_from_surfaces(files, po);
}

void counters(benchmark::State& state, const pd::PackReport& r) {
  state.counters["steps"] = double(r.steps);
  state.counters["sim_s"] = r.time;
  state.counters["dt"] = r.time_step;
  state.counters["contact_points"] = double(r.contact_points);
  state.counters["converged"] = r.converged ? 1 : 0;
  state.counters["rock_fraction"] = r.rock_fraction;
  state.counters["penetration_pct"] = 100 * r.max_penetration;
  state.counters["searches"] = double(r.contact_searches);
  state.counters["loop_s"] = r.wall_seconds;
}

void BM_PackRigid70Fine(benchmark::State& state) {
  const pd::Model p = particles(0.6e-3);
  pd::PackOptions o;  // the defaults: 70, μ 0.5, rigid, gravity; balls at the points' spacing
  pd::PackReport r;
  for (auto _ : state) benchmark::DoNotOptimize(pd::pack(p, o, &r));
  counters(state, r);
}

void BM_PackPdSmall(benchmark::State& state) {
  pd::ParticleOptions po;
  po.method = "lattice";
  po.spacing = 3e-3;
  const pd::Model p = pd::particles_from_surfaces(rock_files(4, 2, "bench_pack_pd_rocks"), po);
  pd::PackOptions o;
  o.model = pd::PackModel::pd;
  o.count = 4;
  o.pd_modulus_scale = 1e-3;
  o.contact.stiffness = 550e6 * 1e-3;
  o.max_time = 3;
  pd::PackReport r;
  for (auto _ : state) benchmark::DoNotOptimize(pd::pack(p, o, &r));
  counters(state, r);
}

}  // namespace

BENCHMARK(BM_PackRigid70Fine)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_PackPdSmall)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
