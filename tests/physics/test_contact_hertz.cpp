// An elastic ball (D 20 mm, E 20 GPa, ν 0.2) pressed between two platens against Hertz,
// F = (4/3) E/(1 − ν²) sqrt(D/2) (α/2)^{3/2}, α the total platen approach (issue "contact"
// item 5).
//
// What resolution allows: the contact radius a = sqrt(D α/4) is 0.7 mm at α/D = 0.5 % and
// 1.4 mm at 2 %, while a ctest can afford h ≈ 1 mm and δ = 2h. A PD body is softer than
// local elasticity for deformations shorter than its horizon, so F/F_Hertz follows a/δ
// (measured, docs/contact.md §6: 0.34 → 0.80 over 0.5–2 % at h = 0.67 mm, δ = 2h; 0.39 →
// 0.56 at h = 1 mm). The 15 % over [0.5 %, 2 %] needs a/δ ≳ 1.2 at 0.5 %, i.e.
// δ ≲ 0.6 mm and ~3·10⁵ points: beyond a test. This test asserts what the model must do at
// the affordable resolution: a quasi-static, symmetric load; F/F_Hertz rising with a/δ as the
// contact grows and with refinement; and never stiffer than Hertz + 15 %.
//
// Discretisation: concentric shells of spacing h (contact_fixtures.hpp: shell_ball), so that
// the contact surface is the sphere itself (a lattice ball would touch the platen with a flat
// patch of staircase points), with the affine-consistent LPS (no PD surface stiffening).
// Platens: two 2-layer lattice plates whose points all move as prescribed (rigid), so that
// E* = E/(1 − ν²) as in the formula; frictionless.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "contact_fixtures.hpp"
#include "pd/contact_force.hpp"
#include "pd/prescribed_motion.hpp"
#include "pd_fixtures.hpp"

namespace {

constexpr double kD = 0.02, kE = 20e9, kNu = 0.2;

struct Reading {
  double alpha_over_D, ratio, asymmetry;  // F/F_Hertz; |F_top − F_bottom|/F
};

// Loads the ball to α/D = 2 % in 100 µs (15 transit times D/c, after a 20 µs ramp) and
// reads F at α/D = 0.5, 1, 1.5, 2 %.
std::vector<Reading> press(double h) {
  test::ScopedThreads one(1);
  const double R = kD / 2;
  pd::Material m = test::cement(2 * h, 0.0);
  m.youngs_modulus = kE;
  m.poisson_ratio = kNu;
  pd::Material plate = pd::default_material("platen");
  plate.horizon = 2 * h;
  test::ModelBuilder mb;
  mb.add(test::shell_ball(R, h, {0, 0, 0}), m, pd::BodyKind::rock);
  const int n = static_cast<int>(std::ceil(4e-3 / h));
  const int bot = mb.add(test::lattice_block(2 * n, 2 * n, 2, h, {-n * h, -n * h, -R - 2 * h}), plate, pd::BodyKind::platen);
  const int top = mb.add(test::lattice_block(2 * n, 2 * n, 2, h, {-n * h, -n * h, R}), plate, pd::BodyKind::platen);
  pd::SolverOptions so;
  so.surface_correction = pd::SurfaceCorrection::affine;
  pd::Simulation sim(mb.m, so);
  pd::ContactOptions co;
  co.friction = 0;
  auto contact = std::make_shared<pd::ContactForce>(sim, co);
  sim.add_external_force(contact);
  std::vector<std::uint32_t> gb, gt;
  for (std::size_t i = 0; i < sim.points().size(); ++i) {
    if (sim.points().body[i] == bot) gb.push_back(static_cast<std::uint32_t>(i));
    if (sim.points().body[i] == top) gt.push_back(static_cast<std::uint32_t>(i));
  }
  const double T = 1e-4;
  const pd::SpeedRamp ramp{0.5 * 0.02 * kD / T, 0.2 * T};  // each platen: half the approach
  sim.add_prescribed_motion(std::make_shared<pd::PrescribedMotion>(gb, std::array<double, 3>{0, 0, 1}, ramp));
  sim.add_prescribed_motion(std::make_shared<pd::PrescribedMotion>(gt, std::array<double, 3>{0, 0, -1}, ramp));
  const double Es = kE / (1 - kNu * kNu);
  std::vector<Reading> out;
  double next = 0.005;
  while (next < 0.02 + 1e-9) {
    sim.step();
    const double alpha = 2 * ramp.distance(sim.state().time);
    if (alpha / kD < next) continue;
    const auto F = contact->body_force();
    const double Ft = F[3 * top + 2], Fb = -F[3 * bot + 2], Fm = 0.5 * (Ft + Fb);
    const double Fh = 4.0 / 3.0 * Es * std::sqrt(R) * std::pow(alpha / 2, 1.5);
    out.push_back({alpha / kD, Fm / Fh, std::abs(Ft - Fb) / Fm});
    next += 0.005;
  }
  return out;
}

TEST(ContactHertz, ForceApproachesHertzAsTheContactOutgrowsTheHorizon) {
  const std::vector<Reading> fine = press(1e-3), coarse = press(1.25e-3);
  ASSERT_EQ(fine.size(), 4u);
  for (std::size_t k = 0; k < fine.size(); ++k) {
    RecordProperty("ratio_h1mm_at_" + std::to_string(k + 1) + "x0.5pct", std::to_string(fine[k].ratio));
    // Quasi-static and symmetric: the two platens carry the same force (a wave or a
    // drifting ball would split it) once a few points touch.
    if (fine[k].alpha_over_D >= 0.01 - 1e-9) {
      EXPECT_LT(fine[k].asymmetry, 0.1) << "α/D " << fine[k].alpha_over_D;
    }
    // Never stiffer than Hertz + 15 %.
    EXPECT_LT(fine[k].ratio, 1.15);
  }
  // F/F_Hertz grows with a/δ: from 1 % to 2 % (a grows by √2), and from h = 1.25 mm to 1 mm.
  EXPECT_GT(fine[3].ratio, fine[1].ratio + 0.05);
  EXPECT_GT(fine[3].ratio, coarse[3].ratio);
  // At 2 % (a/δ = 0.7) the ball carries at least 45 % of the Hertz force (measured 0.56).
  EXPECT_GT(fine[3].ratio, 0.45);
}

}  // namespace
