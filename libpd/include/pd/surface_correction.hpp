#pragma once
/// @file surface_correction.hpp
/// The affine-consistent LPS: a surface correction for the PD surface effect (DESIGN.md §3.1).
///
/// Plain LPS is exact for homogeneous deformations only where a point's family is a full,
/// isotropic ball; near free surfaces (and, at δ = 3h, slightly everywhere) it is not: on a
/// lattice cylinder under uniaxial stress the affine field's energy is 5.9 % too high
/// (δ = 3h, partial volumes). The affine-consistent model keeps LPS's structure but splits
/// the bond extensions e_k of point x into their best affine fit and the rest:
///
///   ε̂_x = argmin_ε Σ_k ω V'_k (e_k − |ξ_k| n_k·ε·n_k)²      (n_k = ξ_k/|ξ_k|)
///   W_x = ½ ε̂ : C : ε̂ + (15G/2m) Σ_k ω V'_k (e_k − |ξ_k| n_k·ε̂·n_k)²,
///
/// C the isotropic elasticity tensor (K, G). In Mandel vectors, P ε̂ = M with
/// P = Σ ω V' |ξ|² N⊗N, M = Σ ω V' |ξ| e N, N = n⊗n. For any homogeneous deformation the
/// residuals vanish and W is exactly the continuum energy, at every point. Where LPS is
/// itself exact (a full symmetric family) the two models coincide for every deformation:
/// the LPS dilatation term and the affine-fit term then agree on the 6 affine modes and the
/// LPS deviatoric term and the residual term on their complement. The force state is
///
///   t_x<ξ> = ∂W/∂e / (ω V') = |ξ| n·T_x·n + b e,   T_x = P⁻¹ C ε̂ − b ε̂,   b = 15G/m,
///
/// still ordinary (along the bond), so the kernel of plain LPS applies with a per-point
/// tensor T instead of the scalar a. This construction is ours; it has the aim of the
/// position-aware LPS of Mitchell, Silling & Littlewood 2015 (the paper's ref. [34]).
///
/// A point whose P is ill-conditioned (family too one-sided: κ = λ_max(P⁻¹ P_iso) above a
/// bound, P_iso = (m/15)(t tᵀ + 2I) being P of a full ball) and every point that has lost a
/// bond use plain LPS (T = a I), so damage needs no refit and stays as in LPS.
#include <cstdint>
#include <span>
#include <vector>

#include "pd/bonds.hpp"

namespace pd {

/// Per-point setup of the affine-consistent model.
struct AffineLps {
  std::vector<double> p_inv;           ///< #N×21 P⁻¹ (Mandel), packed upper triangle by rows
  std::vector<std::uint8_t> lps_mode;  ///< #N 1: plain LPS from the start (κ too large, or no bonds)
  /// #N κ_i ≥ 1: how much stiffer than a full family the affine fit can make the point; the
  /// stable step scales K by it (1 for plain-LPS points)
  std::vector<double> stiffness_factor;
};

/// @param[in] x                #N×3 reference positions [m]
/// @param[in] bonds            intact reference bonds (weights include ω)
/// @param[in] weighted_volume  #N m_i [m⁵]
/// @param[in] kappa_max        largest κ for which a point keeps the affine fit
AffineLps affine_lps_setup(std::span<const double> x, const Bonds& bonds,
                           std::span<const double> weighted_volume, double kappa_max = 8.0);

/// The state of one affine-fit point from its moments (the material formula).
/// @param[in]  p_inv   21 packed P⁻¹
/// @param[in]  moment  6 moments Σ (ω V' e/|ξ|) ξ_a ξ_b in the order 11, 22, 33, 23, 13, 12 [m⁴]
/// @param[in]  K, G    moduli [Pa]
/// @param[in]  b       15 G/m [Pa/m⁵]
/// @param[out] strain  6 ε̂ as coefficients of (ξ₁², ξ₂², ξ₃², ξ₂ξ₃, ξ₁ξ₃, ξ₁ξ₂): (ε₁₁, ε₂₂, ε₃₃, 2ε₂₃, 2ε₁₃, 2ε₁₂)
/// @param[out] t       6 T in the same layout [Pa/m⁵·m²]
void affine_lps_point_state(const double* p_inv, const double* moment, double K, double G, double b,
                            double* strain, double* t);

/// Energy density of an affine-fit point: ½ ε̂:C:ε̂ + (b/2) Σ ω V' r² [J/m³].
/// @param strain        6 ε̂ in the layout of affine_lps_point_state
/// @param residual_sum  Σ ω V' (e − ξᵀε̂ξ/|ξ|)² [m⁵]
double affine_lps_energy_density(const double* strain, double K, double G, double b, double residual_sum);

}  // namespace pd
