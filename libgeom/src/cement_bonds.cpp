// Bonds of scheme 1 (paper §4.3.1): a cylinder between every rock pair closer than the bond
// gap, along the line through the pair's closest points.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "cement_internal.hpp"
#include "geom/enclosed_volume.hpp"
#include "triangle_geometry.hpp"

namespace geom::cement {

namespace {

struct Pair {
  double d = kInf;
  std::array<double, 3> xa{}, xb{};
  bool overlap = false;  // xa, xb: the deepest vertices of b in a and of a in b
};

// Closest points of rocks a and b, if closer than g: the nearest vertex-to-surface pair
// (both ways), refined by alternating projection onto the two surfaces, which moves it to a
// local minimum of the distance between them (the vertex samples are ~0.6 mm apart).
Pair closest_pair(const std::vector<Mesh>& rocks, const SurfaceQuery& q, const std::vector<Box>& box,
                  int a, int b, double g) {
  Pair best;
  auto scan = [&](int from, int to, bool swap) {
    const Mesh& m = rocks[from];
    for (std::size_t v = 0; v < m.num_vertices(); ++v) {
      const double* p = &m.V[3 * v];
      if (!box[to].contains(p, g)) continue;
      const SurfaceQuery::Closest c = q.closest(p, std::min(g, best.d), to);
      if (c.body < 0 || !(c.distance < best.d)) continue;
      best.d = c.distance;
      for (int k = 0; k < 3; ++k)
        (swap ? best.xb : best.xa)[k] = p[k], (swap ? best.xa : best.xb)[k] = c.point[k];
    }
  };
  scan(a, b, false);
  scan(b, a, true);
  if (!(best.d < g)) return best;
  // Rocks pressed into each other (a contact-model packing): no gap to measure. The bond
  // then runs through their overlap, from the vertex of b deepest inside a to the vertex of
  // a deepest inside b (the axis a → b), both on the surfaces.
  Pair deep;
  double depth_a = 0, depth_b = 0;
  auto deepest = [&](int from, int into, double& depth, std::array<double, 3>& x) {
    const Mesh& m = rocks[from];
    for (std::size_t v = 0; v < m.num_vertices(); ++v) {
      const double* p = &m.V[3 * v];
      if (!box[into].contains(p) || !q.inside(p, into)) continue;
      const double d = q.closest(p, kInf, into).distance;
      if (d > depth) depth = d, x = {p[0], p[1], p[2]};
    }
  };
  deepest(a, b, depth_a, deep.xa);
  deepest(b, a, depth_b, deep.xb);
  if (depth_a > 0 && depth_b > 0) {
    deep.d = 0;
    deep.overlap = true;
    std::swap(deep.xa, deep.xb);  // the end in a starts from b's deepest vertex, and so on
    return deep;
  }
  for (int it = 0; it < 50; ++it) {
    const SurfaceQuery::Closest cb = q.closest(best.xa.data(), kInf, b);
    const SurfaceQuery::Closest ca = q.closest(cb.point, kInf, a);
    double moved = 0;
    for (int k = 0; k < 3; ++k) moved = std::max(moved, std::abs(ca.point[k] - best.xa[k]));
    const double d = std::hypot(ca.point[0] - cb.point[0], ca.point[1] - cb.point[1], ca.point[2] - cb.point[2]);
    if (!(d <= best.d)) break;
    best.d = d;
    for (int k = 0; k < 3; ++k) best.xa[k] = ca.point[k], best.xb[k] = cb.point[k];
    if (moved < 1e-10) break;
  }
  return best;
}

// Area of the faces of `from` whose centroid lies within g of rock `to` [m²].
double area_within(const std::vector<Mesh>& rocks, const SurfaceQuery& q, const std::vector<Box>& box,
                   int from, int to, double g) {
  const Mesh& m = rocks[from];
  double area = 0;
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    const double* a = &m.V[3 * m.F[3 * f]];
    const double* b = &m.V[3 * m.F[3 * f + 1]];
    const double* c = &m.V[3 * m.F[3 * f + 2]];
    const double centroid[3] = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3};
    if (!box[to].contains(centroid, g)) continue;
    if (q.closest(centroid, g, to).body < 0) continue;
    double ab[3], ac[3], n[3];
    tri::sub(b, a, ab), tri::sub(c, a, ac), tri::cross(ab, ac, n);
    area += 0.5 * tri::norm(n);
  }
  return area;
}

