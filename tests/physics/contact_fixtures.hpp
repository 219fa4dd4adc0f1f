#pragma once
/// @file contact_fixtures.hpp
/// Bodies for the contact tests (header-only, shared by tests/pd and tests/physics): lattice
/// blocks and shell-sampled spheres with surface flags and outward normals, a model of several
/// bodies, and two external forces the tests need (gravity, mass-proportional damping).
#include <array>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "pd/external_force.hpp"
#include "pd/model.hpp"
#include "pd/simulation.hpp"

namespace test {

/// The contact tests' point spacing [m].
inline constexpr double kH = 1e-3;

/// Points of one body (no body index yet).
struct BodyPoints {
  std::vector<double> x, volume, radius, normal;
  std::vector<std::uint8_t> surface;
  std::size_t size() const { return volume.size(); }
};

/// An nx × ny × nz lattice block of spacing h with its lowest corner cell at `lo` (the block
/// is [lo, lo + n h]). Surface points: the outer layer. Normal: that of the face the point's
/// cell lies on; on an edge or corner, the face normal to `prefer` (0 x, 1 y, 2 z) if the
/// cell lies on it, else the normalised sum (a mesh vertex normal). The preference gives the
/// points of a face that rests on another body that face's normal, which is what the contact
/// there is; the vertex normal at a 90° edge would tilt their forces by 45°.
inline BodyPoints lattice_block(int nx, int ny, int nz, double h, std::array<double, 3> lo, int prefer = 2) {
  BodyPoints b;
  const int n[3] = {nx, ny, nz};
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int idx[3] = {i, j, k};
        double nrm[3] = {0, 0, 0};
        bool surf = false;
        for (int c = 0; c < 3; ++c) {
          b.x.push_back(lo[c] + (idx[c] + 0.5) * h);
          if (idx[c] == 0) nrm[c] -= 1, surf = true;
          if (idx[c] == n[c] - 1) nrm[c] += 1, surf = true;
        }
        if (prefer >= 0 && prefer < 3 && nrm[prefer] != 0)
          for (int c = 0; c < 3; ++c)
            if (c != prefer) nrm[c] = 0;
        const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
        for (double v : nrm) b.normal.push_back(len > 0 ? v / len : 0.0);
        b.surface.push_back(surf ? 1 : 0);
        b.volume.push_back(h * h * h);
        b.radius.push_back(0.5 * h);
      }
  return b;
}

/// A ball of radius R about c sampled on concentric shells of spacing h: shell m at radius
/// R − (m + ½)h carries round(4π r²/h²) points on a Fibonacci spiral from pole to pole
/// (rotated per shell by the golden angle); the centre gets one point for the inner ball left over. Every point has
/// the same volume, 4πR³/3 over the count (within a few % of its shell's share), so that
/// the PD bond weights are symmetric and momentum is exact. The outer shell lies h/2 inside R and its points have radius h/2, so
/// the contact surface is the sphere of radius R without the staircase of a lattice ball
/// (which would touch a plane with a flat patch). Outer-shell points are surface points,
/// with the radial normal.
inline BodyPoints shell_ball(double R, double h, std::array<double, 3> c) {
  BodyPoints b;
  const int shells = static_cast<int>(std::floor(R / h));
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int m = 0; m < shells; ++m) {
    const double r = R - (m + 0.5) * h;
    const int count = std::max(1, static_cast<int>(std::lround(4 * std::numbers::pi * r * r / (h * h))));
    for (int q = 0; q < count; ++q) {
      // z from +1 to −1 inclusive: a point at each pole, where the ball first touches a
      // plane normal to z.
      const double z = count > 1 ? 1.0 - 2.0 * q / (count - 1) : 0.0;
      const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
      const double phi = golden * q + m * golden;
      const double dir[3] = {rho * std::cos(phi), rho * std::sin(phi), z};
      for (int k = 0; k < 3; ++k) b.x.push_back(c[k] + r * dir[k]);
      for (int k = 0; k < 3; ++k) b.normal.push_back(m == 0 ? dir[k] : 0.0);
      b.surface.push_back(m == 0 ? 1 : 0);
      b.volume.push_back(0);
      b.radius.push_back(0.5 * h);
    }
  }
  const double r_left = R - shells * h;
  if (r_left > 0.25 * h) {
    for (int k = 0; k < 3; ++k) b.x.push_back(c[k]);
    for (int k = 0; k < 3; ++k) b.normal.push_back(0.0);
    b.surface.push_back(0);
    b.volume.push_back(0);
    b.radius.push_back(0.5 * h);
  }
  const double V = 4.0 / 3.0 * std::numbers::pi * R * R * R / static_cast<double>(b.size());
  for (double& v : b.volume) v = V;
  return b;
}

