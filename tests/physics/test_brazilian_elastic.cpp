// Brazilian disc, elastic (issue #23 item 1, check 1): the stresses at the centre of a PD disc
// loaded across its diameter by rigid platens against the closed forms: σ = 2P/(π D t) for two
// opposite line loads P on a disc of diameter D and thickness t (Hertz 1883; Frocht 1948,
// Photoelasticity I §7; plane stress), and Hondros' (1959) for the load spread over the strip
// the platens touch.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

#include "pd/loading.hpp"
#include "pd/platens.hpp"
#include "pd/simulation.hpp"
#include "pd_fixtures.hpp"

namespace {

constexpr double kD = 0.05, kT = 0.025, kR = 0.5 * kD;

// The stresses at the centre of the disc when each load is a uniform radial pressure over an
// arc 2α of the rim instead of a line (Hondros 1959, Aust. J. Appl. Sci. 10:243–268, eqs. at
// r = 0): σ_lateral = (2P/(π D t)) (sin 2α/α − 1), σ_vertical = −(2P/(π D t)) (sin 2α/α + 1);
// both tend to the line load's 2P/(π D t) and −6P/(π D t) as α → 0. Returns the two factors.
std::array<double, 2> hondros_centre(double alpha) {
  const double s = std::sin(2 * alpha) / alpha;
  return {s - 1, -(s + 1)};
}

struct DiscReading {
  double load = 0;            // P, the mean platen force [N]
  double centre_stress = 0;   // PD σ_yy at the centre [Pa]
  double centre_vertical = 0; // PD σ_zz at the centre [Pa]
  double contact_half_width = 0;  // b: half the width of the strip the top platen touches [m]
  std::size_t contacts = 0;   // points in contact with either platen at the end
  std::size_t points = 0, centre_points = 0;
  std::uint64_t steps = 0;
};

// The disc of cement (E 20 GPa, ν 0.2), δ = 3h, no damage, between frictionless rigid platens
// touching its lowest and highest points, loaded at ε̇ = 2/s (of D) to max_strain.
DiscReading load_disc(double h, double max_strain, bool centred = false) {
  const double delta = 3 * h;
  pd::Model model = test::disc_sample(kD, kT, h, test::cement(delta), centred);
  const pd::SampleInfo& s = *model.sample;
  pd::SolverOptions opt;
  opt.damage = false;
  opt.surface_correction = pd::SurfaceCorrection::affine;
  pd::Simulation sim(model, opt);
  pd::RigidPlatenOptions po = pd::rigid_platen_options(s);
  po.friction = 0;
  // Quasi-static: the ramp lasts 10 transit times of D (D/c ≈ 17 µs), the run twice that.
  po.strain_rate = 2.0;
  po.ramp_time = 10 * kD / std::sqrt(20e9 / 2300.0);
  auto platens = std::make_shared<pd::RigidPlatens>(sim, po);
  pd::UniaxialOptions uo;
  uo.max_strain = max_strain;
  uo.stop_after_peak = 0;
  uo.history_every = 50;
  pd::UniaxialTest test(sim, platens, uo);
  test.run([](const pd::Measurement&) { return true; });
  const pd::PlatenReading r = platens->reading();

  DiscReading out;
  out.load = 0.5 * (r.top_force + r.bottom_force);
  out.points = model.points.size();
  out.steps = sim.state().step;
  // The centre's points: the 2 × 2 columns around it, |y|, |z − R| < h, through the thickness.
  // Least-squares gradient G of u over them (the offsets are symmetric: ΣddT is diagonal),
  // which is the central difference over one spacing: it reads the strain at the centre to
  // k h²/12 ≈ 0.3 % (σ_yy falls off as 1 − 16 y²/D² along the horizontal diameter).
  // The contact strip: the disc's top row of points (within h/2 of its highest point), which a
  // flat platen on a lattice disc touches all at once; its half-width b counts their cells.
  const std::vector<double> u = sim.to_input_order(sim.state().u, 3);
  const std::vector<double>& x = model.points.x;
  std::array<std::array<double, 3>, 3> sud{}, sdd{};
  std::array<double, 3> su{}, sd{};
  double n = 0, ztop = -INFINITY;
  for (std::size_t i = 0; i < model.points.size(); ++i) ztop = std::max(ztop, x[3 * i + 2]);
  for (std::size_t i = 0; i < model.points.size(); ++i) {
    if (x[3 * i + 2] > ztop - 0.5 * h) out.contact_half_width = std::max(out.contact_half_width, std::abs(x[3 * i + 1]) + 0.5 * h);
    const double d[3] = {x[3 * i] - 0.5 * kT, x[3 * i + 1], x[3 * i + 2] - kR};
    if (std::abs(d[1]) > h || std::abs(d[2]) > h) continue;
    n += 1;
    for (int a = 0; a < 3; ++a) {
      su[a] += u[3 * i + a], sd[a] += d[a];
      for (int b = 0; b < 3; ++b) sud[a][b] += u[3 * i + a] * d[b], sdd[a][b] += d[a] * d[b];
    }
  }
  out.contacts = r.contacts;
  out.centre_points = static_cast<std::size_t>(n);
  double g[3][3];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) g[a][b] = (sud[a][b] - su[a] * sd[b] / n) / (sdd[b][b] - sd[b] * sd[b] / n);
  const double E = 20e9, nu = 0.2;
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  const double trace = g[0][0] + g[1][1] + g[2][2];
  out.centre_stress = lambda * trace + 2 * mu * g[1][1];
  out.centre_vertical = lambda * trace + 2 * mu * g[2][2];
  return out;
}

