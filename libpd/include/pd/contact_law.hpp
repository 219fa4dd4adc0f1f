#pragma once
/// @file contact_law.hpp
/// The contact law: DESIGN.md §3.4 (paper eqs. 11–15) and the micromodulus of §3.4 and §3.5.
///
/// These small functions are the whole law of one contact, as lps.hpp is the whole material.
/// The touch-aware contact (contact_pairs.cpp), the mould's walls (mould.cpp) and the stable time
/// step (stable_time_step.cpp) call them; the searches, the sums over a contact's terms and
/// the friction springs' storage stay with the callers. The order of the operations is part
/// of each function: results are compared bit for bit across thread counts, ranks and
/// versions, so a rewrite that is equal in exact arithmetic is not equal here.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace pd::contact_law {

/// The micromodulus 18 s/(π δ⁴): the contact's c (s the contact stiffness, DESIGN §3.4,
/// paper eq. 12) and a bond's c_b (s = K, DESIGN §3.5).
/// @param[in] s        contact stiffness [N/m], or bulk modulus K [Pa]
/// @param[in] horizon  δ [m]
/// @return c [N/m⁵] for s in N/m; c_b [N/m⁶] for K in Pa; with s = 1, c_b/K [1/m⁴]
inline double micromodulus(double s, double horizon) {
  return 18.0 * s / (std::numbers::pi * std::pow(horizon, 4));
}

/// Overlap ratio of a direct contact, Δ_i = (R − d)/d (DESIGN §3.4, paper eq. 11); d is the
/// distance between the points, not a gap along the normal (docs/contact.md §2).
/// @param[in] R  touch distance r_i + r_j* [m]
/// @param[in] d  |y_i − y_j*| [m], > 0
inline double overlap_ratio(double R, double d) { return (R - d) / d; }

/// Elastic normal force of a direct contact, Σ_kj F_kj = ½ c Δ_i S: the terms
/// F_kj = ½ c Δ_i V_k V_j/|y_k − y_j| of eqs. 12–13 summed over k ∈ {i} ∪ H_i and
/// j ∈ L_i ∩ L_k (DESIGN §3.4).
/// @param[in] half_c  ½ c [N/m⁵] (a capped pair's c already scaled)
/// @param[in] delta   Δ_i [-]
/// @param[in] S       Σ_k Σ_j V_k V_j/|y_k − y_j| over the terms [m⁵]
/// @return F_n [N]
inline double normal_force(double half_c, double delta, double S) { return half_c * delta * S; }

/// Tangent stiffness of that force to the overlap R − d at fixed S:
/// k_n = dF_n/d(R − d) = ½ c S R/d². It is also the stick spring's stiffness (eq. 15) and
/// what the stable step sees of the contact (TouchAwareContact::add_engaged_stiffness).
/// @param[in] half_c  ½ c [N/m⁵]
/// @param[in] S       as normal_force [m⁵]
/// @param[in] R       r_i + r_j* [m]
/// @param[in] d       |y_i − y_j*| [m], > 0
/// @return k_n [N/m]
inline double normal_stiffness(double half_c, double S, double R, double d) { return half_c * S * R / (d * d); }

/// Normal force with the dashpot of eq. 14 (DESIGN §3.4): N = max(0, F + 2ζ sqrt(m k) v_n),
/// c_d = 2ζ sqrt(m k) being ζ of the critical damping of the mode of mass m and stiffness k;
/// the contact never pulls.
/// @param[in] F     elastic normal force [N]
/// @param[in] zeta  damping ratio ζ in [0, 1)
/// @param[in] m_k   m k, the mode's effective mass [kg] times its stiffness [N/m], as the
///                  caller multiplies them (its rounding is the caller's)
/// @param[in] vn    normal relative speed [m/s], > 0 approaching
/// @return N ≥ 0 [N]
inline double damped_normal_force(double F, double zeta, double m_k, double vn) {
  return std::max(0.0, F + 2.0 * zeta * std::sqrt(m_k) * vn);
}

/// One step of the stick–slip friction spring of eq. 15 (DESIGN §3.4: the stick–slip form):
/// the spring t is turned into the current tangent plane keeping its length, stretched
/// against the tangential slip by k v_t dt, v_t = v − v_n n, and capped at Coulomb's μ N.
/// The force on the point is then −N n + t.
/// @param[in,out] t    #3 spring force [N]
/// @param[in]     n    #3 unit normal, pointing from the point towards the other side
/// @param[in]     v    #3 velocity of the point relative to the other side [m/s]
/// @param[in]     vn   v·n [m/s]
/// @param[in]     k    spring stiffness [N/m] (the normal stiffness k_n)
/// @param[in]     dt   time step [s], > 0 (a re-evaluation at dt = 0 keeps t unchanged and
///                     does not call this)
/// @param[in]     cap  μ N [N]
inline void stick_slip(double* t, const double* n, const double* v, double vn, double k, double dt, double cap) {
  const double tn = t[0] * n[0] + t[1] * n[1] + t[2] * n[2];
  const double len0 = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  for (int q = 0; q < 3; ++q) t[q] -= tn * n[q];
  const double len1 = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  if (len1 > 0)
    for (int q = 0; q < 3; ++q) t[q] *= len0 / len1;
  for (int q = 0; q < 3; ++q) t[q] -= k * (v[q] - vn * n[q]) * dt;
  const double len = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  if (len > cap) {
    const double scale = len > 0 ? cap / len : 0.0;
    for (int q = 0; q < 3; ++q) t[q] *= scale;
  }
}

/// Distance below which two points of one body whose bond has broken repel (DESIGN §3.4:
/// the short-range repulsion): d_r = min(r_i + r_j, |ξ|), so a pair that was bonded closer
/// than touching is pushed back only to where it started.
/// @param[in] r_sum  r_i + r_j [m]
/// @param[in] xi     |ξ|, the pair's reference distance [m]
inline double repulsion_distance(double r_sum, double xi) { return std::min(r_sum, xi); }

/// Stiffness of that repulsion, the broken bond's own: k = c_b V_i V_j/|ξ|, c_b = 18K/(πδ⁴)
/// (DESIGN §3.5), which the stable step already holds. The force is
/// damped_normal_force(k (d_r − d), ζ, k m_i m_j/(m_i + m_j), approach speed).
/// @param[in] c_per_K  c_b/K = micromodulus(1, δ) [1/m⁴]
/// @param[in] K        bulk modulus of the body [Pa]
/// @param[in] Vi, Vj   the points' volumes [m³]
/// @param[in] xi       |ξ| [m], > 0
/// @return k [N/m]; V_i V_j is formed first, so that the rows of i and j compute the same bits
inline double repulsion_stiffness(double c_per_K, double K, double Vi, double Vj, double xi) {
  return c_per_K * K * (Vi * Vj) / xi;
}

}  // namespace pd::contact_law
