#include "pd/surface_normals.hpp"

#include <cmath>

#include "parallel.hpp"

namespace pd {

namespace {

// Writes the normalised v to out (zero if v is zero); returns |v|.
double normalise(const double* v, double* out) {
  const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int q = 0; q < 3; ++q) out[q] = len > 0 ? v[q] / len : 0.0;
  return len;
}

}  // namespace

void current_normals(std::span<const double> x, std::span<const double> y, std::span<const double> volume,
                     std::span<const double> reference_normal, NormalMethod method, const NormalRequest& request,
                     std::span<double> normals, std::span<std::uint8_t> from_gradient) {
  const std::size_t P = request.points.size();
#pragma omp parallel for schedule(static) if (P >= detail::kParallelMinPoints)
  for (std::size_t p = 0; p < P; ++p) {
    const std::uint32_t i = request.points[p];
    double* out = &normals[3 * p];
    const double* n0 = reference_normal.empty() ? nullptr : &reference_normal[3 * i];
    const bool has_n0 = n0 && (n0[0] != 0 || n0[1] != 0 || n0[2] != 0);
    // Family sums: V, Σ V η (centroid offset), A = Σ V η ⊗ ξ, K = Σ V ξ ⊗ ξ.
    double vol = 0, eta_sum[3] = {0, 0, 0}, A[9] = {}, K[9] = {};
    for (std::uint64_t e = request.neighbor_offset[p]; e < request.neighbor_offset[p + 1]; ++e) {
      const std::uint32_t k = request.neighbor[e];
      const double V = volume[k];
      double eta[3], xi[3];
      for (int q = 0; q < 3; ++q) {
        eta[q] = y[3 * k + q] - y[3 * i + q];
        xi[q] = x[3 * k + q] - x[3 * i + q];
        eta_sum[q] += V * eta[q];
      }
      vol += V;
      if (method == NormalMethod::deformed_reference && has_n0)
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) {
            A[3 * r + c] += V * eta[r] * xi[c];
            K[3 * r + c] += V * xi[r] * xi[c];
          }
    }
    if (method == NormalMethod::deformed_reference && has_n0) {
      // n ∝ F⁻ᵀ n⁰ = A⁻ᵀ K n⁰ ∝ cof(A) K n⁰ · sign det A (cof A = det A · A⁻ᵀ).
      double Kn[3];
      for (int r = 0; r < 3; ++r) Kn[r] = K[3 * r] * n0[0] + K[3 * r + 1] * n0[1] + K[3 * r + 2] * n0[2];
      const double cof[9] = {A[4] * A[8] - A[5] * A[7], A[5] * A[6] - A[3] * A[8], A[3] * A[7] - A[4] * A[6],
                             A[2] * A[7] - A[1] * A[8], A[0] * A[8] - A[2] * A[6], A[1] * A[6] - A[0] * A[7],
                             A[1] * A[5] - A[2] * A[4], A[2] * A[3] - A[0] * A[5], A[0] * A[4] - A[1] * A[3]};
      const double det = A[0] * cof[0] + A[1] * cof[1] + A[2] * cof[2];
      // det A = det F · det K; a family too flat to fix F (det K tiny against its scale) or
      // an inverted one falls back to the centroid.
      const double scale = K[0] + K[4] + K[8];
      if (det > 1e-9 * scale * scale * scale) {
        double m[3];
        for (int r = 0; r < 3; ++r) m[r] = cof[3 * r] * Kn[0] + cof[3 * r + 1] * Kn[1] + cof[3 * r + 2] * Kn[2];
        if (normalise(m, out) > 0) {
          if (!from_gradient.empty()) from_gradient[p] = 1;
          continue;
        }
      }
    }
    if (!from_gradient.empty()) from_gradient[p] = 0;
    // Centroid: from c = y_i + Σ V η / Σ V to y_i.
    double d[3];
    for (int q = 0; q < 3; ++q) d[q] = vol > 0 ? -eta_sum[q] / vol : 0.0;
    const double len = normalise(d, out);
    // A centroid within 1e-9 of the family's extent of the point: no direction.
    if (!(len > 1e-9 * std::cbrt(vol > 0 ? vol : 0.0)))
      out[0] = out[1] = out[2] = 0;
  }
}

}  // namespace pd
