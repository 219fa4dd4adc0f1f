#pragma once
/// @file test_cement_packing.hpp
/// Test packings for `cement` until the `pack` tool lands (header-only, so that
/// bench/bench_cement.cpp can use it too).
///
/// What they are: rockgen rocks (the NIST-fitted shape model, 1,280-face meshes: level 3, whose
/// 0.7 mm edges lie far below the tests' 3–5 mm points; level 4's 5,120 faces cost the cement
/// tests 27 % more CPU for the same outcomes, measured 2026-12-25) deposited
/// one at a time into a cylindrical mould by a geometric rule, not by dynamics. Each rock
/// tries `starts` random horizontal positions and orientations above the pile; from each it
/// descends in steps (straight down, or down slopes of 45°, 20° or 5° in six directions) as
/// long as it stays clear of the floor, the wall and the rocks below, halving the step when
/// no move is free (down to 0.02 mm); once settled it tries small random turns (≤ 8°) that
/// let it sink 0.1 mm further (rolling into its pocket) and descends again, up to `turns`
/// times. The start that ends lowest is kept, and the rock never moves again: a sequential
/// "drop and roll" deposition without friction, compaction or rearrangement. Clearance is
/// tested exactly for the meshes as drawn (StarRadius) on rockgen's level-3 vertex subset
/// of each rock, both ways, with `clearance` as margin; edge-to-edge contacts between those
/// vertices escape it, so neighbours end up at gaps of ≈ 0.05 mm or overlapping a little
/// (measured: 21 overlapping pairs of 70 rocks, the largest overlap 0.12 mm³; 64 pairs at
/// level 4) — like the small penetrations of a contact-model packing, which `cement` must
/// handle. Rock fraction (measured, not tuned): 0.45 in the central region for 70 rocks of 14–20 mm in 50 mm (the paper's
/// dynamic packing: 0.52; this one is looser).
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "geom/rockgen.hpp"
#include "geom/star_radius.hpp"
#include "geom/write_stl.hpp"
#include "pd/model.hpp"
#include "pd/particles_from_surfaces.hpp"
#include "pd/read_model.hpp"
#include "pd/write_model.hpp"

