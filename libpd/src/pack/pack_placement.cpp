#include "pd/pack_placement.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "geom/error.hpp"
#include "pd/cell_grid.hpp"
#include "pd/rigid_body.hpp"
#include "format_number.hpp"

namespace pd {

namespace {

using geom::InputError;

using detail::num;

// Uniform in [0, 1) from the generator's 64 bits (STYLE: no std distributions).
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

void rotate(const std::array<double, 9>& R, const double* a, double* out) {
  for (int r = 0; r < 3; ++r) out[r] = R[3 * r] * a[0] + R[3 * r + 1] * a[1] + R[3 * r + 2] * a[2];
}

// Placed point balls in the cell grid, for the overlap test of a trial position.
class BallGrid {
 public:
  // @param reach  2 r_max + gap: the farthest a placed ball's centre can be from a trial one's
  //               while the two come closer than the gap
  BallGrid(const std::array<double, 3>& lo, const std::array<double, 3>& hi, double reach, std::size_t expected)
      : grid_(lo, hi, reach, expected) {}
  void add(double x, double y, double z, double r) {
    const std::array<double, 4> b{x, y, z, r};
    grid_.insert(static_cast<std::uint32_t>(balls_.size()), b.data());
    balls_.push_back(b);
  }
  // Whether a ball at (x, y, z) of radius r comes closer than `gap` to a placed ball.
  bool hits(double x, double y, double z, double r, double gap) const {
    const double q[3] = {x, y, z};
    return grid_.any_around(q, [&](std::uint32_t id) {
      const auto& b = balls_[id];
      const double D = r + b[3] + gap;
      const double dx = b[0] - x, dy = b[1] - y, dz = b[2] - z;
      return dx * dx + dy * dy + dz * dz < D * D;
    });
  }

 private:
  CellGrid grid_;
  std::vector<std::array<double, 4>> balls_;
};

// The number of source bodies, after checking that there are some and the options.
int check_placement(const Model& particles, const PlacementOptions& opt) {
  const int S = static_cast<int>(particles.bodies.size());
  if (S == 0) throw InputError("pack: the particles file holds no particles (no bodies); make some with mesh2points");
  if (opt.count < 1) throw InputError("pack: --count " + std::to_string(opt.count) + " must be at least 1");
  if (!(opt.mould.diameter > 0) || !std::isfinite(opt.mould.diameter))
    throw InputError("pack: mould diameter " + num(opt.mould.diameter) + " m must be positive (the paper: 0.05)");
  if (!(opt.scale_min > 0) || !(opt.scale_max >= opt.scale_min) || !std::isfinite(opt.scale_max))
    throw InputError("pack: scale range " + num(opt.scale_min) + ":" + num(opt.scale_max) +
                     " must be positive and ordered MIN:MAX");
  if (!(opt.gap >= 0) || !std::isfinite(opt.gap)) throw InputError("pack: gap " + num(opt.gap) + " m must be ≥ 0");
  return S;
}

}  // namespace

Placement initial_placement(const Model& particles, const PlacementOptions& opt) {
  const int S = check_placement(particles, opt);
  const Points& P = particles.points;
  // Per source body: volume centroid, surface points relative to it.
  std::vector<double> vol(S, 0.0), c(3 * S, 0.0);
  std::vector<std::vector<std::uint32_t>> surf(S);
  std::vector<double> spacing;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const int b = P.body[i];
    vol[b] += P.volume[i];
    for (int d = 0; d < 3; ++d) c[3 * b + d] += P.volume[i] * P.x[3 * i + d];
    if (P.surface[i]) {
      surf[b].push_back(static_cast<std::uint32_t>(i));
      spacing.push_back(std::cbrt(P.volume[i]));
    }
  }
  for (int b = 0; b < S; ++b) {
    const std::string& name = particles.bodies.name[b];
    if (particles.bodies.kind[b] == static_cast<int>(BodyKind::platen))
      throw InputError("pack: body " + std::to_string(b) + " ('" + name + "') is a platen; pack takes rock particles");
    if (!(vol[b] > 0))
      throw InputError("pack: body " + std::to_string(b) + " ('" + name + "') has no points; remake the particles file");
    if (surf[b].empty())
      throw InputError("pack: body " + std::to_string(b) + " ('" + name +
                       "') has no surface points; remake the particles file with mesh2points");
    for (int d = 0; d < 3; ++d) c[3 * b + d] /= vol[b];
  }
  std::nth_element(spacing.begin(), spacing.begin() + spacing.size() / 2, spacing.end());
  const double gap = opt.gap > 0 ? opt.gap : spacing[spacing.size() / 2];
  double r_max = 0;
  for (double r : P.radius) r_max = std::max(r_max, r);
  r_max *= opt.scale_max;

