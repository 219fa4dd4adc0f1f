#pragma once
/// @file rigid_body.hpp
/// Rigid bodies for the `rigid` packing model (docs/pack.md §2): mass properties from the
/// material points, orientation as a unit quaternion, and the velocity-Verlet step driven by
/// the net force and torque of each body.
#include <array>
#include <cstddef>
#include <span>
#include <vector>

namespace pd {

/// Unit quaternion (w, x, y, z); rotates v as q v q*.
using Quaternion = std::array<double, 4>;

/// a ⊗ b (first b, then a).
Quaternion quaternion_multiply(const Quaternion& a, const Quaternion& b);
/// The conjugate (the inverse rotation of a unit quaternion).
Quaternion quaternion_conjugate(const Quaternion& q);
/// The rotation matrix of a unit quaternion, row-major 3×3.
std::array<double, 9> rotation_matrix(const Quaternion& q);
/// The unit quaternion of a proper rotation matrix (row-major 3×3, det +1), w ≥ 0.
Quaternion quaternion_from_matrix(const std::array<double, 9>& R);
/// exp(θ/2 · e) for the rotation vector θ e [rad]: the rotation by |θ| about e.
Quaternion quaternion_from_rotation_vector(const std::array<double, 3>& theta);
/// A rotation drawn uniformly (Shoemake 1992) from three numbers uniform in [0, 1).
Quaternion random_rotation(double u1, double u2, double u3);

/// Mass properties of one body of material points (density ρ, point volumes V).
struct RigidBodyProperties {
  double mass = 0;                          ///< M = ρ Σ V [kg]
  std::array<double, 3> centroid{};         ///< Σ V x / Σ V [m]
  std::array<double, 3> inertia{};          ///< principal moments about the centroid [kg m²]
  /// Principal axes as the columns of a proper rotation (row-major 3×3): body-frame
  /// coordinates p = Pᵀ (x − centroid).
  std::array<double, 9> axes{};
};

/// Mass properties of points x (#P×3) with volumes V (#P), density ρ, treating each point as
/// a point mass ρ V (the second moments of the points' own cells are left out: O(h²/d²)).
/// @param[in] x       #P×3 positions [m]
/// @param[in] volume  #P point volumes [m³]
/// @param[in] density ρ [kg/m³]
/// @throws geom::InputError for no points, a non-positive total volume or density
RigidBodyProperties rigid_body_properties(std::span<const double> x, std::span<const double> volume,
                                          double density);

/// The state of B rigid bodies, structure of arrays. Body b's points have body-frame
/// coordinates p (principal axes) and world positions y = x_b + R(q_b) p.
struct RigidBodies {
  std::vector<double> mass;     ///< #B M [kg]
  std::vector<double> inertia;  ///< #B×3 principal moments [kg m²]
  std::vector<double> x;        ///< #B×3 centroid [m]
  std::vector<double> q;        ///< #B×4 orientation body → world (w, x, y, z)
  std::vector<double> v;        ///< #B×3 centroid velocity [m/s]
  std::vector<double> L;        ///< #B×3 angular momentum about the centroid, world frame [kg m²/s]

  std::size_t size() const { return mass.size(); }
  /// Appends a body at rest.
  void add(double mass, const std::array<double, 3>& inertia, const std::array<double, 3>& x, const Quaternion& q);
  /// ω_b = R I⁻¹ Rᵀ L_b [rad/s], world frame.
  std::array<double, 3> angular_velocity(std::size_t b) const;
  /// Σ ½ M |v|² + ½ ω·L [J], summed in body order.
  double kinetic_energy() const;

  /// v += h F/M, L += h τ (a half kick of velocity Verlet).
  /// @param[in] force   #B×3 net force [N]
  /// @param[in] torque  #B×3 net torque about the centroid [N m]
  /// @param[in] h       time [s]
  void kick(std::span<const double> force, std::span<const double> torque, double h);
  /// x += Δt v, q ← exp(Δt ω) q with ω from L at the current orientation (the drift).
  void drift(double dt);
};

}  // namespace pd