// Tolerance of the issue: 5 %, against Hondros' centre stress for the contact strip the PD disc
// has: a flat platen on the lattice disc touches its whole top row of points, a strip of
// half-width b = 7.5 mm at h = 2.5 mm (b/R = 0.3, 2α = 35°), which lowers the centre's tension
// by 13 % from the line load's 2P/(π D t) (printed too). The remaining errors: the centre lies
// 3.3 δ from the rim (δ = 3h = 7.5 mm), the contact pressure is vertical rather than radial,
// the disc's t/D = 0.5 makes the through-thickness stress non-zero (the closed forms are plane
// stress), and inertia (< 1 % at this ramp).
TEST(BrazilianElastic, CentreStressIsHondrosForTheContactStrip) {
  test::ScopedThreads threads(1);
  const double h = 2.5e-3;
  const DiscReading r = load_disc(h, 4e-4);
  const double line = 2 * r.load / (std::numbers::pi * kD * kT);
  const double alpha = std::asin(r.contact_half_width / kR);
  const auto f = hondros_centre(alpha);
  std::printf("Brazilian elastic disc (h %.3g mm, %zu points, %zu at the centre, %llu steps, %zu in contact): P = "
              "%.4g N, contact strip b = %.4g mm (2α = %.1f°); PD σ_yy = %.4g Pa: %+.2f %% from Hondros %.4g Pa, "
              "%+.2f %% from the line load's 2P/(πDt) = %.4g Pa; PD σ_zz = %.4g Pa: %+.2f %% from Hondros %.4g Pa, "
              "%+.2f %% from −6P/(πDt)\n",
              1e3 * h, r.points, r.centre_points, static_cast<unsigned long long>(r.steps), r.contacts, r.load,
              1e3 * r.contact_half_width, 2 * alpha * 180 / std::numbers::pi, r.centre_stress,
              100 * (r.centre_stress / (f[0] * line) - 1), f[0] * line, 100 * (r.centre_stress / line - 1), line,
              r.centre_vertical, 100 * (r.centre_vertical / (f[1] * line) - 1), f[1] * line,
              100 * (r.centre_vertical / (-3 * line) - 1));
  ASSERT_GT(r.load, 0);
  EXPECT_NEAR(r.centre_stress, f[0] * line, 0.05 * f[0] * line);
  EXPECT_NEAR(r.centre_vertical, f[1] * line, 0.05 * std::abs(f[1] * line));
}

// Tolerance of the issue: 5 %, against the line load's closed form σ_yy = 2P/(π D t) and
// σ_zz = −6P/(π D t) (Hertz; Frocht), on the same disc with its lattice shifted by h/2 so that
// its centre is a point and each platen touches the single row of points on the loaded
// diameter (b = h/2, 2α = 5.7°, where Hondros' factor is 1 − 0.3 %): a line load. Measured at
// h = 2.5 mm: −1.8 % and −2.0 %. The other errors are those of the strip test above.
TEST(BrazilianElastic, CentreStressIsTheLineLoadsForALineContact) {
  test::ScopedThreads threads(1);
  const double h = 2.5e-3;
  const DiscReading r = load_disc(h, 4e-4, true);
  const double line = 2 * r.load / (std::numbers::pi * kD * kT);
  std::printf("Brazilian elastic disc, line contact (h %.3g mm, %zu points, %zu at the centre, %llu steps, %zu in contact, strip b %.4g mm): P = "
              "%.4g N; PD σ_yy = %.4g Pa: %+.2f %% from the line load's 2P/(πDt) = %.4g Pa; PD σ_zz = %.4g Pa: "
              "%+.2f %% from −6P/(πDt)\n",
              1e3 * h, r.points, r.centre_points, static_cast<unsigned long long>(r.steps), r.contacts,
              1e3 * r.contact_half_width, r.load, r.centre_stress, 100 * (r.centre_stress / line - 1), line,
              r.centre_vertical, 100 * (r.centre_vertical / (-3 * line) - 1));
  ASSERT_GT(r.load, 0);
  EXPECT_NEAR(r.centre_stress, line, 0.05 * line);
  EXPECT_NEAR(r.centre_vertical, -3 * line, 0.05 * 3 * line);
}

}  // namespace
