#include "geom/shape_measures.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "shape_measures_eig3.hpp"

namespace geom {

namespace {

using Vec3 = std::array<double, 3>;

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 unit(const Vec3& a) {
  const double n = std::sqrt(dot(a, a));
  return {a[0] / n, a[1] / n, a[2] / n};
}

// A chord counts as perpendicular to an axis when |cos(angle)| < 0.1, the tolerance of
// Bullard's tsquare code (Star::computeWidth / computeThickness) that made the NIST geom files.
constexpr double kPerpendicularCos = 0.1;

Vec3 vertex(const Mesh& mesh, std::size_t i) { return Vec3{mesh.V[3 * i], mesh.V[3 * i + 1], mesh.V[3 * i + 2]}; }

// Zeroth, first and second moments of volume about the vertex mean o.
struct VolumeMoments {
  Vec3 o{0, 0, 0};       // vertex mean [U]
  double vol = 0;        // ∫ dV [U³]
  Vec3 m1{0, 0, 0};      // ∫ (x − o) dV [U⁴]
  double m2[3][3] = {};  // ∫ (x − o)(x − o)ᵀ dV [U⁵]
};

// Volume, centroid and second moments by the signed tetrahedra (o, a, b, c) of each face,
// o = vertex mean (keeps the sums well conditioned away from the origin):
//   V_f = D/6, ∫x dV = V_f (a+b+c)/4, ∫x xᵀ dV = D/120 (a aᵀ + b bᵀ + c cᵀ + S Sᵀ), S = a+b+c,
// D = a·(b×c), positions relative to o.
VolumeMoments volume_moments(const Mesh& mesh) {
  const std::size_t nv = mesh.num_vertices();
  Vec3 o{0, 0, 0};
  for (std::size_t i = 0; i < nv; ++i)
    for (int d = 0; d < 3; ++d) o[d] += mesh.V[3 * i + d];
  for (int d = 0; d < 3; ++d) o[d] /= static_cast<double>(std::max<std::size_t>(nv, 1));
  double vol = 0;
  Vec3 m1{0, 0, 0};
  double m2[3][3] = {};
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    Vec3 q[3];
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = vertex(mesh, mesh.F[3 * f + k]);
      q[k] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
    }
    const double D = dot(q[0], cross(q[1], q[2]));
    const Vec3 S{q[0][0] + q[1][0] + q[2][0], q[0][1] + q[1][1] + q[2][1], q[0][2] + q[1][2] + q[2][2]};
    vol += D / 6.0;
    for (int d = 0; d < 3; ++d) m1[d] += D / 24.0 * S[d];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        m2[i][j] += D / 120.0 * (q[0][i] * q[0][j] + q[1][i] * q[1][j] + q[2][i] * q[2][j] + S[i] * S[j]);
  }
  // Summed in locals, as before the split: accumulating through the struct lets GCC contract
  // the sums into FMAs differently (last bits of the centroid and axes changed).
  VolumeMoments mo;
  mo.o = o;
  mo.vol = vol;
  mo.m1 = m1;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) mo.m2[i][j] = m2[i][j];
  return mo;
}

// Sets the centroid, the equivalent-ellipsoid axes and principal axes, and their ratios.
void equivalent_ellipsoid(const VolumeMoments& mo, ShapeMeasures& out) {
  const Vec3& o = mo.o;
  const double vol = mo.vol;
  const Vec3& m1 = mo.m1;
  const auto& m2 = mo.m2;
  Vec3 cbar{m1[0] / vol, m1[1] / vol, m1[2] / vol};
  for (int d = 0; d < 3; ++d) out.centroid[d] = o[d] + cbar[d];
  double C[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) C[i][j] = m2[i][j] / vol - cbar[i] * cbar[j];
  // λ₁ ≥ λ₂ ≥ λ₃ of the covariance; a solid ellipsoid has ∫x² dV / V = a²/5.
  const auto lambda = detail::sym3_eigenvalues(C[0][0], C[1][1], C[2][2], C[0][1], C[0][2], C[1][2]);
  for (int k = 0; k < 3; ++k) out.ellipsoid_axes[k] = std::sqrt(5.0 * std::max(0.0, lambda[k]));
  // Axes of a and c from their eigenvalues, b completing a right-handed orthonormal frame.
  out.principal_axes[0] = detail::sym3_eigenvector(C[0][0], C[1][1], C[2][2], C[0][1], C[0][2], C[1][2], lambda[0]);
  out.principal_axes[2] = detail::sym3_eigenvector(C[0][0], C[1][1], C[2][2], C[0][1], C[0][2], C[1][2], lambda[2]);
  {
    auto& ax = out.principal_axes;
    const double ca = dot(ax[2], ax[0]);
    ax[2] = unit({ax[2][0] - ca * ax[0][0], ax[2][1] - ca * ax[0][1], ax[2][2] - ca * ax[0][2]});
    ax[1] = cross(ax[2], ax[0]);
  }
  out.b_over_a = out.ellipsoid_axes[1] / out.ellipsoid_axes[0];
  out.c_over_b = out.ellipsoid_axes[2] / out.ellipsoid_axes[1];
  out.c_over_a = out.ellipsoid_axes[2] / out.ellipsoid_axes[0];
}

// L and its direction.
struct Diameter {
  double length = 0;     // [U]
  Vec3 axis{0, 0, 0};    // unit vector from the first vertex of the longest pair to the second
};