  Placement out;
  out.gap = gap;
  out.source_centroid = c;
  const double R = 0.5 * opt.mould.diameter;
  std::mt19937_64 rng(opt.seed);
  // Scales first: the column's height follows from the particles' total volume.
  std::vector<double> scales(opt.count);
  double volume = 0;
  for (int k = 0; k < opt.count; ++k) {
    scales[k] = opt.scale_min + (opt.scale_max - opt.scale_min) * uniform(rng);
    volume += vol[k % S] * scales[k] * scales[k] * scales[k];
  }
  double top = opt.mould.floor_z + volume / (opt.fraction * std::numbers::pi * R * R);
  // The balls fill the mould up to about the column's height (any above a raised top: top cells).
  std::size_t expected_balls = 0;
  for (int k = 0; k < opt.count; ++k) expected_balls += surf[k % S].size();
  BallGrid balls({-R, -R, opt.mould.floor_z}, {R, R, top}, 2 * r_max + gap, expected_balls);
  std::vector<double> p;  // rotated, scaled surface points relative to the centroid, and radii
  for (int k = 0; k < opt.count; ++k) {
    const int s = k % S;
    const double scale = scales[k];
    Quaternion q{1, 0, 0, 0};
    double narrowest = std::numeric_limits<double>::infinity();
    double x = 0, y = 0, z = 0;
    bool placed = false, fitted = false;
    int rotations = 0;
    for (int t = 0; t < opt.tries && !placed; ++t) {
      // A rotation that fits the mould's width (redrawn, up to rotation_tries in all).
      double extent = std::numeric_limits<double>::infinity();
      while (!(extent + gap < R) && rotations < opt.rotation_tries) {
        ++rotations;
        const double u1 = uniform(rng), u2 = uniform(rng), u3 = uniform(rng);
        q = random_rotation(u1, u2, u3);
        const auto M = rotation_matrix(q);
        p.clear();
        extent = 0;
        for (std::uint32_t i : surf[s]) {
          const double rel[3] = {scale * (P.x[3 * i] - c[3 * s]), scale * (P.x[3 * i + 1] - c[3 * s + 1]),
                                 scale * (P.x[3 * i + 2] - c[3 * s + 2])};
          double w[3];
          rotate(M, rel, w);
          const double r = scale * P.radius[i];
          p.insert(p.end(), {w[0], w[1], w[2], r});
          extent = std::max(extent, std::sqrt(w[0] * w[0] + w[1] * w[1]) + r);
        }
        narrowest = std::min(narrowest, extent);
      }
      if (!(extent + gap < R)) break;
      fitted = true;
      rotations = 0;  // a fitting rotation resets the budget for the next try
      // Centroid uniformly over the disc where the particle keeps the gap from the wall …
      const double rho_max = R - extent - gap;
      do {
        x = (2 * uniform(rng) - 1) * rho_max;
        y = (2 * uniform(rng) - 1) * rho_max;
      } while (x * x + y * y > rho_max * rho_max);
      // … and the height uniformly where it keeps the gap from the floor, below the top.
      double z_lo = -std::numeric_limits<double>::infinity();
      double z_hi = top;
      for (std::size_t i = 0; i < p.size(); i += 4) {
        z_lo = std::max(z_lo, opt.mould.floor_z + gap + p[i + 3] - p[i + 2]);
        z_hi = std::min(z_hi, top - p[i + 3] - p[i + 2]);
      }
      z = z_lo + std::max(0.0, z_hi - z_lo) * uniform(rng);
      placed = true;
      for (std::size_t i = 0; i < p.size() && placed; i += 4)
        if (balls.hits(x + p[i], y + p[i + 1], z + p[i + 2], p[i + 3], gap)) placed = false;
    }
    if (!fitted)
      throw InputError("pack: the mould (diameter " + num(opt.mould.diameter) + " m) is narrower than particle '" +
                       particles.bodies.name[s] + "', which needs at least " + num(2 * (narrowest + gap)) + " m in " +
                       std::to_string(opt.rotation_tries) + " random orientations; widen --mould-diameter");
    if (!placed) {
      // No room below the top: raise it by a quarter of the particle's size and try again.
      top += 0.25 * std::cbrt(vol[s]) * scale;
      --k;
      continue;
    }
    for (std::size_t i = 0; i < p.size(); i += 4) balls.add(x + p[i], y + p[i + 1], z + p[i + 2], p[i + 3]);
    out.source.push_back(s);
    out.scale.push_back(scale);
    out.rotation.insert(out.rotation.end(), q.begin(), q.end());
    out.centroid.insert(out.centroid.end(), {x, y, z});
  }
  return out;
}

