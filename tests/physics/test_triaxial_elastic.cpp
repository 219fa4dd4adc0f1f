// Elastic triaxial cylinder (issue #23 item 2): the membrane's pressure and the servo-held
// platens make a hydrostatic state of volumetric strain p/K, and p plus axial loading the
// lateral strain of Hooke's law.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "pd/loading.hpp"
#include "pd/membrane.hpp"
#include "pd/platens.hpp"
#include "pd/simulation.hpp"
#include "pd_fixtures.hpp"

namespace {

constexpr double kD = 0.05, kH = 0.1, kSpacing = 2.5e-3;

// The lattice cylinder of test_elastic_cylinder.cpp; the membrane loads its rim, the points
// within a spacing of r = D/2.
pd::Model triaxial_cylinder() { return test::cylinder_sample(kD, kH, kSpacing, test::cement(3 * kSpacing)); }

struct TriaxialResult {
  double axial = 0;      // platen strain, compression > 0
  double lateral = 0;    // Membrane::lateral_strain, compression > 0
  double volumetric = 0; // 1 − (1 − ε_a)(1 − ε_r)², as /history/strain_volumetric
  double stress = 0;     // σ₁ from the platens [Pa]
  std::uint64_t steps = 0;
};

struct TriaxialRun {
  TriaxialResult stage;  // at the last history row of the isotropic stage (p > 0)
  TriaxialResult end;    // at the end of the axial loading
};

// p on the frictionless cylinder without damage: the isotropic stage (defaults: 20 transit
// times of ramp, as many of hold), then axial loading at ε̇ = 2/s (quasi-static as in
// test_elastic_cylinder.cpp) until the platen strain reaches max_strain. Stepped at the
// measured bond bound (docs/solver.md §5): half the estimate's steps (2,937 against 5,761 to
// the end), the same strains to 0.01 % (−0.76 % against −0.75 % below).
TriaxialRun run_triaxial(double p, double max_strain) {
  pd::Model model = triaxial_cylinder();
  pd::SolverOptions opt;
  opt.damage = false;
  opt.bond_step_bound = pd::BondStepBound::measured;
  pd::Simulation sim(model, opt);
  pd::RigidPlatenOptions po = test::elastic_platen_options(*model.sample);
  po.isotropic.pressure = p;
  auto platens = std::make_shared<pd::RigidPlatens>(sim, po);
  pd::MembraneOptions mo;
  mo.pressure = p;
  mo.ramp_time = platens->confining_ramp_time();
  mo.radius = 0.5 * kD;  // as pdsolve: /sample@diameter and @center
  mo.centre = model.sample->center;
  auto membrane = std::make_shared<pd::Membrane>(sim, mo);
  sim.add_external_force(membrane);
  pd::UniaxialOptions uo;
  uo.max_strain = max_strain;
  uo.stop_after_peak = 0;
  uo.history_every = 10;
  pd::UniaxialTest test(sim, platens, uo);
  const auto reading = [&](const pd::Measurement& m) {
    TriaxialResult r;
    r.axial = m.strain;
    r.stress = m.stress;
    r.lateral = membrane->lateral_strain(sim);
    r.volumetric = 1 - (1 - r.axial) * (1 - r.lateral) * (1 - r.lateral);
    r.steps = sim.state().step;
    return r;
  };
  TriaxialRun out;
  test.run([&](const pd::Measurement& m) {
    if (m.time < platens->stage_end()) out.stage = reading(m);
    return true;
  });
  out.end = reading(test.measure(false));
  return out;
}

// One run, p = 2 MPa then axial loading to ε_a = 1e-3, checked at the end of its isotropic
// stage and of its loading (one run for both saves the stage's 1.4 ms of simulated time).
//
// Hydrostatic, at the stage's last history row: ε_v = p/K, K = E/(3(1 − 2ν)) = 11.1 GPa for
// the cement (E 20 GPa, ν 0.2). Tolerance 3 % (the issue's): the affine-corrected lattice reads
// E within 0.3 % (test_elastic_cylinder.cpp); the rest is the membrane's and platens' load at
// the outermost points and the lattice's staircase, which the area calibration makes exact
// only on average. Measured +1.48 %. The servo holds σ₁ at p within 1 %.
//
// Axial, at the end: Hooke's law with σ₂ = σ₃ = p and σ₁ the platens' stress, all compression
// > 0 and strains contraction > 0: ε_lat = ((1 − ν) p − ν σ₁)/E (a tension-positive
// ε₃ = (σ₃ − ν(σ₁ + σ₂))/E with σ → −σ, ε → −ε). At p 2 MPa, ε_a 1e-3 (σ₁ ≈ 21 MPa) it is
// −1.2e-4, an expansion. The closed form is a difference of two terms, which amplifies an
// error in ν by (p + σ₁)/|ε_lat E| ≈ 9, so it is taken with the E and ν of this lattice
// cylinder, read from the same loading at p = 0 (E = σ₁/ε_a, ν = −ε_lat E/σ₁: 20.05 GPa and
// 0.195, 2.5 % below the material's 0.2): what is left is the membrane's and the servo's
// error. Tolerance 3 % (the issue's); measured −0.76 %. Against the material's E and ν the
// gap is −5.3 % (docs/validation.md §9), the 2.5 % in ν amplified: that check holds 6 %.
TEST(TriaxialElastic, HydrostaticStageIsPOverKAndAxialLoadingIsHookes) {
  test::ScopedThreads threads(1);
  const double p = 2e6, E = 20e9, nu = 0.2, K = E / (3 * (1 - 2 * nu));
  const TriaxialRun run = run_triaxial(p, 1e-3);
  const TriaxialResult& h = run.stage;
  std::printf("hydrostatic p %.3g Pa (h 2.5 mm): eps_v %.5g against p/K %.5g (%+.2f %%), eps_a %.4g, eps_r %.4g, "
              "sigma1 %.5g Pa, %llu steps\n",
              p, h.volumetric, p / K, 100 * (h.volumetric * K / p - 1), h.axial, h.lateral, h.stress,
              static_cast<unsigned long long>(h.steps));
  EXPECT_NEAR(h.stress, p, 0.01 * p);
  EXPECT_NEAR(h.volumetric, p / K, 0.03 * p / K);

  const TriaxialResult free = run_triaxial(0, 1e-3).end;
  const double E_lattice = free.stress / free.axial, nu_lattice = -free.lateral * E_lattice / free.stress;
  const TriaxialResult& r = run.end;
  const double expected = ((1 - nu_lattice) * p - nu_lattice * r.stress) / E_lattice;
  const double material = ((1 - nu) * p - nu * r.stress) / E;
  std::printf("triaxial p %.3g Pa, eps_a %.4g: sigma1 %.5g Pa, eps_lat %.5g against %.5g with the lattice's "
              "E %.5g Pa, nu %.4g (%+.2f %%), against %.5g with the material's (%+.2f %%); %llu steps\n",
              p, r.axial, r.stress, r.lateral, expected, E_lattice, nu_lattice, 100 * (r.lateral / expected - 1),
              material, 100 * (r.lateral / material - 1), static_cast<unsigned long long>(r.steps));
  EXPECT_NEAR(r.lateral, expected, 0.03 * std::abs(expected));
  EXPECT_NEAR(r.lateral, material, 0.06 * std::abs(material));
}

}  // namespace
