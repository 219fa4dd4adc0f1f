// The contact law's functions (pd/contact_law.hpp, DESIGN §3.4) against closed forms: the
// micromodulus, the normal force and its tangent stiffness, the dashpot, the stick–slip
// spring and the broken-bond repulsion. tests/pd/test_contact.cpp checks them again as the
// touch-aware contact applies them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pd/contact_law.hpp"

namespace {

namespace law = pd::contact_law;

double norm(const double* a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

TEST(ContactLaw, MicromodulusOfTheContactAndOfABond) {
  // The paper's s = 550 MN/m and δ = 10 mm: c = 18 s/(π δ⁴).
  const double c = 18 * 550e6 / (std::numbers::pi * 1e-8);
  EXPECT_NEAR(law::micromodulus(550e6, 0.01), c, 1e-14 * c);
  // c_b = 18 K/(π δ⁴); per unit K it scales linearly (to rounding, a few ulps).
  const double K = 11.1e9, delta = 3e-3, cb = law::micromodulus(K, delta);
  EXPECT_DOUBLE_EQ(cb, 18 * K / (std::numbers::pi * std::pow(delta, 4)));
  EXPECT_NEAR(law::micromodulus(1.0, delta) * K, cb, 1e-14 * cb);
}

TEST(ContactLaw, NormalStiffnessIsTheTangentOfTheNormalForce) {
  // F(d) = ½ c S (R − d)/d; its derivative in the overlap R − d at d, by central differences
  // (step 1e-6 d: truncation ~1e-12 relative, round-off ~1e-10).
  const double half_c = 0.5 * law::micromodulus(550e6, 3e-3), S = 2.7e-14, R = 1e-3, d = 0.98e-3;
  auto F = [&](double dd) { return law::normal_force(half_c, law::overlap_ratio(R, dd), S); };
  EXPECT_DOUBLE_EQ(law::overlap_ratio(R, d), (R - d) / d);
  EXPECT_DOUBLE_EQ(F(d), half_c * (R - d) / d * S);
  EXPECT_EQ(F(R), 0.0);  // just touching: no force
  const double e = 1e-6 * d;
  const double tangent = (F(d - e) - F(d + e)) / (2 * e);
  const double kn = law::normal_stiffness(half_c, S, R, d);
  EXPECT_NEAR(tangent, kn, 1e-8 * kn);
}

TEST(ContactLaw, DashpotOpposesTheApproachAndNeverPulls) {
  const double F = 3.0, zeta = 0.05, m = 2e-5, k = 4e5;
  // N = F + 2ζ sqrt(m k) v_n: approaching (v_n > 0) adds, separating subtracts.
  EXPECT_DOUBLE_EQ(law::damped_normal_force(F, zeta, m * k, 0.2), F + 2 * zeta * std::sqrt(m * k) * 0.2);
  EXPECT_LT(law::damped_normal_force(F, zeta, m * k, -0.2), F);
  // Separating faster than F/(2ζ sqrt(m k)) the dashpot would pull: clipped at zero.
  EXPECT_EQ(law::damped_normal_force(F, zeta, m * k, -2 * F / (2 * zeta * std::sqrt(m * k))), 0.0);
  EXPECT_EQ(law::damped_normal_force(F, 0.0, m * k, -100), F);
}

TEST(ContactLaw, StickSlipSpringSticksSlipsAndTurnsWithTheNormal) {
  const double n[3] = {0, 0, 1}, k = 2e5, dt = 1e-7;
  // Stick: from rest the spring takes the tangential slip only (v_n = 0.3 is left out).
  double t[3] = {0, 0, 0};
  const double v[3] = {0.4, -0.1, 0.3};
  law::stick_slip(t, n, v, 0.3, k, dt, 1e9);
  EXPECT_DOUBLE_EQ(t[0], -k * 0.4 * dt);
  EXPECT_DOUBLE_EQ(t[1], k * 0.1 * dt);
  EXPECT_EQ(t[2], 0.0);
  // Slip: the spring stops at μ N, opposing the slip.
  const double cap = 0.5 * k * 0.4 * dt;
  for (int s = 0; s < 10; ++s) law::stick_slip(t, n, v, 0.3, k, dt, cap);
  EXPECT_NEAR(norm(t), cap, 1e-14 * cap);
  EXPECT_NEAR(t[0] / norm(t), -0.4 / std::hypot(0.4, 0.1), 1e-12);
  // A turned normal: the old spring is turned into the new tangent plane, its length kept.
  const double tilt = 0.2, n2[3] = {std::sin(tilt), 0, std::cos(tilt)}, rest[3] = {0, 0, 0};
  const double before = norm(t);
  law::stick_slip(t, n2, rest, 0.0, k, dt, 1e9);
  EXPECT_NEAR(norm(t), before, 1e-14 * before);
  EXPECT_NEAR(t[0] * n2[0] + t[1] * n2[1] + t[2] * n2[2], 0.0, 1e-14 * before);
}

TEST(ContactLaw, RepulsionOfABrokenBondHasTheBondsStiffness) {
  // d_r = min(r_i + r_j, |ξ|): a pair bonded closer than touching is pushed back only to |ξ|.
  EXPECT_EQ(law::repulsion_distance(1e-3, 1.2e-3), 1e-3);
  EXPECT_EQ(law::repulsion_distance(1e-3, 0.8e-3), 0.8e-3);
  // k = c_b V_i V_j/|ξ|, c_b = 18 K/(π δ⁴).
  const double K = 11.1e9, delta = 3e-3, V = 1e-9, xi = 1e-3;
  const double k = law::repulsion_stiffness(law::micromodulus(1.0, delta), K, V, V, xi);
  EXPECT_NEAR(k, law::micromodulus(K, delta) * V * V / xi, 1e-14 * k);
}

}  // namespace
