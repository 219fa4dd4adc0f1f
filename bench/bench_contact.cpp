// Cost of the touch-aware contact in a compression run (issue "contact" item 6), two samples
// between deformable PD platens (cement --scheme none), δ = 10 mm (the paper's horizon):
//  * Rocks: 40 rockgen particles (ESD 14–20 mm, lattice points h = 2.5 mm) placed touching in
//    a 4 × 4 × 3 grid — the realistic geometry, whose particles touch at a few points;
//  * Cubes: 40 lattice cubes of 15 mm (h = 2.5 mm) stacked face to face, 4 × 5 × 2 — every
//    face in contact, the worst case for the contact's share.
// Loaded at ε̇ = 5/s, compressed for 1500 (rocks) or 600 (cubes) steps first so that the
// contacts form, then benchmarked.
//
// Counters: contact_share = wall time inside the contact / step time; contact_cpu_share =
// the same in process CPU time (all threads; on a loaded machine the wall clock of a step
// also holds the time other jobs took); pair_terms = (k, j) terms per second of contact CPU
// time; terms_per_check = terms found / (k, j) distance tests made in the last evaluation;
// searches = candidate searches per 1000 steps;
// direct = direct contacts at the end; dt_ratio = Δt with contact / Δt without it (the
// contact's stiffness in the stable step). Arg = OpenMP threads. Variants: the default
// r_c = 1.5 h and the paper's r_c = δ.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <ctime>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <vector>

#include "geom/lattice_points.hpp"
#include "geom/rockgen.hpp"
#include "geom/wall_timer.hpp"
#include "pd/body_platens.hpp"
#include "pd/contact_force.hpp"
#include "pd/simulation.hpp"
#include "pd/wrap_sample.hpp"

namespace {

constexpr double kH = 2.5e-3, kDelta = 0.01;

struct Body {
  std::vector<double> x, volume, radius, normal;
  std::vector<std::uint8_t> surface;
};

// How far `moving` can travel along e (unit) before one of its points touches a point of
// `fixed` (|p_i + t e − p_j| = r_i + r_j); +∞ if none is in the way.
double travel(const Body& moving, const Body& fixed, const double* e) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < moving.volume.size(); ++i)
    for (std::size_t j = 0; j < fixed.volume.size(); ++j) {
      double w[3], we = 0, ww = 0;
      for (int q = 0; q < 3; ++q) {
        w[q] = moving.x[3 * i + q] - fixed.x[3 * j + q];
        we += w[q] * e[q];
        ww += w[q] * w[q];
      }
      const double R = moving.radius[i] + fixed.radius[j];
      const double disc = we * we - ww + R * R;
      if (we >= 0 || disc < 0) continue;
      const double t = -we - std::sqrt(disc);
      if (t >= 0) best = std::min(best, t);
    }
  return best;
}

// 40 rocks in a 4 × 4 × 3 grid at 1.3 × the largest ESD, each then moved along −x, −y and −z
// until it touches the rocks placed before it (a greedy, gravity-like arrangement).
pd::Model assembly() {
  geom::RockgenOptions ro;
  ro.count = 40;
  ro.level = 3;
  const std::vector<geom::Mesh> rocks = geom::generate_rocks(ro);
  pd::Material rock = pd::default_material("rock");
  rock.horizon = kDelta;
  pd::Model m;
  m.info.stage = pd::Stage::particles;
  m.materials.push_back(rock);
  std::vector<Body> placed;
  const double pitch = 1.3 * ro.esd_max;
  for (int r = 0; r < ro.count; ++r) {
    geom::LatticeOptions lo;
    lo.spacing = kH;
    const geom::PointSample s = geom::lattice_points(rocks[r], lo);
    Body b{s.x, s.volume, s.radius, s.normal, s.surface};
    const double c[3] = {(r % 4) * pitch, (r / 4 % 4) * pitch, (r / 16) * pitch};
    for (std::size_t i = 0; i < b.volume.size(); ++i)
      for (int q = 0; q < 3; ++q) b.x[3 * i + q] += c[q];
    for (int axis = 0; axis < 3; ++axis) {
      double e[3] = {0, 0, 0};
      e[axis] = -1;
      double t = std::numeric_limits<double>::infinity();
      for (const Body& f : placed) t = std::min(t, travel(b, f, e));
      if (!std::isfinite(t)) continue;
      for (std::size_t i = 0; i < b.volume.size(); ++i) b.x[3 * i + axis] -= t * (1 - 1e-9);
    }
    const int body = static_cast<int>(m.bodies.size());
    m.bodies.kind.push_back(static_cast<int>(pd::BodyKind::rock));
    m.bodies.material.push_back(0);
    m.bodies.name.push_back("rock#" + std::to_string(r));
    m.bodies.surface.emplace_back();
    m.bodies.volume_correction.push_back(1.0);
    auto& p = m.points;
    p.x.insert(p.x.end(), b.x.begin(), b.x.end());
    p.volume.insert(p.volume.end(), b.volume.begin(), b.volume.end());
    p.radius.insert(p.radius.end(), b.radius.begin(), b.radius.end());
    p.normal.insert(p.normal.end(), b.normal.begin(), b.normal.end());
    p.surface.insert(p.surface.end(), b.surface.begin(), b.surface.end());
    p.body.insert(p.body.end(), b.volume.size(), body);
    placed.push_back(std::move(b));
  }
  pd::WrapOptions wo;
  wo.platen_thickness = 2 * kH;
  return pd::wrap_sample(m, wo);
}