Model placed_model(const Model& particles, const Placement& pl) {
  Model m;
  m.info.stage = Stage::packing;
  m.materials = particles.materials;
  const Points& P = particles.points;
  const std::size_t S = particles.bodies.size();
  std::vector<std::vector<std::uint32_t>> points_of(S);
  for (std::size_t i = 0; i < P.size(); ++i) points_of[P.body[i]].push_back(static_cast<std::uint32_t>(i));
  for (std::size_t k = 0; k < pl.size(); ++k) {
    const int s = pl.source[k];
    const double sc = pl.scale[k];
    const auto R = rotation_matrix({pl.rotation[4 * k], pl.rotation[4 * k + 1], pl.rotation[4 * k + 2], pl.rotation[4 * k + 3]});
    const double* cs = &pl.source_centroid[3 * s];
    const double* ck = &pl.centroid[3 * k];
    auto place = [&](const double* x, double* out) {
      const double rel[3] = {sc * (x[0] - cs[0]), sc * (x[1] - cs[1]), sc * (x[2] - cs[2])};
      rotate(R, rel, out);
      for (int d = 0; d < 3; ++d) out[d] += ck[d];
    };
    Points& Q = m.points;
    for (std::uint32_t i : points_of[s]) {
      double y[3], n[3];
      place(&P.x[3 * i], y);
      rotate(R, &P.normal[3 * i], n);
      Q.x.insert(Q.x.end(), y, y + 3);
      Q.normal.insert(Q.normal.end(), n, n + 3);
      Q.volume.push_back(sc * sc * sc * P.volume[i]);
      Q.radius.push_back(sc * P.radius[i]);
      Q.body.push_back(static_cast<int>(k));
      Q.surface.push_back(P.surface[i]);
    }
    Bodies& B = m.bodies;
    B.kind.push_back(particles.bodies.kind[s]);
    B.material.push_back(particles.bodies.material[s]);
    B.name.push_back(particles.bodies.name[s] + "#" + std::to_string(k));
    B.volume_correction.push_back(particles.bodies.volume_correction.empty() ? 1.0 : particles.bodies.volume_correction[s]);
    geom::Mesh mesh = particles.bodies.surface[s];
    for (std::size_t v = 0; v < mesh.V.size(); v += 3) {
      double y[3];
      place(&mesh.V[v], y);
      for (int d = 0; d < 3; ++d) mesh.V[v + d] = y[d];
    }
    B.surface.push_back(std::move(mesh));
  }
  return m;
}

}  // namespace pd
