#pragma once
/// @file pd_fixtures.hpp
/// Small point clouds for the solver tests (header-only, shared by tests/pd and
/// tests/physics): cubic lattices in a box or a cylinder, optionally jittered, as pd::Model.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include <omp.h>

#include "pd/model.hpp"
#include "pd/platens.hpp"
#include "pd/simulation.hpp"

namespace test {

/// Sets the OpenMP thread count for a scope. The heavy tests run on one thread: ctest runs
/// tests side by side, and two multi-threaded tests on two cores spin in each other's
/// barriers; the determinism test covers two threads.
class ScopedThreads {
 public:
  explicit ScopedThreads(int n) : previous_(omp_get_max_threads()) { omp_set_num_threads(n); }
  ~ScopedThreads() { omp_set_num_threads(previous_); }
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;

 private:
  int previous_;
};

/// Deterministic uniform double in [0, 1) from a 64-bit draw (STYLE: no <random> distributions).
inline double unit_double(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// A model with one body of `material`, kind `kind`, holding the given points (volume h³,
/// radius h/2), no surface mesh.
inline pd::Model one_body_model(const std::vector<double>& x, double h, const pd::Material& material,
                                pd::BodyKind kind = pd::BodyKind::cement) {
  pd::Model m;
  m.materials.push_back(material);
  m.bodies.kind = {static_cast<int>(kind)};
  m.bodies.material = {0};
  m.bodies.name = {material.name};
  m.bodies.surface.resize(1);
  m.bodies.volume_correction = {1.0};
  const std::size_t N = x.size() / 3;
  m.points.x = x;
  m.points.volume.assign(N, h * h * h);
  m.points.radius.assign(N, 0.5 * h);
  m.points.body.assign(N, 0);
  m.points.surface.assign(N, 0);
  m.points.normal.assign(3 * N, 0.0);
  return m;
}

/// Cell centres of an nx × ny × nz lattice of spacing h, the box [0, n·h]; `jitter` moves
/// each point by up to ±jitter·h per axis (seeded, deterministic).
inline std::vector<double> lattice_box(int nx, int ny, int nz, double h, double jitter = 0,
                                       std::uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  std::vector<double> x;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double p[3] = {(i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h};
        for (double c : p) x.push_back(c + (jitter > 0 ? jitter * h * (2 * unit_double(rng) - 1) : 0.0));
      }
  return x;
}

/// Cell centres of a lattice of spacing h inside the cylinder of diameter D and height H
/// standing on z = 0 along z (axis through x = y = 0): centres with x² + y² < (D/2)².
inline std::vector<double> lattice_cylinder(double D, double H, double h) {
  const int n = static_cast<int>(std::lround(D / h));
  const int nz = static_cast<int>(std::lround(H / h));
  std::vector<double> x;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double px = (i + 0.5) * h - 0.5 * n * h, py = (j + 0.5) * h - 0.5 * n * h;
        if (px * px + py * py >= 0.25 * D * D) continue;
        x.insert(x.end(), {px, py, (k + 0.5) * h});
      }
  return x;
}

/// The cylinder as a sample with rigid platens at z = 0 and z = H (DESIGN §2 /sample).
inline pd::Model cylinder_sample(double D, double H, double h, const pd::Material& material) {
  pd::Model m = one_body_model(lattice_cylinder(D, H, h), h, material);
  pd::SampleInfo s;
  s.axis = {0, 0, 1};
  s.center = {0, 0, 0.5 * H};
  s.diameter = D;
  s.height = H;
  s.platen_mode = "rigid";
  s.platen_bottom = 0;
  s.platen_top = H;
  s.platen_diameter = D;
  m.sample = s;
  return m;
}

/// The quasi-static frictionless platens of the elastic cylinder tests: ε̇ = 2/s, the speed
/// ramp 5 longitudinal transit times of the cement (the first longitudinal period 2H/c ≈ 68 µs
/// of the 100 mm cylinder is well below the ramp and the loading time, ≈ 0.3 ms, so inertia
/// adds < 1 % to the platen forces).
inline pd::RigidPlatenOptions elastic_platen_options(const pd::SampleInfo& sample) {
  pd::RigidPlatenOptions po = pd::rigid_platen_options(sample);
  po.friction = 0;
  po.strain_rate = 2.0;
  po.ramp_time = 5 * sample.height / std::sqrt(20e9 / 2300.0);
  return po;
}

/// Cell centres of a lattice of spacing h in a Brazilian disc of diameter D and thickness t on
/// its edge, as `rockgen --disc D:t` and `mesh2points --method lattice` make it: axis x over
/// [0, t], centre (y, z) = (0, D/2), the cells' corners on multiples of h from the origin (so
/// the centre lies on a cell corner only when D/2 is a multiple of h). With `centred`, the
/// lattice is shifted by h/2 in y and z so that the disc's centre is a point and, for D/2 a
/// multiple of h, its highest and lowest rows hold one point each through the thickness: a
/// flat platen then touches a line, the load of the closed form σ = 2P/(π D t).
inline std::vector<double> lattice_disc(double D, double t, double h, bool centred = false) {
  const double R = 0.5 * D, shift = centred ? 0.5 * h : 0.0;
  const int n = static_cast<int>(std::ceil(D / h)) + 1, nx = static_cast<int>(std::ceil(t / h));
  std::vector<double> x;
  for (int k = 0; k < n; ++k)
    for (int j = -n; j < n; ++j)
      for (int i = 0; i < nx; ++i) {
        const double px = (i + 0.5) * h, y = (j + 0.5) * h - shift, z = (k + 0.5) * h - shift;
        // Centred, the rim's own points (r = R to rounding) count in: h²/1000 is far below any
        // spacing; cell centres never lie on the rim for the discs of the tests.
        if (px < t && y * y + (z - R) * (z - R) < R * R + (centred ? 1e-3 * h * h : 0.0)) x.insert(x.end(), {px, y, z});
      }
  return x;
}

/// The disc as a Brazilian sample (/sample@test brazilian) between rigid platens touching its
/// lowest and highest points (their faces at z ∓ h/2 of those points).
inline pd::Model disc_sample(double D, double t, double h, const pd::Material& material, bool centred = false) {
  pd::Model m = one_body_model(lattice_disc(D, t, h, centred), h, material);
  double zlo = INFINITY, zhi = -INFINITY;
  for (std::size_t i = 0; i < m.points.size(); ++i)
    zlo = std::min(zlo, m.points.x[3 * i + 2] - 0.5 * h), zhi = std::max(zhi, m.points.x[3 * i + 2] + 0.5 * h);
  pd::SampleInfo s;
  s.test = "brazilian";
  s.axis = {0, 0, 1};
  s.center = {0.5 * t, 0, 0.5 * D};
  s.diameter = D;
  s.thickness = t;
  s.height = zhi - zlo;
  s.platen_mode = "rigid";
  s.platen_bottom = zlo;
  s.platen_top = zhi;
  s.platen_diameter = 1.2 * D;
  m.sample = s;
  return m;
}

/// Cement (E 20 GPa, ν 0.2, ρ 2300, paper Table 3) with the given horizon and s_c.
inline pd::Material cement(double horizon, double critical_stretch = 1e-4) {
  pd::Material m = pd::default_material("cement");
  m.horizon = horizon;
  m.critical_stretch = critical_stretch;
  return m;
}

/// Whether explicit steps stay stable: max |u| [m] after `steps` steps of a Simulation of
/// `model` with `opt` from the displacement u0 at rest (∞ once any value is not finite).
inline double max_displacement_after(const pd::Model& model, const std::vector<double>& u0,
                                     const pd::SolverOptions& opt, int steps) {
  pd::Simulation sim(model, opt);
  sim.set_displacement(u0);
  sim.compute_forces();
  for (int s = 0; s < steps; ++s) sim.step();
  double u_max = 0;
  for (double v : sim.state().u) u_max = std::isfinite(v) ? std::max(u_max, std::abs(v)) : INFINITY;
  return u_max;
}

/// Whether a and b hold the same values bit for bit (NaNs and signed zeros included).
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

}  // namespace test