// 40 cubes of side 6 h (h = 2.5 mm) stacked face to face in a 4 × 5 × 2 block, touching.
pd::Model cube_stack() {
  const double h = kH;
  const int n = 6;
  pd::Material rock = pd::default_material("rock");
  rock.horizon = kDelta;
  pd::Model m;
  m.info.stage = pd::Stage::particles;
  m.materials.push_back(rock);
  for (int c = 0; c < 40; ++c) {
    const int cx = c % 4, cy = c / 4 % 5, cz = c / 20;
    const int body = static_cast<int>(m.bodies.size());
    m.bodies.kind.push_back(static_cast<int>(pd::BodyKind::rock));
    m.bodies.material.push_back(0);
    m.bodies.name.push_back("cube#" + std::to_string(c));
    m.bodies.surface.emplace_back();
    m.bodies.volume_correction.push_back(1.0);
    auto& p = m.points;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const int idx[3] = {i, j, k}, cell[3] = {cx, cy, cz};
          double nrm[3] = {0, 0, 0};
          bool surf = false;
          for (int q = 0; q < 3; ++q) {
            p.x.push_back((cell[q] * n + idx[q] + 0.5) * h);
            if (idx[q] == 0) nrm[q] = -1, surf = true;
            if (idx[q] == n - 1) nrm[q] = 1, surf = true;
          }
          const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
          for (double v : nrm) p.normal.push_back(len > 0 ? v / len : 0.0);
          p.surface.push_back(surf ? 1 : 0);
          p.volume.push_back(h * h * h);
          p.radius.push_back(h / 2);
          p.body.push_back(body);
        }
  }
  pd::WrapOptions wo;
  wo.platen_thickness = 2 * h;
  return pd::wrap_sample(m, wo);
}

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Times the boundary's evaluation (the contact of the whole model).
class Timed final : public pd::ExternalForce {
 public:
  explicit Timed(std::shared_ptr<pd::ExternalForce> f) : f_(std::move(f)) {}
  void add_forces(const pd::Simulation& sim, const pd::ForceEvaluation& ev, std::span<double> f) override {
    const geom::WallTimer timer;
    const double c0 = process_cpu_seconds();
    f_->add_forces(sim, ev, f);
    seconds += timer.seconds();
    cpu_seconds += process_cpu_seconds() - c0;
  }
  void add_stiffness(const pd::Simulation& sim, std::span<double> kappa) const override { f_->add_stiffness(sim, kappa); }
  std::span<double> history() override { return f_->history(); }
  double seconds = 0, cpu_seconds = 0;

 private:
  std::shared_ptr<pd::ExternalForce> f_;
};

struct Setup {
  std::unique_ptr<pd::Simulation> sim;
  std::shared_ptr<pd::ContactForce> contact;
  std::shared_ptr<Timed> timed;
  double dt_ratio = 0;
};