/// A model of several bodies, each with its own material and kind.
struct ModelBuilder {
  pd::Model m;
  int add(const BodyPoints& b, const pd::Material& mat, pd::BodyKind kind) {
    const int body = static_cast<int>(m.bodies.size());
    int mi = m.find_material(mat.name);
    if (mi < 0) {
      m.materials.push_back(mat);
      mi = static_cast<int>(m.materials.size() - 1);
    }
    m.bodies.kind.push_back(static_cast<int>(kind));
    m.bodies.material.push_back(mi);
    m.bodies.name.push_back(mat.name + "#" + std::to_string(body));
    m.bodies.surface.emplace_back();
    m.bodies.volume_correction.push_back(1.0);
    auto& p = m.points;
    p.x.insert(p.x.end(), b.x.begin(), b.x.end());
    p.volume.insert(p.volume.end(), b.volume.begin(), b.volume.end());
    p.radius.insert(p.radius.end(), b.radius.begin(), b.radius.end());
    p.normal.insert(p.normal.end(), b.normal.begin(), b.normal.end());
    p.surface.insert(p.surface.end(), b.surface.begin(), b.surface.end());
    p.body.insert(p.body.end(), b.size(), body);
    return body;
  }
};

/// Body force density ρ g on every point of the selected bodies (all when `bodies` is empty).
class Gravity final : public pd::ExternalForce {
 public:
  Gravity(std::array<double, 3> g, std::vector<int> bodies = {}) : g_(g), bodies_(std::move(bodies)) {}
  void set(std::array<double, 3> g) { g_ = g; }
  void add_forces(const pd::Simulation& sim, const pd::ForceEvaluation&, std::span<double> f) override {
    const auto& P = sim.points();
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (!selected(P.body[i])) continue;
      for (int c = 0; c < 3; ++c) f[3 * i + c] += P.density[i] * g_[c];
    }
  }

 private:
  bool selected(int b) const {
    if (bodies_.empty()) return true;
    for (int s : bodies_)
      if (s == b) return true;
    return false;
  }
  std::array<double, 3> g_;
  std::vector<int> bodies_;
};

/// Mass-proportional damping −ρ α v on the selected bodies (dynamic relaxation towards a
/// quasi-static state). Uses the half-step velocity the solver passes.
class MassDamping final : public pd::ExternalForce {
 public:
  MassDamping(double alpha, std::vector<int> bodies) : alpha_(alpha), bodies_(std::move(bodies)) {}
  void set(double alpha) { alpha_ = alpha; }
  void add_forces(const pd::Simulation& sim, const pd::ForceEvaluation&, std::span<double> f) override {
    const auto& P = sim.points();
    const auto& v = sim.state().v;
    for (std::size_t i = 0; i < P.size(); ++i) {
      bool sel = false;
      for (int s : bodies_) sel = sel || s == P.body[i];
      if (!sel) continue;
      for (int c = 0; c < 3; ++c) f[3 * i + c] -= P.density[i] * alpha_ * v[3 * i + c];
    }
  }
  void add_stiffness(const pd::Simulation&, std::span<double>) const override {}

 private:
  double alpha_;
  std::vector<int> bodies_;
};

/// Σ ρ' V v over the points of one body (all bodies for body < 0), summed in point order
/// [kg m/s]; ρ' is the inertia the run integrates with (ρ unless mass-scaled).
inline std::array<double, 3> momentum(const pd::Simulation& sim, int body = -1) {
  const auto& P = sim.points();
  const auto& v = sim.state().v;
  const auto rho = sim.inertia();
  std::array<double, 3> p{0, 0, 0};
  for (std::size_t i = 0; i < P.size(); ++i)
    if (body < 0 || P.body[i] == body)
      for (int c = 0; c < 3; ++c) p[c] += rho[i] * P.volume[i] * v[3 * i + c];
  return p;
}

/// Mass-weighted mean of u over one body [m] (its centre-of-mass displacement).
inline std::array<double, 3> mean_displacement(const pd::Simulation& sim, int body) {
  const auto& P = sim.points();
  const auto& u = sim.state().u;
  std::array<double, 3> s{0, 0, 0};
  double m = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.body[i] == body) {
      const double mi = P.density[i] * P.volume[i];
      m += mi;
      for (int c = 0; c < 3; ++c) s[c] += mi * u[3 * i + c];
    }
  for (double& c : s) c /= m;
  return s;
}

/// Total mass of one body [kg].
inline double body_mass(const pd::Simulation& sim, int body) {
  const auto& P = sim.points();
  double m = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.body[i] == body) m += P.density[i] * P.volume[i];
  return m;
}

}  // namespace test