namespace cement_test {

struct PackingOptions {
  int count = 70;               ///< rocks (paper: 70)
  double esd_min = 0.014;       ///< [m]
  double esd_max = 0.020;       ///< [m]
  double mould_diameter = 0.05; ///< [m]
  double clearance = 0.05e-3;   ///< least gap kept between rocks, wall and floor [m]
  int starts = 32;              ///< random starts (place and turn) per rock; the lowest is kept
  int turns = 30;               ///< rolling turns per start once settled
  int level = 3;                ///< icosphere level of the rocks (3: 1,280 faces)
  std::uint64_t seed = 7;
  double spacing = 0.003;       ///< point spacing of the rocks (mesh2points, tet) [m]
};

namespace detail {

inline double u01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

struct Rock {
  geom::Mesh mesh;              // local frame (centroid at the origin) [m]
  std::array<double, 3> star{};
  std::vector<double> probe;    // level-3 vertex subset, local [m]
  double rmax = 0;              // about the star centre [m]
};

// A rock in some orientation: its vertices and probes turned by Q (row-major), relative to
// its centroid; world position = t + these.
struct Turned {
  std::array<double, 9> Q{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::vector<double> V, probe;  // #V×3, #probe×3 [m]
  std::array<double, 3> star{};  // turned star centre [m]
};

inline Turned turned(const Rock& r, const std::array<double, 9>& Q) {
  Turned u;
  u.Q = Q;
  auto rot = [&](const double* v, double* out) {
    for (int d = 0; d < 3; ++d) out[d] = Q[3 * d] * v[0] + Q[3 * d + 1] * v[1] + Q[3 * d + 2] * v[2];
  };
  u.V.resize(r.mesh.V.size());
  for (std::size_t v = 0; v < r.mesh.num_vertices(); ++v) rot(&r.mesh.V[3 * v], &u.V[3 * v]);
  u.probe.resize(r.probe.size());
  for (std::size_t v = 0; v < r.probe.size() / 3; ++v) rot(&r.probe[3 * v], &u.probe[3 * v]);
  rot(r.star.data(), u.star.data());
  return u;
}

// A placed rock: world probes and star centre, and its turn for radius look-ups.
struct Placed {
  int index = 0;
  std::array<double, 9> Q{};
  std::vector<double> probe;
  std::array<double, 3> star{};
};

// Q^T e: a world direction in the rock's own frame.
inline void back(const std::array<double, 9>& Q, const double* e, double* out) {
  for (int d = 0; d < 3; ++d) out[d] = Q[d] * e[0] + Q[3 + d] * e[1] + Q[6 + d] * e[2];
}

// Whether rock i, turned as u and moved by t, is clear of the floor, the wall and the placed
// rocks (the clearance as margin).
inline bool clear(const std::vector<Rock>& rocks, const std::vector<geom::StarRadius>& star,
                  const std::vector<Placed>& placed, int i, const Turned& u,
                  const std::array<double, 3>& t, const PackingOptions& o) {
  const double c = o.clearance, R = 0.5 * o.mould_diameter - c;
  for (std::size_t v = 0; v < u.V.size() / 3; ++v) {
    const double x = u.V[3 * v] + t[0], y = u.V[3 * v + 1] + t[1], z = u.V[3 * v + 2] + t[2];
    if (z < c || x * x + y * y > R * R) return false;
  }
  const double ci[3] = {u.star[0] + t[0], u.star[1] + t[1], u.star[2] + t[2]};
  const double ri = rocks[i].rmax;
  for (const Placed& p : placed) {
    const double rj = rocks[p.index].rmax;
    const double e[3] = {ci[0] - p.star[0], ci[1] - p.star[1], ci[2] - p.star[2]};
    const double reach = ri + rj + c;
    if (e[0] * e[0] + e[1] * e[1] + e[2] * e[2] > reach * reach) continue;
    // Probes of rock i in rock j.
    const double rj2 = (rj + c) * (rj + c);
    for (std::size_t v = 0; v < u.probe.size() / 3; ++v) {
      const double w[3] = {u.probe[3 * v] + t[0] - p.star[0], u.probe[3 * v + 1] + t[1] - p.star[1],
                           u.probe[3 * v + 2] + t[2] - p.star[2]};
      const double d2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
      if (d2 >= rj2) continue;
      double l[3];
      back(p.Q, w, l);
      const double rad = star[p.index].radius(l) + c;
      if (d2 < rad * rad) return false;
    }
    // Probes of rock j in rock i.
    const double ri2 = (ri + c) * (ri + c);
    for (std::size_t v = 0; v < p.probe.size() / 3; ++v) {
      const double w[3] = {p.probe[3 * v] - ci[0], p.probe[3 * v + 1] - ci[1], p.probe[3 * v + 2] - ci[2]};
      const double d2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
      if (d2 >= ri2) continue;
      double l[3];
      back(u.Q, w, l);
      const double rad = star[i].radius(l) + c;
      if (d2 < rad * rad) return false;
    }
  }
  return true;
}

// Uniformly random rotation (Shoemake's uniform unit quaternion), row-major.
inline std::array<double, 9> random_turn(std::mt19937_64& rng) {
  const double u1 = u01(rng), u2 = 2 * std::numbers::pi * u01(rng), u3 = 2 * std::numbers::pi * u01(rng);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const double w = a * std::sin(u2), x = a * std::cos(u2), y = b * std::sin(u3), z = b * std::cos(u3);
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

// A random turn of at most `amax` about a uniformly random axis, applied after Q.
inline std::array<double, 9> small_turn(const std::array<double, 9>& Q, double amax, std::mt19937_64& rng) {
  double ax[3], n2;
  do {
    for (double& a : ax) a = 2 * u01(rng) - 1;
    n2 = ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2];
  } while (n2 > 1 || n2 < 1e-6);
  for (double& a : ax) a /= std::sqrt(n2);
  const double th = amax * (2 * u01(rng) - 1), cs = std::cos(th), sn = std::sin(th), C = 1 - cs;
  const double x = ax[0], y = ax[1], z = ax[2];
  const double R[9] = {cs + x * x * C,     x * y * C - z * sn, x * z * C + y * sn,
                       y * x * C + z * sn, cs + y * y * C,     y * z * C - x * sn,
                       z * x * C - y * sn, z * y * C + x * sn, cs + z * z * C};
  std::array<double, 9> out{};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int k = 0; k < 3; ++k) out[3 * a + b] += R[3 * a + k] * Q[3 * k + b];
  return out;
}

}  // namespace detail

/// Deposits the rocks (see the file comment) and returns their meshes at their final place.
inline std::vector<geom::Mesh> deposit_rocks(const PackingOptions& o) {
  geom::RockgenOptions ro;
  ro.count = o.count, ro.esd_min = o.esd_min, ro.esd_max = o.esd_max, ro.seed = o.seed;
  ro.level = o.level;
  geom::RockgenStats stats;
  std::vector<geom::Mesh> meshes = geom::generate_rocks(ro, &stats);
  std::vector<detail::Rock> rocks(o.count);
  std::vector<geom::StarRadius> star;
  const std::size_t probes = std::min<std::size_t>(642, meshes[0].num_vertices());  // level-3 prefix
  for (int i = 0; i < o.count; ++i) {
    auto& r = rocks[i];
    r.mesh = meshes[i];
    r.star = stats.star_centre[i];
    r.probe.assign(r.mesh.V.begin(), r.mesh.V.begin() + 3 * probes);
    star.emplace_back(r.mesh, r.star);
    r.rmax = 0;
    for (std::size_t v = 0; v < r.mesh.num_vertices(); ++v)
      r.rmax = std::max(r.rmax, std::hypot(r.mesh.V[3 * v] - r.star[0], r.mesh.V[3 * v + 1] - r.star[1],
                                           r.mesh.V[3 * v + 2] - r.star[2]));
  }
  std::vector<detail::Placed> placed;
  std::vector<detail::Turned> final_turn(o.count);
  std::vector<std::array<double, 3>> final_t(o.count);
  std::mt19937_64 rng(o.seed * 7919 + 17);
  double top = 0;
  for (int i = 0; i < o.count; ++i) {
    const detail::Rock& r = rocks[i];
    double rc = 0;  // centroid radius, any orientation
    for (std::size_t v = 0; v < r.mesh.num_vertices(); ++v)
      rc = std::max(rc, std::hypot(r.mesh.V[3 * v], r.mesh.V[3 * v + 1], r.mesh.V[3 * v + 2]));
    const double R = std::max(0.0, 0.5 * o.mould_diameter - o.clearance - rc);
    std::vector<std::array<double, 9>> Q(o.starts);
    std::vector<std::array<double, 3>> t(o.starts);
    std::vector<double> phase(o.starts);
    for (int s = 0; s < o.starts; ++s) {
      const double rho = R * std::sqrt(detail::u01(rng)), th = 2 * std::numbers::pi * detail::u01(rng);
      Q[s] = detail::random_turn(rng);
      t[s] = {rho * std::cos(th), rho * std::sin(th), top + rc + 1e-3};
      phase[s] = 2 * std::numbers::pi * detail::u01(rng);
    }
    std::vector<detail::Turned> turn(o.starts);
#pragma omp parallel for schedule(dynamic, 1)
    for (int s = 0; s < o.starts; ++s) {
      std::mt19937_64 srng(o.seed * 1000003 + i * 1009 + s);
      turn[s] = detail::turned(r, Q[s]);
      for (int round = 0;; ++round) {
        for (double step = 3e-3; step > 0.02e-3;) {
          bool moved = false;
          // Straight down, then down a slope of 45, 20 or 5 degrees in six directions (in
          // order of descent, so the first clear move is the lowest): a rock resting on a
          // convex top slides off it along the shallow slopes.
          for (int k = -1; k < 18 && !moved; ++k) {
            std::array<double, 3> c = t[s];
            if (k < 0) {
              c[2] -= step;
            } else {
              const double a = phase[s] + (k % 6) * std::numbers::pi / 3;
              const double slope = std::numbers::pi / 180 * (k < 6 ? 45 : k < 12 ? 20 : 5);
              c[0] += step * std::cos(slope) * std::cos(a), c[1] += step * std::cos(slope) * std::sin(a);
              c[2] -= step * std::sin(slope);
            }
            if (detail::clear(rocks, star, placed, i, turn[s], c, o)) t[s] = c, moved = true;
          }
          if (!moved) step *= 0.5;
        }
        // Settled: try small turns (up to 8°) that let it sink 0.1 mm further (rolling into
        // the pocket), at most o.turns times.
        if (round >= o.turns) break;
        bool turned = false;
        for (int k = 0; k < 8 && !turned; ++k) {
          const detail::Turned u = detail::turned(r, detail::small_turn(turn[s].Q, 8.0 * std::numbers::pi / 180, srng));
          std::array<double, 3> c = t[s];
          c[2] -= 1e-4;
          if (detail::clear(rocks, star, placed, i, u, c, o)) turn[s] = u, t[s] = c, turned = true;
        }
        if (!turned) break;
      }
    }
    int best = 0;  // the lowest centroid
    for (int s = 1; s < o.starts; ++s)
      if (t[s][2] < t[best][2]) best = s;
    final_turn[i] = std::move(turn[best]);
    final_t[i] = t[best];
    const detail::Turned& u = final_turn[i];
    detail::Placed p;
    p.index = i;
    p.Q = u.Q;
    p.probe = u.probe;
    for (std::size_t v = 0; v < p.probe.size(); ++v) p.probe[v] += final_t[i][v % 3];
    for (int d = 0; d < 3; ++d) p.star[d] = u.star[d] + final_t[i][d];
    placed.push_back(std::move(p));
    for (std::size_t v = 0; v < u.V.size() / 3; ++v) top = std::max(top, u.V[3 * v + 2] + final_t[i][2]);
  }
  for (int i = 0; i < o.count; ++i)
    for (std::size_t v = 0; v < meshes[i].V.size(); ++v)
      meshes[i].V[v] = final_turn[i].V[v] + final_t[i][v % 3];
  return meshes;
}

/// The deposited rocks as a packing-stage model: each rock discretised as mesh2points does
/// (particles_from_surfaces, tet, via binary STL files in `dir`), /packing filled with the
/// mould and identity transforms (rock fraction left 0: cement measures it). Cached: the
/// file `dir/packing.h5` is read back when present (several tests share one packing); a
/// lock file lets one process make it while the others wait.
inline pd::Model test_packing(const PackingOptions& o, const std::filesystem::path& dir) {
  const auto file = dir / "packing.h5";
  if (std::filesystem::exists(file)) return pd::read_model(file.string());
  std::filesystem::create_directories(dir);
  // One maker at a time (ctest runs test processes in parallel): the others wait on the
  // lock, then read the file it wrote.
  const int lock = ::open((dir / "packing.lock").c_str(), O_CREAT | O_RDWR, 0644);
  if (lock >= 0) ::flock(lock, LOCK_EX);
  struct Unlock {
    int fd;
    ~Unlock() {
      if (fd >= 0) ::flock(fd, LOCK_UN), ::close(fd);
    }
  } unlock{lock};
  if (std::filesystem::exists(file)) return pd::read_model(file.string());
  const std::vector<geom::Mesh> rocks = deposit_rocks(o);
  std::vector<std::string> files;
  for (std::size_t i = 0; i < rocks.size(); ++i) {
    files.push_back((dir / ("rock" + std::to_string(1000 + i).substr(1) + ".stl")).string());
    geom::write_stl(rocks[i], files.back(), "cement test packing rock");
  }
  pd::ParticleOptions po;
  po.spacing = o.spacing;
  pd::Model m = pd::particles_from_surfaces(files, po);
  m.info.stage = pd::Stage::packing;
  m.info.creator = "cement test packing (tests/pd/test_cement_packing.hpp)";
  pd::PackingInfo p;
  const std::size_t B = m.bodies.size();
  p.rotation.assign(4 * B, 0.0);
  for (std::size_t b = 0; b < B; ++b) p.rotation[4 * b] = 1.0;
  p.translation.assign(3 * B, 0.0);
  p.model = "deposition";
  p.mould_diameter = o.mould_diameter;
  p.mould_floor_z = 0.0;
  p.seed = o.seed;
  m.packing = p;
  const std::string tmp = (dir / ("packing.h5." + std::to_string(::getpid()))).string();
  pd::write_model(tmp, m);
  std::filesystem::rename(tmp, file);
  return m;
}

}  // namespace cement_test