// Length of the chord of rock `body` from x (on its surface) along direction d into it [m];
// `fallback` when the segment finds no exit (x rounded just outside the surface).
double chord(const SurfaceQuery& q, int body, const std::array<double, 3>& x, const double* d, double reach,
             double fallback) {
  const double eps = 1e-7;
  const double a[3] = {x[0] + eps * d[0], x[1] + eps * d[1], x[2] + eps * d[2]};
  const double b[3] = {x[0] + reach * d[0], x[1] + reach * d[1], x[2] + reach * d[2]};
  thread_local std::vector<SurfaceQuery::Crossing> cross;
  q.segment_crossings(a, b, cross);
  for (const auto& c : cross)
    if (c.body == body && !c.entering) return eps + c.t * (reach - eps);
  return fallback;
}

void make_unit(double* v) {
  const double n = tri::norm(v);
  for (int k = 0; k < 3; ++k) v[k] /= n;
}

}  // namespace

std::vector<Bond> find_bonds(const std::vector<Mesh>& rocks, const SurfaceQuery& q, const CementOptions& opt) {
  const int R = static_cast<int>(rocks.size());
  const double g = opt.bond_gap;
  std::vector<Box> box(R);
  std::vector<double> esd(R);
  for (int r = 0; r < R; ++r) {
    box[r] = box_of(rocks[r]);
    esd[r] = std::cbrt(6.0 * enclosed_volume(rocks[r]) / std::numbers::pi);
  }
  std::vector<std::pair<int, int>> candidates;
  for (int a = 0; a < R; ++a)
    for (int b = a + 1; b < R; ++b)
      if (box[a].near(box[b], g)) candidates.emplace_back(a, b);
  std::vector<Bond> found(candidates.size());
  std::vector<char> is_bond(candidates.size(), 0);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const auto [a, b] = candidates[k];
    const Pair p = closest_pair(rocks, q, box, a, b, g);
    if (!(p.d < g)) continue;
    Bond& bond = found[k];
    bond.a = a, bond.b = b, bond.gap = p.d, bond.xa = p.xa, bond.xb = p.xb;
    // Contact area: the mean of the two rocks' surface areas within the gap of each other.
    bond.area = 0.5 * (area_within(rocks, q, box, a, b, g) + area_within(rocks, q, box, b, a, g));
    if (!(bond.area > 0)) {
      // Mutual region smaller than one face: a bond of a tenth of the gap.
      bond.area = std::numbers::pi * 0.01 * g * g;
    }
    bond.rho = std::sqrt(bond.area / std::numbers::pi);
    bond.cap = opt.max_bond_radius_ratio * std::min(esd[a], esd[b]);
    // Axis: from a's closest point to b's, or through the overlap from b's vertex deepest in
    // a to a's deepest in b; for surfaces that touch (closer than 0.1 µm, or crossing
    // without a vertex inside), along the difference of their normals.
    double e[3] = {p.xb[0] - p.xa[0], p.xb[1] - p.xa[1], p.xb[2] - p.xa[2]};
    if (!p.overlap && p.d < 1e-7) {
      bond.gap = 0;
      const auto na = q.closest(p.xa.data(), kInf, a), nb = q.closest(p.xb.data(), kInf, b);
      for (int c = 0; c < 3; ++c) e[c] = na.normal[c] - nb.normal[c];
    }
    make_unit(e);
    const double me[3] = {-e[0], -e[1], -e[2]};
    const double reach = 2.0 * std::max(esd[a], esd[b]);
    bond.chord_a = chord(q, a, p.xa, me, reach, 0.5 * esd[a]);
    bond.chord_b = chord(q, b, p.xb, e, reach, 0.5 * esd[b]);
    bond.axis = {e[0], e[1], e[2]};
    // Jitter (1 µm) and a random polygon phase: no two Boolean operands share a vertex,
    // an edge or a plane (DESIGN §1).
    std::mt19937_64 rng = stream(opt.seed, 1, std::uint64_t(a) * std::uint64_t(R) + std::uint64_t(b));
    for (int c = 0; c < 3; ++c) bond.jitter_a[c] = 1e-6 * (2 * u01(rng) - 1), bond.jitter_b[c] = 1e-6 * (2 * u01(rng) - 1);
    bond.phase = 2 * std::numbers::pi / opt.bond_segments * u01(rng);
    set_bond_ends(bond, opt.bond_depth_ratio * bond.chord_a, opt.bond_depth_ratio * bond.chord_b);
    is_bond[k] = 1;
  }
  std::vector<Bond> out;
  for (std::size_t k = 0; k < candidates.size(); ++k)
    if (is_bond[k]) out.push_back(std::move(found[k]));
  return out;
}

