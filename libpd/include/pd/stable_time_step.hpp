#pragma once
/// @file stable_time_step.hpp
/// Explicit stable time step of DESIGN.md §3.5.
#include <span>
#include <vector>

#include "pd/bonds.hpp"
#include "pd/influence.hpp"

namespace pd {

/// Stiffness density of each point's intact bonds by the PD estimate of DESIGN §3.5,
/// k_i = Σ_j V'_j c_b/|ξ_ij|, c_b = 18 K_i/(π δ⁴) [N/m⁴]: what the stable step, the contact's
/// stiffness cap and the fictitious density of dynamic relaxation are measured against.
/// @param[in] bonds         bonds (broken ones do not count)
/// @param[in] bulk_modulus  #N K_i [Pa]
/// @param[in] horizon       δ [m]
/// @param[in] influence     the ω folded into bonds.weight
/// @return #N k_i [N/m⁴]
std::vector<double> bond_stiffness_density(const Bonds& bonds, std::span<const double> bulk_modulus,
                                           double horizon, Influence influence);

/// Largest stable step of velocity Verlet by the PD estimate (Silling & Askari 2005),
/// Δt_i = sqrt(2ρ_i / (Σ_j V'_j c_b/|ξ_ij| + κ_i)), c_b = 18 K_i/(π δ⁴), minimised over the
/// points (no safety factor applied). V' is the partial volume (ω divided out of the weight);
/// broken bonds do not count. Points without bonds and without external stiffness are free
/// and do not limit the step.
/// @param[in] bonds          bonds
/// @param[in] density        #N ρ_i [kg/m³]
/// @param[in] bulk_modulus   #N K_i [Pa] (a surface correction may scale it)
/// @param[in] horizon        δ [m]
/// @param[in] influence      the ω folded into bonds.weight
/// @param[in] extra_stiffness  #N or empty: stiffness per unit volume added by external forces
///                           (contact penalties) κ_i [N/m⁴]
/// @return Δt [s]; +∞ when nothing limits it
double stable_time_step(const Bonds& bonds, std::span<const double> density,
                        std::span<const double> bulk_modulus, double horizon, Influence influence,
                        std::span<const double> extra_stiffness = {});

/// The same minimum from bond stiffness densities already computed (bond_stiffness_density),
/// Δt = min_i sqrt(2ρ_i / (k_i + κ_i)): for callers that want it with and without κ.
/// @param[in] density          #N ρ_i [kg/m³]
/// @param[in] bond_stiffness   #N k_i [N/m⁴]
/// @param[in] extra_stiffness  #N or empty: κ_i [N/m⁴]
/// @return Δt [s]; +∞ when nothing limits it
double stable_time_step(std::span<const double> density, std::span<const double> bond_stiffness,
                        std::span<const double> extra_stiffness = {});

}  // namespace pd
