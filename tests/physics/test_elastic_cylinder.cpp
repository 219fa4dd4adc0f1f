// Elastic cylinder between frictionless rigid platens (issue "pdsolve" item 6): E from the
// σ–ε slope and ν from the lateral strain at mid-height, against the material's E and ν.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "pd/loading.hpp"
#include "pd/platens.hpp"
#include "pd/simulation.hpp"
#include "pd_fixtures.hpp"

namespace {

struct CylinderResult {
  double E = 0;          // σ–ε slope after the speed ramp [Pa]
  double nu = 0;         // −ε_lateral/ε_axial at mid-height
  double strain = 0;     // final platen strain
  std::uint64_t steps = 0;
};

// D 50 × H 100 mm cement cylinder on a cubic lattice of spacing h, δ = 3h, no damage,
// loaded at ε̇ to max_strain; the platens' speed ramp lasts 5 longitudinal transit times.
CylinderResult compress_cylinder(double h, pd::SurfaceCorrection correction) {
  const double D = 0.05, H = 0.1, delta = 3 * h;
  pd::Model model = test::cylinder_sample(D, H, h, test::cement(delta));
  pd::SolverOptions opt;
  opt.damage = false;
  opt.surface_correction = correction;
  pd::Simulation sim(model, opt);
  auto platens = std::make_shared<pd::RigidPlatens>(sim, test::elastic_platen_options(*model.sample));
  pd::UniaxialOptions uo;
  uo.max_strain = 6e-4;
  uo.stop_after_peak = 0;
  uo.history_every = 10;
  pd::UniaxialTest test(sim, platens, uo);
  std::vector<double> eps, sig;
  test.run([&](const pd::Measurement& m) {
    if (m.time > platens->ramp_time()) {
      eps.push_back(m.strain);
      sig.push_back(m.stress);
    }
    return true;
  });
  CylinderResult r;
  // Least-squares slope of σ(ε) after the ramp.
  double se = 0, ss = 0, see = 0, ses = 0;
  const double n = static_cast<double>(eps.size());
  for (std::size_t k = 0; k < eps.size(); ++k) {
    se += eps[k];
    ss += sig[k];
    see += eps[k] * eps[k];
    ses += eps[k] * sig[k];
  }
  r.E = (n * ses - se * ss) / (n * see - se * se);
  // Mid-height: lateral strain = LS slope of u_r(r) over the two layers at z = H/2 ± h/2,
  // axial strain = LS slope of u_z(z) over the middle half of the height (an extensometer).
  const std::vector<double> u = sim.to_input_order(sim.state().u, 3);
  const std::vector<double>& x = model.points.x;
  double srr = 0, sur = 0, sz = 0, szz = 0, su = 0, szu = 0, nz = 0;
  for (std::size_t i = 0; i < model.points.size(); ++i) {
    const double z = x[3 * i + 2];
    if (std::abs(z - H / 2) < h) {
      const double rr = std::hypot(x[3 * i], x[3 * i + 1]);
      srr += rr * rr;
      sur += (u[3 * i] * x[3 * i] + u[3 * i + 1] * x[3 * i + 1]);
    }
    if (std::abs(z - H / 2) < H / 4) {
      sz += z;
      szz += z * z;
      su += u[3 * i + 2];
      szu += z * u[3 * i + 2];
      nz += 1;
    }
  }
  const double e_lat = sur / srr;
  const double e_ax = (nz * szu - sz * su) / (nz * szz - sz * sz);
  r.nu = -e_lat / e_ax;
  r.strain = test.measure(false).strain;
  r.steps = sim.state().step;
  return r;
}

// Tolerances of the issue: E within 3 %, ν within 0.02. The affine-consistent correction is
// needed for them: plain LPS puts the cylinder's E 6 % too high at h = 2.5 mm, δ = 3h (the
// surface effect, DESIGN §3.1; docs/solver.md has the numbers), and it is what is checked.
// Remaining errors: the lattice's cross-section exceeds π D²/4 by 0.6 %, inertia < 1 %.
TEST(ElasticCylinder, YoungsModulusAndPoissonRatioWithSurfaceCorrection) {
  test::ScopedThreads threads(1);
  const CylinderResult r = compress_cylinder(2.5e-3, pd::SurfaceCorrection::affine);
  std::printf("elastic cylinder (affine-consistent LPS, h 2.5 mm): E = %.4g Pa (%+.2f %%), ν = %.4f, "
              "%llu steps\n",
              r.E, 100 * (r.E / 20e9 - 1), r.nu, static_cast<unsigned long long>(r.steps));
  EXPECT_NEAR(r.strain, 6e-4, 1e-5);
  EXPECT_NEAR(r.E, 20e9, 0.03 * 20e9);
  EXPECT_NEAR(r.nu, 0.2, 0.02);
}

}  // namespace