void set_bond_ends(Bond& bond, double depth_a, double depth_b) {
  for (int c = 0; c < 3; ++c) {
    bond.end_a[c] = bond.xa[c] - depth_a * bond.axis[c] + bond.jitter_a[c];
    bond.end_b[c] = bond.xb[c] + depth_b * bond.axis[c] + bond.jitter_b[c];
    bond.e[c] = bond.end_b[c] - bond.end_a[c];
  }
  bond.length = tri::norm(bond.e.data());
  make_unit(bond.e.data());
  double t[3] = {1, 0, 0};
  if (std::abs(bond.e[0]) > 0.8) t[0] = 0, t[1] = 1;
  tri::cross(bond.e.data(), t, bond.u.data());
  make_unit(bond.u.data());
  tri::cross(bond.e.data(), bond.u.data(), bond.w.data());
  bond.box = Box{};
  for (const auto& end : {bond.end_a, bond.end_b}) {
    const double lo[3] = {end[0] - bond.cap, end[1] - bond.cap, end[2] - bond.cap};
    const double hi[3] = {end[0] + bond.cap, end[1] + bond.cap, end[2] + bond.cap};
    bond.box.add(lo), bond.box.add(hi);
  }
}

double bond_gauge(const Bond& b, int n, const double p[3]) {
  const double r[3] = {p[0] - b.end_a[0], p[1] - b.end_a[1], p[2] - b.end_a[2]};
  const double t = tri::dot(r, b.e.data());
  if (!(t > 0 && t < b.length)) return kInf;
  const double x = tri::dot(r, b.u.data()), y = tri::dot(r, b.w.data());
  if (x == 0 && y == 0) return 0;
  const double a = 2 * std::numbers::pi / n;
  double th = std::atan2(y, x) - b.phase;
  th -= 2 * std::numbers::pi * std::floor(th / (2 * std::numbers::pi));
  const int k = std::min(n - 1, static_cast<int>(th / a));
  // Side k joins the vertices at phase + k a and phase + (k + 1) a: its outward normal
  // points at phase + (k + ½) a, at distance (circumradius) · cos(a/2) from the axis.
  const double phi = b.phase + (k + 0.5) * a;
  const double s = (x * std::cos(phi) + y * std::sin(phi)) / (b.rho * std::cos(0.5 * a));
  return s * b.rho < b.cap ? s : kInf;
}

Mesh bond_mesh(const Bond& b, int n, double radius) {
  Mesh m;
  for (int end = 0; end < 2; ++end) {
    const auto& c = end ? b.end_b : b.end_a;
    for (int i = 0; i < n; ++i) {
      const double th = b.phase + 2 * std::numbers::pi * i / n;
      const double cs = radius * std::cos(th), sn = radius * std::sin(th);
      for (int d = 0; d < 3; ++d) m.V.push_back(c[d] + cs * b.u[d] + sn * b.w[d]);
    }
  }
  m.V.insert(m.V.end(), b.end_a.begin(), b.end_a.end());
  m.V.insert(m.V.end(), b.end_b.begin(), b.end_b.end());
  const int ca = 2 * n, cb = 2 * n + 1;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    // As cylinder_mesh, with e for z: counter-clockwise seen from outside.
    m.F.insert(m.F.end(), {i, j, j + n, i, j + n, i + n, ca, j, i, cb, i + n, j + n});
  }
  return m;
}

}  // namespace geom::cement
