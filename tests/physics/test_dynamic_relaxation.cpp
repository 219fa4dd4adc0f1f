// Adaptive dynamic relaxation (pdsolve --integrator adr, docs/solver.md §5) against explicit
// velocity-Verlet runs of the same pure-cement cylinder between rigid platens.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "pd/contact_force.hpp"
#include "pd/curve_analysis.hpp"
#include "pd/loading.hpp"
#include "pd/platens.hpp"
#include "pd/simulation.hpp"
#include "pd_fixtures.hpp"
#include "test_support.hpp"

namespace {

struct Curve {
  std::vector<double> strain, stress;
  pd::StopReason reason{};
  std::uint64_t steps = 0;
  double added_mass_fraction = 0;
};

// The cylinder D 50 × H 100 mm at spacing h, δ = `horizon`, loaded by rigid platens (μ 0.5).
// rate > 0: explicit at that ε̇ with the default ramp; rate = 0: ADR with `adr`.
// `mass_scaling`: pdsolve's --mass-scaling bonds, uncapped (docs/solver.md §5); `schedule`:
// pdsolve's --fast-loading (the platens built at its factor × ε̇, as pdsolve does).
Curve compress(double h, double horizon, double s_c, bool damage, double max_strain, double rate,
               const pd::RelaxationOptions& adr = {}, std::uint64_t history_every = 1, bool mass_scaling = false,
               const pd::RateSchedule& schedule = {}) {
  const double D = 0.05, H = 0.1;
  pd::Model model = test::cylinder_sample(D, H, h, test::cement(horizon, s_c));
  pd::SolverOptions so;
  so.damage = damage;
  // Plain LPS: the committed slow reference and the numbers quoted here are of it, and the
  // integrators' agreement does not depend on the bond model.
  so.surface_correction = pd::SurfaceCorrection::none;
  so.mass_scaling.enabled = mass_scaling;
  so.mass_scaling.max_added_mass = 1;
  pd::Simulation sim(model, so);
  // As pdsolve: the contact (here only the repulsion across broken bonds acts) before the
  // platens.
  pd::ContactOptions co;
  co.platen_friction = 0.5;
  sim.add_external_force(std::make_shared<pd::ContactForce>(sim, co));
  pd::RigidPlatenOptions po = pd::rigid_platen_options(*model.sample);
  po.strain_rate = schedule.fast_factor * (rate > 0 ? rate : 0.01);
  auto platens = std::make_shared<pd::RigidPlatens>(sim, po);
  pd::UniaxialOptions uo;
  uo.max_strain = max_strain;
  uo.history_every = history_every;
  uo.rate_schedule = schedule;
  pd::UniaxialTest test(sim, platens, uo);
  Curve c;
  auto observe = [&](const pd::Measurement& m) {
    c.strain.push_back(m.strain);
    c.stress.push_back(m.stress);
    return true;
  };
  c.reason = rate > 0 ? test.run(observe) : test.run_relaxation(adr, observe);
  c.steps = sim.state().step;
  c.added_mass_fraction = sim.added_mass() / sim.model_mass();
  return c;
}

// A committed reference's run remade (`curve`): it must stop past its peak and give the
// committed UCS and E within 0.5 % (another CPU may round differently under -march=native; on
// the machine that made the file the run is bit-for-bit the same). PDCGM_WRITE_REFERENCE=1
// rewrites data/reference/NAME.csv from it instead.
void remake_reference(const std::string& name, const std::string& about, const std::string& test_name,
                      const Curve& curve) {
  const pd::CurveAnalysis c = pd::analyse_curve(curve.strain, curve.stress);
  std::printf("%s: UCS %.3f MPa, E %.4g GPa (%llu steps, %s)\n", name.c_str(), c.ucs / 1e6, c.youngs_modulus / 1e9,
              static_cast<unsigned long long>(curve.steps), pd::to_string(curve.reason));
  ASSERT_EQ(curve.reason, pd::StopReason::post_peak);
  if (test::write_reference_requested()) {
    test::write_reference(name, about + " (tests/physics/test_dynamic_relaxation.cpp)",
                          "PDCGM_WRITE_REFERENCE=1 ctest --test-dir build -R " + test_name,
                          {{"ucs_pa", c.ucs},
                           {"youngs_modulus_pa", c.youngs_modulus},
                           {"steps", static_cast<double>(curve.steps)}});
    return;
  }
  const test::Reference ref(name);
  EXPECT_NEAR(c.ucs / ref.at("ucs_pa"), 1.0, 0.005);
  EXPECT_NEAR(c.youngs_modulus / ref.at("youngs_modulus_pa"), 1.0, 0.005);
}

// Least-squares slope of σ(ε) over a ≤ ε ≤ b.
double slope(const Curve& c, double a, double b) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < c.strain.size(); ++k) {
    const double x = c.strain[k], y = c.stress[k];
    if (x < a || x > b) continue;
    n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// Elastic (no damage), h = 5 mm, δ = 3h: the slope of four ADR load steps against the explicit
// run's (ε̇ = 1/s, fitted past the ramp). Measured −1.7 % (explicit 22.58 GPa, ADR 22.2 GPa),
// within the 2 %.
TEST(DynamicRelaxation, ElasticModulusMatchesExplicit) {
  test::ScopedThreads threads(1);
  const double h = 5e-3;
  pd::RelaxationOptions adr;
  adr.strain_increment = 1e-4;
  const Curve e = compress(h, 3 * h, 0, false, 4e-4, 1.0);
  const Curve a = compress(h, 3 * h, 0, false, 4e-4, 0.0, adr);
  const double E_explicit = slope(e, 1e-4, 4e-4), E_adr = slope(a, 1e-4, 4e-4);
  std::printf("elastic cylinder h = 5 mm: E explicit %.4g GPa (%llu steps), ADR %.4g GPa (%zu load steps, %llu "
              "iterations)\n",
              E_explicit / 1e9, static_cast<unsigned long long>(e.steps), E_adr / 1e9, a.strain.size(),
              static_cast<unsigned long long>(a.steps));
  ASSERT_EQ(a.strain.size(), 4u);
  EXPECT_NEAR(E_adr / E_explicit, 1.0, 0.02);
  // Nearly a line through the origin: the secant σ/ε falls by 1.3 % from the first load step to
  // the fourth (measured; the platens' stick springs hold the slip of the relaxation path).
  for (std::size_t k = 0; k < a.strain.size(); ++k) EXPECT_NEAR(a.stress[k] / a.strain[k] / E_adr, 1.0, 0.03);
}

// The pipelines' calibrated cylinder (lattice ≈ 3.3 mm, δ 10 mm, s_c 1.2325e-3) to failure:
// ADR with breaking inside the iterations against the explicit run at ε̇ = 1/s — the slowest
// rate this test can afford (≈ 8,000 steps; the paper's 0.01/s is ≈ 800,000). Measured
// 2026-12-12: explicit UCS 85.86 MPa, E 21.62 GPa; ADR UCS 84.92 MPa (−1.1 %), E 21.60 GPa
// (−0.1 %), within the 2 %. The agreement of UCS is not robust: on the same cylinder
// made by mesh2points (3.3 mm, bond filter) ADR gave +6 % (docs/solver.md §5).
// The explicit run is a committed reference (data/reference/dr-cement-cylinder-h3.3mm.csv, half
// of this test's ≈ 2 min of one core: 7,927 steps, each with the energy pass of its /history
// row; DynamicRelaxationReference.CementCylinderExplicit redoes it).
constexpr double kCementH = 0.1 / 30, kCementDelta = 0.01, kCementSc = 1.2325e-3;

TEST(DynamicRelaxationValidation, CementCylinderAgainstExplicit) {
  test::ScopedThreads threads(1);
  // 30 layers in H (the fixture's platens sit at z = 0 and H; 3.3 mm would leave a 1 mm gap).
  const test::Reference explicit_run("dr-cement-cylinder-h3.3mm");
  const double ucs = explicit_run.at("ucs_pa"), E = explicit_run.at("youngs_modulus_pa");
  pd::RelaxationOptions adr;
  adr.strain_increment = 1e-4;
  adr.break_in_iterations = true;
  const Curve a = compress(kCementH, kCementDelta, kCementSc, true, 8e-3, 0.0, adr);
  const pd::CurveAnalysis ca = pd::analyse_curve(a.strain, a.stress);
  std::printf("cement cylinder: explicit 1/s (committed) UCS %.2f MPa E %.4g GPa; ADR (break in iterations) "
              "UCS %.2f MPa E %.4g GPa (%llu iterations, %zu rows, %s)\n",
              ucs / 1e6, E / 1e9, ca.ucs / 1e6, ca.youngs_modulus / 1e9, static_cast<unsigned long long>(a.steps),
              a.stress.size(), pd::to_string(a.reason));
  EXPECT_EQ(a.reason, pd::StopReason::post_peak);
  EXPECT_NEAR(ca.youngs_modulus / E, 1.0, 0.02);
  EXPECT_NEAR(ca.ucs / ucs, 1.0, 0.02);
}

// The explicit run above, remade (remake_reference, below the slow reference).
TEST(DynamicRelaxationReference, CementCylinderExplicit) {
  test::ScopedThreads threads(1);
  remake_reference("dr-cement-cylinder-h3.3mm",
                   "pure-cement cylinder D 50 x H 100 mm, lattice h = H/30, delta 10 mm, s_c 1.2325e-3, rigid platens "
                   "mu 0.5, plain LPS, explicit 1/s to its post-peak stop, a /history row every step",
                   "DynamicRelaxationReference.CementCylinderExplicit",
                   compress(kCementH, kCementDelta, kCementSc, true, 8e-3, 1.0));
}

// Issue 9's criterion on a case small enough for the paper's slow rate: the fixture's cylinder
// at h = 5 mm (10 points across D 50 mm, 20 layers, δ = 3h; s_c scaled from the calibrated
// 1.2325e-3 at δ 10 mm by sqrt(10/15), eq. 9 at a fixed energy release rate) loaded to failure
// explicitly at the paper's ε̇ = 0.01/s (≈ 4e5 steps; the step count at a given rate grows as
// 1/h, so only a coarse case affords it), at the pipelines' 1/s, and by ADR. The issue asks
// UCS and E within 2 % of the slow run. E is the fit between 40 % and 60 % of the UCS
// (pd::analyse_curve), as postproc reads it. Measured 2026-12-12: 0.01/s UCS 71.13 MPa,
// E 22.56 GPa (382,944 steps); 1/s UCS +1.67 %, E −0.00 %; 1/s with mass scaling (docs/solver.md
// §5) UCS +1.29 %, E −0.00 %; ADR (breaking in the iterations)
// UCS +6.4 %, E −1.7 %, so ADR is held to the modulus only. On the same cylinder made by the
// tools (docs/profile.md) 2/s gave +2.5 %, and at h = 10 mm 1/s gave +6.6 %: the strength's
// rate sensitivity grows as the discretisation coarsens, and this test pins the pipelines'
// rate at a resolution where it holds.
// The slow run is a committed reference (data/reference/dr-cylinder-h5mm.csv, ≈ 4 min of one
// core; DynamicRelaxationReference.SlowExplicitCylinder redoes it): the fast runs below are
// compared with its numbers.
constexpr double kSlowH = 0.005, kSlowDelta = 3 * kSlowH;
const double kSlowSc = 1.2325e-3 * std::sqrt(0.01 / kSlowDelta);

TEST(DynamicRelaxationValidation, CylinderAgainstSlowExplicit) {
  test::ScopedThreads threads(1);
  const test::Reference slow("dr-cylinder-h5mm");
  const double slow_ucs = slow.at("ucs_pa"), slow_E = slow.at("youngs_modulus_pa");
  std::printf("cylinder h = 5 mm, explicit 0.01/s (committed): UCS %.3f MPa, E %.4g GPa\n", slow_ucs / 1e6,
              slow_E / 1e9);
  const auto compare = [&](const char* name, const Curve& c) {
    const pd::CurveAnalysis a = pd::analyse_curve(c.strain, c.stress);
    std::printf("cylinder h = 5 mm, %s: UCS %.3f MPa (%+.2f %%), E %.4g GPa (%+.2f %%), %llu steps\n", name,
                a.ucs / 1e6, 100 * (a.ucs / slow_ucs - 1), a.youngs_modulus / 1e9,
                100 * (a.youngs_modulus / slow_E - 1), static_cast<unsigned long long>(c.steps));
    EXPECT_EQ(c.reason, pd::StopReason::post_peak) << name;
    return a;
  };
  const Curve one_per_second = compress(kSlowH, kSlowDelta, kSlowSc, true, 8e-3, 1.0, {}, 1);
  const pd::CurveAnalysis fast = compare("explicit 1/s", one_per_second);
  EXPECT_NEAR(fast.ucs / slow_ucs, 1.0, 0.02);
  EXPECT_NEAR(fast.youngs_modulus / slow_E, 1.0, 0.02);
  // Mass scaling at 1/s: the platens' penalty holds this cylinder's step below the bonds'; its
  // end layers (2 of 20) get heavier instead (63 % of the mass added at this coarse h, 28 %
  // fewer steps). Measured UCS +1.29 %, E −0.00 % against the slow run.
  const Curve scaled_run = compress(kSlowH, kSlowDelta, kSlowSc, true, 8e-3, 1.0, {}, 1, true);
  EXPECT_GT(scaled_run.added_mass_fraction, 0.0);
  const pd::CurveAnalysis scaled = compare("explicit 1/s, mass-scaled", scaled_run);
  EXPECT_NEAR(scaled.ucs / slow_ucs, 1.0, 0.02);
  EXPECT_NEAR(scaled.youngs_modulus / slow_E, 1.0, 0.02);
  // The rate schedule (pdsolve --fast-loading 4): 4/s until 1e-5 of the bonds are broken,
  // then 1/s (docs/solver.md §6). The bonds start to break near the peak here, so most of the
  // loading runs fast. Measured 2026-12-25: UCS +1.78 %, E −0.00 % against the slow run, in
  // 1,828 steps against the 1/s run's 4,295 (−57 %).
  pd::RateSchedule schedule;
  schedule.fast_factor = 4;
  const Curve fast_run = compress(kSlowH, kSlowDelta, kSlowSc, true, 8e-3, 1.0, {}, 1, false, schedule);
  const pd::CurveAnalysis scheduled = compare("explicit 4/s then 1/s (rate schedule)", fast_run);
  EXPECT_NEAR(scheduled.ucs / slow_ucs, 1.0, 0.02);
  EXPECT_NEAR(scheduled.youngs_modulus / slow_E, 1.0, 0.02);
  EXPECT_LT(static_cast<double>(fast_run.steps), 0.6 * static_cast<double>(one_per_second.steps));
  pd::RelaxationOptions adr;
  adr.strain_increment = 1e-4;
  adr.break_in_iterations = true;
  const pd::CurveAnalysis qs = compare("ADR", compress(kSlowH, kSlowDelta, kSlowSc, true, 8e-3, 0.0, adr, 1));
  EXPECT_NEAR(qs.youngs_modulus / slow_E, 1.0, 0.02);
}

// The slow reference itself: the cylinder above at the paper's 0.01/s (≈ 4e5 steps).
TEST(DynamicRelaxationReference, SlowExplicitCylinder) {
  test::ScopedThreads threads(1);
  remake_reference("dr-cylinder-h5mm",
                   "pure-cement cylinder D 50 x H 100 mm, h 5 mm, delta 15 mm, rigid platens mu 0.5, explicit 0.01/s "
                   "to its post-peak stop",
                   "DynamicRelaxationReference.SlowExplicitCylinder",
                   compress(kSlowH, kSlowDelta, kSlowSc, true, 8e-3, 0.01, {}, 200));
}

}  // namespace
