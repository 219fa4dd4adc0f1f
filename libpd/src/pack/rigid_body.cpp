#include "pd/rigid_body.hpp"

// GCC 12 warns about the deliberately undefined operands inside its own AVX-512 headers,
// which Eigen pulls in; the warning is about the compiler's header, not this code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop
#include <cmath>
#include <numbers>
#include <string>

#include "geom/error.hpp"

namespace pd {

Quaternion quaternion_multiply(const Quaternion& a, const Quaternion& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

Quaternion quaternion_conjugate(const Quaternion& q) { return {q[0], -q[1], -q[2], -q[3]}; }

std::array<double, 9> rotation_matrix(const Quaternion& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

Quaternion quaternion_from_matrix(const std::array<double, 9>& R) {
  // Shepperd's method: divide by the largest of the four candidate components.
  const double tr = R[0] + R[4] + R[8];
  Quaternion q;
  if (tr >= R[0] && tr >= R[4] && tr >= R[8]) {
    const double s = 2 * std::sqrt(1 + tr);
    q = {s / 4, (R[7] - R[5]) / s, (R[2] - R[6]) / s, (R[3] - R[1]) / s};
  } else if (R[0] >= R[4] && R[0] >= R[8]) {
    const double s = 2 * std::sqrt(1 + R[0] - R[4] - R[8]);
    q = {(R[7] - R[5]) / s, s / 4, (R[1] + R[3]) / s, (R[2] + R[6]) / s};
  } else if (R[4] >= R[8]) {
    const double s = 2 * std::sqrt(1 + R[4] - R[0] - R[8]);
    q = {(R[2] - R[6]) / s, (R[1] + R[3]) / s, s / 4, (R[5] + R[7]) / s};
  } else {
    const double s = 2 * std::sqrt(1 + R[8] - R[0] - R[4]);
    q = {(R[3] - R[1]) / s, (R[2] + R[6]) / s, (R[5] + R[7]) / s, s / 4};
  }
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const double sign = q[0] < 0 ? -1.0 : 1.0;
  for (double& c : q) c *= sign / n;
  return q;
}

Quaternion quaternion_from_rotation_vector(const std::array<double, 3>& theta) {
  const double a = std::sqrt(theta[0] * theta[0] + theta[1] * theta[1] + theta[2] * theta[2]);
  if (a == 0) return {1, 0, 0, 0};
  // sin(a/2)/a, with its series where a is tiny (no loss to cancellation).
  const double s = a < 1e-8 ? 0.5 - a * a / 48 : std::sin(0.5 * a) / a;
  return {std::cos(0.5 * a), s * theta[0], s * theta[1], s * theta[2]};
}

Quaternion random_rotation(double u1, double u2, double u3) {
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const double t2 = 2 * std::numbers::pi * u2, t3 = 2 * std::numbers::pi * u3;
  Quaternion q{b * std::cos(t3), a * std::sin(t2), a * std::cos(t2), b * std::sin(t3)};
  if (q[0] < 0)
    for (double& c : q) c = -c;
  return q;
}

RigidBodyProperties rigid_body_properties(std::span<const double> x, std::span<const double> volume,
                                          double density) {
  const std::size_t n = volume.size();
  if (n == 0 || x.size() != 3 * n) throw geom::InputError("rigid body: no points, or positions and volumes differ in length");
  if (!(density > 0) || !std::isfinite(density))
    throw geom::InputError("rigid body: density " + std::to_string(density) + " kg/m³ must be positive");
  double V = 0;
  std::array<double, 3> c{0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    V += volume[i];
    for (int d = 0; d < 3; ++d) c[d] += volume[i] * x[3 * i + d];
  }
  if (!(V > 0)) throw geom::InputError("rigid body: the point volumes sum to " + std::to_string(V) + " m³");
  for (double& v : c) v /= V;
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d r(x[3 * i] - c[0], x[3 * i + 1] - c[1], x[3 * i + 2] - c[2]);
    I += density * volume[i] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
  Eigen::Matrix3d P = es.eigenvectors();
  if (P.determinant() < 0) P.col(2) = -P.col(2);
  RigidBodyProperties out;
  out.mass = density * V;
  out.centroid = c;
  for (int d = 0; d < 3; ++d) out.inertia[d] = es.eigenvalues()[d];
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) out.axes[3 * r + k] = P(r, k);
  return out;
}

void RigidBodies::add(double m, const std::array<double, 3>& I, const std::array<double, 3>& xb, const Quaternion& qb) {
  mass.push_back(m);
  inertia.insert(inertia.end(), I.begin(), I.end());
  x.insert(x.end(), xb.begin(), xb.end());
  q.insert(q.end(), qb.begin(), qb.end());
  v.insert(v.end(), 3, 0.0);
  L.insert(L.end(), 3, 0.0);
}

namespace {

// ω = R I⁻¹ Rᵀ L for orientation q.
std::array<double, 3> omega_of(const double* q, const double* I, const double* L) {
  const auto R = rotation_matrix({q[0], q[1], q[2], q[3]});
  double lb[3];
  for (int r = 0; r < 3; ++r) lb[r] = (R[r] * L[0] + R[3 + r] * L[1] + R[6 + r] * L[2]) / I[r];
  return {R[0] * lb[0] + R[1] * lb[1] + R[2] * lb[2], R[3] * lb[0] + R[4] * lb[1] + R[5] * lb[2],
          R[6] * lb[0] + R[7] * lb[1] + R[8] * lb[2]};
}

void rotate_by(double* q, const std::array<double, 3>& w, double dt) {
  const Quaternion dq = quaternion_from_rotation_vector({w[0] * dt, w[1] * dt, w[2] * dt});
  Quaternion r = quaternion_multiply(dq, {q[0], q[1], q[2], q[3]});
  const double n = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
  for (int k = 0; k < 4; ++k) q[k] = r[k] / n;
}

}  // namespace

std::array<double, 3> RigidBodies::angular_velocity(std::size_t b) const {
  return omega_of(&q[4 * b], &inertia[3 * b], &L[3 * b]);
}

double RigidBodies::kinetic_energy() const {
  double e = 0;
  for (std::size_t b = 0; b < size(); ++b) {
    const auto w = angular_velocity(b);
    for (int d = 0; d < 3; ++d) e += 0.5 * mass[b] * v[3 * b + d] * v[3 * b + d] + 0.5 * w[d] * L[3 * b + d];
  }
  return e;
}

void RigidBodies::kick(std::span<const double> force, std::span<const double> torque, double h) {
  for (std::size_t b = 0; b < size(); ++b)
    for (int d = 0; d < 3; ++d) {
      v[3 * b + d] += h * force[3 * b + d] / mass[b];
      L[3 * b + d] += h * torque[3 * b + d];
    }
}

void RigidBodies::drift(double dt) {
  for (std::size_t b = 0; b < size(); ++b) {
    for (int d = 0; d < 3; ++d) x[3 * b + d] += dt * v[3 * b + d];
    // Midpoint rule for the free rotation: ω at the half-turned orientation (second order;
    // L is constant during the drift, ω is not for an asymmetric body).
    double* qb = &q[4 * b];
    double half[4] = {qb[0], qb[1], qb[2], qb[3]};
    rotate_by(half, omega_of(qb, &inertia[3 * b], &L[3 * b]), 0.5 * dt);
    rotate_by(qb, omega_of(half, &inertia[3 * b], &L[3 * b]), dt);
  }
}

}  // namespace pd