enum class Sample { rocks, cubes };

Setup& setup(Sample sample, double contact_radius) {
  static std::map<std::pair<Sample, double>, Setup> cache;
  Setup& s = cache[{sample, contact_radius}];
  if (s.sim) return s;
  static std::map<Sample, pd::Model> models;
  if (!models.count(sample)) models[sample] = sample == Sample::rocks ? assembly() : cube_stack();
  const pd::Model& model = models[sample];
  const double dt0 = pd::Simulation(model).time_step();
  s.sim = std::make_unique<pd::Simulation>(model);
  pd::ContactOptions co;
  co.contact_radius = contact_radius;
  s.contact = std::make_shared<pd::ContactForce>(*s.sim, co);
  pd::BodyPlatenOptions bo = pd::body_platen_options(*model.sample);
  bo.strain_rate = 5;
  bo.ramp_time = 1e-5;
  auto platens = std::make_shared<pd::BodyPlatens>(*s.sim, bo, s.contact);
  s.timed = std::make_shared<Timed>(platens);
  s.sim->add_external_force(s.timed);
  s.dt_ratio = s.sim->time_step() / dt0;
  const int preload = sample == Sample::rocks ? 1500 : 600;
  for (int k = 0; k < preload; ++k) s.sim->step();
  return s;
}

void run(benchmark::State& state, Sample sample, double contact_radius) {
  const int threads = static_cast<int>(state.range(0));
  const int previous = omp_get_max_threads();
  omp_set_num_threads(threads);
  Setup& s = setup(sample, contact_radius);
  const pd::ContactStats before = s.contact->model().stats();
  s.timed->seconds = 0;
  s.timed->cpu_seconds = 0;
  const geom::WallTimer timer;
  const double c0 = process_cpu_seconds();
  for (auto _ : state) s.sim->step();
  const double total = timer.seconds();
  const double total_cpu = process_cpu_seconds() - c0;
  omp_set_num_threads(previous);
  const pd::ContactStats& after = s.contact->model().stats();
  const double steps = static_cast<double>(state.iterations());
  state.counters["contact_share"] = s.timed->seconds / total;
  state.counters["contact_cpu_share"] = s.timed->cpu_seconds / total_cpu;
  state.counters["pair_terms"] =
      static_cast<double>(after.total_pair_terms - before.total_pair_terms) / s.timed->cpu_seconds;
  state.counters["searches"] = 1000.0 * static_cast<double>(after.searches - before.searches) / steps;
  state.counters["direct"] = static_cast<double>(after.direct_contacts);
  state.counters["points"] = static_cast<double>(s.sim->points().size());
  state.counters["bonds_per_point"] =
      static_cast<double>(s.sim->bonds().size()) / static_cast<double>(s.sim->points().size());
  state.counters["dt_ratio"] = s.dt_ratio;
  state.counters["r_c"] = s.contact->model().contact_radius();
  state.counters["pairs_per_contact"] =
      static_cast<double>(after.pair_terms) / std::max<double>(1.0, static_cast<double>(after.direct_contacts));
  // The share of the (k, j) distance tests that find a term: a sharper candidate list could
  // save at most the rest.
  state.counters["terms_per_check"] =
      static_cast<double>(after.pair_terms) / std::max<double>(1.0, static_cast<double>(after.pair_checks));
}

void BM_ContactRocks(benchmark::State& s) { run(s, Sample::rocks, 0.0); }
void BM_ContactRocksPaperRadius(benchmark::State& s) { run(s, Sample::rocks, kDelta); }
void BM_ContactCubes(benchmark::State& s) { run(s, Sample::cubes, 0.0); }
void BM_ContactCubesPaperRadius(benchmark::State& s) { run(s, Sample::cubes, kDelta); }

}  // namespace

BENCHMARK(BM_ContactRocks)->Arg(1)->Arg(2)->Iterations(200)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ContactRocksPaperRadius)->Arg(1)->Iterations(200)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ContactCubes)->Arg(1)->Arg(2)->Iterations(100)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ContactCubesPaperRadius)->Arg(1)->Iterations(50)->UseRealTime()->Unit(benchmark::kMillisecond);