// L: diameter of the vertex set (distance is convex, so a polyhedron's diameter is attained
// at two vertices).
Diameter diameter(const Mesh& mesh, const Vec3& o) {
  const std::size_t nv = mesh.num_vertices();
  // Every chord below is at most ρ_i + ρ_j long, ρ = distance from the vertex mean o; with
  // the vertices sorted by decreasing ρ the pair loops stop as soon as that bound cannot beat
  // the best chord so far (exact, and ~50× fewer pairs for a rock). Ties in ρ keep index order.
  std::vector<std::size_t> order(nv);
  std::vector<double> rho(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    order[i] = i;
    const Vec3 p = vertex(mesh, i);
    rho[i] = std::sqrt((p[0] - o[0]) * (p[0] - o[0]) + (p[1] - o[1]) * (p[1] - o[1]) + (p[2] - o[2]) * (p[2] - o[2]));
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return rho[x] > rho[y]; });
  // Visits the pairs (order[p], order[q]), q > p, that may be longer than sqrt(best2()).
  const auto for_pairs = [&](const auto& best2, const auto& visit) {
    for (std::size_t p = 0; p + 1 < nv; ++p) {
      const double rp = rho[order[p]];
      if ((rp + rho[order[p + 1]]) * (rp + rho[order[p + 1]]) <= best2()) break;
      for (std::size_t q = p + 1; q < nv; ++q) {
        const double bound = rp + rho[order[q]];
        if (bound * bound <= best2()) break;
        visit(order[p], order[q]);
      }
    }
  };

  double best = 0;
  std::size_t bi = 0, bj = 0;
  for_pairs([&] { return best; },
            [&](std::size_t i, std::size_t j) {
              const double* a = &mesh.V[3 * i];
              const double* b = &mesh.V[3 * j];
              const double d2 = (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                (a[2] - b[2]) * (a[2] - b[2]);
              if (d2 > best) {
                best = d2;
                bi = i;
                bj = j;
              }
            });
  Diameter out;
  out.length = std::sqrt(best);
  const Vec3 pi = vertex(mesh, bi), pj = vertex(mesh, bj);
  out.axis = unit({pj[0] - pi[0], pj[1] - pi[1], pj[2] - pi[2]});
  return out;
}

// W and T with their directions.
struct PerpendicularChords {
  double width = 0, thickness = 0;                    // [U]
  Vec3 width_axis{0, 0, 0}, thickness_axis{0, 0, 0};  // unit vectors (zero when no chord)
};

// W and T as in Bullard's code for the NIST geom files: the longest vertex-to-vertex chord
// whose direction makes |cos| < 0.1 with L (W), and with both L and W (T). Such a chord d has
// |d·l| < 0.1 |d| ≤ 0.1 L, so only pairs within 0.1 L of each other along l are candidates:
// with the vertices sorted by d·l, a window of ~20 % of the pairs.
PerpendicularChords perpendicular_chords(const Mesh& mesh, const Diameter& L) {
  const std::size_t nv = mesh.num_vertices();
  const Vec3& l = L.axis;
  std::vector<double> h(nv);
  std::vector<std::size_t> by_h(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    by_h[i] = i;
    h[i] = dot(vertex(mesh, i), l);
  }
  std::stable_sort(by_h.begin(), by_h.end(), [&](std::size_t x, std::size_t y) { return h[x] < h[y]; });
  const double window = kPerpendicularCos * L.length;
  const auto longest_chord = [&](const Vec3* axes, int n_axes, Vec3& dir) {
    double best2 = 0;
    for (std::size_t p = 0; p < nv; ++p) {
      const std::size_t i = by_h[p];
      const double* a = &mesh.V[3 * i];
      for (std::size_t q = p + 1; q < nv && h[by_h[q]] - h[i] < window; ++q) {
        const double* b = &mesh.V[3 * by_h[q]];
        const Vec3 d{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const double d2 = dot(d, d);
        if (d2 <= best2) continue;
        bool perpendicular = true;
        for (int k = 0; k < n_axes && perpendicular; ++k) {
          const double c = dot(d, axes[k]);
          perpendicular = c * c < kPerpendicularCos * kPerpendicularCos * d2;
        }
        if (!perpendicular) continue;
        best2 = d2;
        dir = d;
      }
    }
    dir = best2 > 0 ? unit(dir) : Vec3{0, 0, 0};
    return std::sqrt(best2);
  };
  PerpendicularChords out;
  out.width = longest_chord(&l, 1, out.width_axis);
  const Vec3 lw[2] = {l, out.width_axis};
  out.thickness = longest_chord(lw, 2, out.thickness_axis);
  return out;
}

}  // namespace

ShapeMeasures shape_measures(const Mesh& mesh) {
  ShapeMeasures out;
  const VolumeMoments mo = volume_moments(mesh);
  if (!(mo.vol > 0.0))
    throw InputError("shape_measures: enclosed volume " + std::to_string(mo.vol) +
                     " is not positive; the surface must be closed and oriented outward");
  out.volume = enclosed_volume(mesh);
  out.esd = std::cbrt(6.0 * out.volume / std::numbers::pi);
  equivalent_ellipsoid(mo, out);

  const Diameter L = diameter(mesh, mo.o);
  out.length = L.length;
  const PerpendicularChords WT = perpendicular_chords(mesh, L);
  out.width = WT.width;
  out.thickness = WT.thickness;
  out.length_axis = L.axis;
  out.width_axis = WT.width_axis;
  out.thickness_axis = WT.thickness_axis;
  out.l_over_t = out.length / out.thickness;
  out.w_over_t = out.width / out.thickness;
  out.w_over_l = out.width / out.length;
  out.t_over_w = out.thickness / out.width;
  return out;
}

}  // namespace geom
