#pragma once
/// @file lps_diagonal_stiffness.hpp
/// The diagonal of the LPS stiffness: a necessary condition on the explicit step that the
/// PD estimate of DESIGN §3.5 misses for a point whose bonded family is small.
#include <span>
#include <vector>

#include "pd/bonds.hpp"

namespace pd {

/// λ_i, the largest eigenvalue of the 3×3 diagonal block B_i = ∂²(Σ_k V_k W_k)/∂u_i² / V_i of
/// the plain-LPS strain energy (W of DESIGN §3.1), at the reference configuration:
///
///   B_i = (9K_i − 15G_i)/m_i² g gᵀ + b_i S + Σ_j w_ij [9K_j w_ji |ξ|²/m_j² + b_j (1 − w_ji |ξ|²/m_j)] M Mᵀ,
///
/// over the intact bonds ij, M = ξ/|ξ|, w the bond's weight (ω β V'), w_ji = w_ij V_i/V_j,
/// g = Σ_j w_ij |ξ| M, S = Σ_j w_ij M Mᵀ, b = 15G/m. By the Rayleigh quotient the stiffness
/// of the whole model has an eigenvalue ≥ λ_i per unit mass ρ_i, so velocity Verlet is
/// unstable unless Δt ≤ 2 sqrt(ρ_i/λ_i) = sqrt(2ρ_i/(λ_i/2)) for every i. For the median
/// point of a campaign sample λ_i/2 is 0.56–0.68 of that point's PD estimate Σ V' c_b/|ξ|,
/// and the step is set by the stiffest point's estimate, so the limit binds only where a
/// family is small: λ grows as G/⟨|ξ|²⟩ while the estimate shrinks with the family's volume
/// (a cement body of h³/256 with points at h/16 diverged at 0.35 of the estimate;
/// docs/validation.md §7). Exact for plain LPS (tests/physics/test_lps_stability.cpp checks it
/// against finite differences of the force); the affine model passes its stiffer surface
/// points' moduli K κ_i, G κ_i as for the PD estimate, an approximation.
/// @param[in] x                #N×3 reference positions [m]
/// @param[in] volume           #N V [m³]
/// @param[in] weighted_volume  #N m [m⁵] (a ghost's from its owner)
/// @param[in] bulk_modulus     #N K [Pa]
/// @param[in] shear_modulus    #N G [Pa]
/// @param[in] bonds            bonds (broken ones do not count; a row-less ghost gets 0)
/// @return #N λ_i [N/m⁴]
std::vector<double> lps_diagonal_stiffness(std::span<const double> x, std::span<const double> volume,
                                           std::span<const double> weighted_volume,
                                           std::span<const double> bulk_modulus,
                                           std::span<const double> shear_modulus, const Bonds& bonds);

}  // namespace pd
