// LPS throughput on the Peridigm deck (issue "pdsolve" item 7): lattice cylinder D 10 × H 20
// mm, dx = 0.4 mm (≈ 24.5k points), δ = 3.015 dx, LPS with critical stretch, velocity Verlet.
//
// Counters: bond_updates = directed bonds × steps per second of wall clock (a directed bond is
// one neighbour-list entry, each pair counts twice; one update is both LPS passes of that
// entry in one step), bytes_per_bond = all per-bond arrays. Arg = OpenMP threads.
//
// On a shared machine the wall clock of two threads suffers whenever another process
// preempts one of them (the other waits at the next barrier). cpu_bond_updates divides by the
// CPU time of the busiest OpenMP thread instead: run with OMP_WAIT_POLICY=passive (waiting
// threads then sleep and are not charged) and it estimates the rate of an idle machine,
// barring memory-bandwidth contention. Quote wall-clock numbers, and this only as an estimate.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <map>
#include <memory>
#include <tuple>
#include <vector>

#include "pd/bonds.hpp"
#include "pd/model.hpp"
#include "pd/simulation.hpp"

namespace {

constexpr double kD = 0.01, kH = 0.02, kDx = 0.4e-3;

pd::Model peridigm_deck() {
  pd::Model m;
  pd::Material cement = pd::default_material("cement");
  cement.horizon = 3.015 * kDx;
  m.materials.push_back(cement);
  m.bodies.kind = {static_cast<int>(pd::BodyKind::cement)};
  m.bodies.material = {0};
  m.bodies.name = {"cylinder"};
  m.bodies.surface.resize(1);
  m.bodies.volume_correction = {1.0};
  const int n = static_cast<int>(std::lround(kD / kDx)), nz = static_cast<int>(std::lround(kH / kDx));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = (i + 0.5) * kDx - kD / 2, y = (j + 0.5) * kDx - kD / 2;
        if (x * x + y * y >= kD * kD / 4) continue;
        m.points.x.insert(m.points.x.end(), {x, y, (k + 0.5) * kDx});
      }
  const std::size_t N = m.points.x.size() / 3;
  m.points.volume.assign(N, kDx * kDx * kDx);
  m.points.radius.assign(N, kDx / 2);
  m.points.body.assign(N, 0);
  m.points.surface.assign(N, 0);
  m.points.normal.assign(3 * N, 0.0);
  return m;
}

struct Variant {
  pd::Precision precision = pd::Precision::single_precision;
  pd::SurfaceCorrection correction = pd::SurfaceCorrection::none;
  bool partial_volumes = true;
  bool vectorize = true;
  auto key() const { return std::tuple(precision, correction, partial_volumes, vectorize); }
};

// One simulation per variant, built once: a 10/s axial stretch velocity field loads the bonds
// (damage on, nothing breaks within the benchmark's steps).
pd::Simulation& simulation(const Variant& v) {
  static std::map<decltype(v.key()), std::unique_ptr<pd::Simulation>> cache;
  auto& sim = cache[v.key()];
  if (!sim) {
    const pd::Model m = peridigm_deck();
    pd::SolverOptions opt;
    opt.precision = v.precision;
    opt.surface_correction = v.correction;
    opt.partial_volumes = v.partial_volumes;
    opt.vectorize = v.vectorize;
    sim = std::make_unique<pd::Simulation>(m, opt);
    std::vector<double> vel(m.points.x.size(), 0.0);
    for (std::size_t i = 0; i < vel.size() / 3; ++i) vel[3 * i + 2] = 10.0 * (m.points.x[3 * i + 2] - kH / 2);
    sim->set_velocity(vel);
    sim->step();
  }
  return *sim;
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// CPU seconds used so far by each thread of the OpenMP pool (the pool's threads persist
// between parallel regions of the same size).
std::vector<double> pool_cpu_seconds(int threads) {
  std::vector<double> t(static_cast<std::size_t>(threads), 0.0);
#pragma omp parallel num_threads(threads)
  t[static_cast<std::size_t>(omp_get_thread_num())] = thread_cpu_seconds();
  return t;
}

void run(benchmark::State& state, const Variant& v) {
  const int threads = static_cast<int>(state.range(0));
  const int previous = omp_get_max_threads();
  omp_set_num_threads(threads);
  pd::Simulation& sim = simulation(v);
  const std::vector<double> cpu0 = pool_cpu_seconds(threads);
  for (auto _ : state) sim.step();
  const std::vector<double> cpu1 = pool_cpu_seconds(threads);
  omp_set_num_threads(previous);
  double busiest = 0;
  for (std::size_t t = 0; t < cpu0.size(); ++t) busiest = std::max(busiest, cpu1[t] - cpu0[t]);
  const double bonds = static_cast<double>(sim.bonds().size());
  state.counters["bond_updates"] =
      benchmark::Counter(bonds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["cpu_bond_updates"] = bonds * static_cast<double>(state.iterations()) / busiest;
  state.counters["bytes_per_bond"] = static_cast<double>(pd::Bonds::bytes_per_bond);
  state.counters["points"] = static_cast<double>(sim.points().size());
  state.counters["bonds_per_point"] = bonds / static_cast<double>(sim.points().size());
  state.counters["broken"] = static_cast<double>(sim.broken_bonds());
}

// A step plus its strain energy, as pdsolve does on every /history row (runs of < 4000 steps
// have a row every step). range(1) = 1: the energy is summed inside the force pass
// (Simulation::set_energy_schedule); 0: by the separate residual pass (the cost before).
// Compare the time per step with BM_AffineLpsStep/1's for the energy's share.
void run_with_energy(benchmark::State& state, const Variant& v) {
  const int threads = static_cast<int>(state.range(0));
  const bool fused = state.range(1) == 1;
  const int previous = omp_get_max_threads();
  omp_set_num_threads(threads);
  pd::Simulation& sim = simulation(v);
  sim.set_energy_schedule(fused ? 1 : 0);
  double energy = 0;
  for (auto _ : state) {
    sim.step();
    energy += sim.elastic_energy();
  }
  benchmark::DoNotOptimize(energy);
  sim.set_energy_schedule(0);
  omp_set_num_threads(previous);
  const double bonds = static_cast<double>(sim.bonds().size());
  state.counters["bond_updates"] =
      benchmark::Counter(bonds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_LpsStep(benchmark::State& s) { run(s, {}); }
void BM_LpsStepNoPartialVolumes(benchmark::State& s) { run(s, {.partial_volumes = false}); }
void BM_LpsStepDouble(benchmark::State& s) { run(s, {.precision = pd::Precision::double_precision}); }
void BM_LpsStepScalar(benchmark::State& s) { run(s, {.vectorize = false}); }
void BM_AffineLpsStep(benchmark::State& s) { run(s, {.correction = pd::SurfaceCorrection::affine}); }
void BM_AffineLpsStepWithEnergy(benchmark::State& s) {
  run_with_energy(s, {.correction = pd::SurfaceCorrection::affine});
}

}  // namespace

BENCHMARK(BM_LpsStep)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LpsStepNoPartialVolumes)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LpsStepDouble)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LpsStepScalar)->Arg(1)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AffineLpsStep)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AffineLpsStepWithEnergy)
    ->ArgNames({"threads", "fused"})
    ->Args({1, 0})
    ->Args({1, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
