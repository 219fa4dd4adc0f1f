#pragma once
/// @file rockgen_shape.hpp
/// The random rock-shape model of rockgen, fitted to the 24 CT-scanned NIST MA111 limestone
/// particles (docs/rockgen.md; the fit: rockgen_fit.hpp, run by tests/geom/test_rockgen_fit.cpp).
///
/// A rock is an ellipsoid times a random spherical-harmonic (SH) perturbation of its radius,
///
///   r(u) = r_e(u) · (1 + Σ_{n=1..N} Σ_{m=−n..n} d_nm Y_n^m(u)),   r_e(u) = (Σ_k u_k²/α_k²)^(−1/2),
///
/// about the ellipsoid's centre (convention of spherical_harmonics.hpp). The ellipsoid carries
/// elongation and flatness — a pure SH series would need correlated even degrees to make a
/// flat or long particle without a waist — and the series the asymmetry and roughness,
/// relative to the local radius, so that flat rocks keep flat faces. With
/// D_n = Σ_m |d_nm|² / 4π the mean square of the degree-n part of the relative perturbation:
///  * ellipsoid: α = (1, b/a, c/a) up to scale, (ln b/a, ln c/b) from a bivariate normal
///    truncated to b/a, c/b ≤ 1 (redrawn until both are);
///  * degrees n = 1, 2, 3 (1: mostly an offset of the centre; 2: what the ellipsoid misses;
///    3: the egg- or pyramid-like asymmetry, stronger than the trend of the higher degrees):
///    ln D_n ~ N(low_log_mean[n−1], low_log_std[n−1]²) each;
///  * degrees n = 4..max_degree: D_n = A n^−β exp(ε_n), the per-rock (ln A, β)
///    from a bivariate normal and ε_n ~ N(0, tail_residual_std²) independent per degree.
/// Within each degree the coefficient vector has a uniformly random direction: the 2n+1 real
/// numbers (d_n0, √2 Re d_nm, √2 Im d_nm for m = 1..n), its coordinates in the orthonormal real
/// basis, are a uniform random vector of squared length 4π D_n. The series is thus
/// statistically isotropic; d_n,−m follows from conjugate symmetry.
#include <array>
#include <random>

#include "geom/spherical_harmonics.hpp"

namespace geom {

/// Parameters of the rock-shape model. The defaults are the fit to the 24 NIST MA111-7-coarse
/// particles of data/particles/nist-ma111 (12.0–19.8 mm ESD), made on 2026-12-12 by
/// fit_rock_shape_model (rockgen_fit.hpp) and checked by tests/geom/test_rockgen_fit.cpp,
/// which prints these lines when the data or the fit change. The perturbation is fitted up to
/// degree 18, the smallest truncation degree (Nnn) NIST used for any of the 24: above it the
/// files hold measurement noise.
struct RockShapeModel {
  int max_degree = 18;  ///< highest SH degree N of the perturbation (≥ 4)

  double log_ba_mean = -0.3586;  ///< mean of ln(b/a) of the ellipsoid (≤ 0)
  double log_ba_std = 0.1974;   ///< standard deviation of ln(b/a)
  double log_cb_mean = -0.3890;  ///< mean of ln(c/b) (≤ 0)
  double log_cb_std = 0.2147;   ///< standard deviation of ln(c/b)
  double ba_cb_corr = -0.3018;   ///< correlation of ln(b/a) and ln(c/b)

  std::array<double, 3> low_log_mean{-6.4538, -6.9011, -4.7380};  ///< mean of ln D_n, n = 1, 2, 3
  std::array<double, 3> low_log_std{1.0899, 0.8835, 0.6881};   ///< standard deviation of ln D_n, n = 1, 2, 3

  double log_a_mean = -1.6267;   ///< mean of ln A, D_n ≈ A n^−β for n ≥ 4
  double log_a_std = 0.5476;    ///< standard deviation of ln A
  double beta_mean = 3.0055;    ///< mean of β
  double beta_std = 0.3074;     ///< standard deviation of β
  double a_beta_corr = 0.8900;  ///< correlation of ln A and β
  double tail_residual_std = 0.3978;  ///< standard deviation of ε_n = ln D_n − ln(A n^−β)

  /// Acceptance (generate_rocks redraws other shapes): r_min / R̄ over the mesh vertices
  /// (R̄ the ellipsoid's mean radius, for NIST R0 = a_00/sqrt(4π)) at least r_min_fraction, and the shape_measures ratios inside [min, max] of the 24 NIST
  /// particles' level-4 meshes (bounds rounded outwards to 0.001).
  double r_min_fraction = 0.40;
  std::array<double, 2> l_over_t{1.409, 3.819};
  std::array<double, 2> w_over_t{1.120, 2.775};
  std::array<double, 2> w_over_l{0.547, 0.979};
  std::array<double, 2> t_over_w{0.360, 0.893};
  std::array<double, 2> b_over_a{0.430, 0.965};
  std::array<double, 2> c_over_b{0.372, 0.910};
};

/// One rock shape: ellipsoid semi-axes along x, y, z and the SH perturbation of the radius.
struct RockShape {
  std::array<double, 3> axes{1, 1, 1};  ///< semi-axes α (a ≥ b ≥ c), scaled to mean radius R̄ = 1
  ShCoefficients perturbation;          ///< d_nm for degrees 1..N, d_00 = 0 [-]

  /// r(u) = r_e(u) (1 + Σ d_nm Y_n^m(u)) for a unit direction u (3 values) [R̄].
  double radius(const double* u) const;
};

/// Draws one random rock shape.
/// @param[in] model the shape statistics
/// @param[in,out] rng random stream
/// @return the shape, mean ellipsoid radius 1
RockShape draw_rock_shape(const RockShapeModel& model, std::mt19937_64& rng);

}  // namespace geom
