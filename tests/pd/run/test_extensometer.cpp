// The extensometer strain over the middle half of a sample (extensometer.hpp, issue #18).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "../physics/pd_fixtures.hpp"
#include "geom/error.hpp"
#include "pd/extensometer.hpp"
#include "pd/loading.hpp"
#include "pd/platens.hpp"
#include "pd/simulation.hpp"

namespace {

/// u = (ν ε x, ν ε y, −ε z + c) at every model point: a homogeneous axial strain ε with its
/// Poisson expansion and a rigid shift c along the axis.
std::vector<double> homogeneous_u(const pd::Model& m, double eps, double nu, double c) {
  std::vector<double> u(m.points.x.size());
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    u[3 * i] = nu * eps * m.points.x[3 * i];
    u[3 * i + 1] = nu * eps * m.points.x[3 * i + 1];
    u[3 * i + 2] = -eps * m.points.x[3 * i + 2] + c;
  }
  return u;
}

/// Points of the cylinder lattice at height z (within 1e-9 m).
std::size_t points_at(const pd::Model& m, double z) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < m.points.size(); ++i) n += std::abs(m.points.x[3 * i + 2] - z) < 1e-9;
  return n;
}

}  // namespace

// A homogeneous strain is measured exactly: ε_ext = ε to round-off (checked to 1e-9
// relative, tighter than the 1e-6), whatever the rigid shift and the lateral
// expansion, for planes between point layers (two layers per band) and planes near a layer
// (one layer per band, whose heights are off the planes: L ≠ H/2).
TEST(Extensometer, HomogeneousStrainOfALatticeCylinderIsExact) {
  struct Case {
    double D, H, h;
    double gauge;                // expected L [m]
    double layer_lo, layer_hi;   // a layer height in each band
  };
  // H = 0.1, h = 5 mm: planes at 25 and 75 mm, midway between the layers at 22.5/27.5 and
  // 72.5/77.5 mm, so both enter each band and L = H/2. H = 30 mm, h = 2 mm (the smoke
  // sample's): planes at 7.5 and 22.5 mm, the nearest layers at 7 and 23 mm, L = 16 mm.
  for (const Case& c : {Case{0.05, 0.1, 5e-3, 0.05, 0.0225, 0.0725}, Case{0.025, 0.03, 2e-3, 0.016, 0.007, 0.023}}) {
    const pd::Model m = test::cylinder_sample(c.D, c.H, c.h, test::cement(3.015 * c.h));
    pd::Simulation sim(m, {});
    const pd::ExtensometerOptions o = pd::extensometer_options(m);
    EXPECT_DOUBLE_EQ(o.bottom_plane, 0.25 * c.H);
    EXPECT_DOUBLE_EQ(o.top_plane, 0.75 * c.H);
    EXPECT_NEAR(o.half_thickness, 0.55 * c.h, 1e-12);
    const pd::Extensometer ext(sim, o);
    EXPECT_NEAR(ext.gauge_length(), c.gauge, 1e-12);
    const bool two_layers = c.gauge == 0.5 * c.H;
    EXPECT_EQ(ext.band_points(0), points_at(m, c.layer_lo) * (two_layers ? 2 : 1));
    EXPECT_EQ(ext.band_points(1), points_at(m, c.layer_hi) * (two_layers ? 2 : 1));
    EXPECT_EQ(ext.strain(sim), 0.0);  // u = 0
    EXPECT_FALSE(std::signbit(ext.strain(sim)));  // +0, not −0, in an unloaded first row
    for (double eps : {1e-3, -2e-4, 3e-6}) {
      sim.set_displacement(homogeneous_u(m, eps, 0.2, 7e-5));
      EXPECT_NEAR(ext.strain(sim), eps, 1e-9 * std::abs(eps)) << "H = " << c.H << ", ε = " << eps;
    }
  }
}

// Platen bodies never count: a platen body whose points sit at the gauge planes' heights
// (beside the sample, unbonded to it) moves wildly, and the strain is still the sample's.
TEST(Extensometer, LeavesPlatenBodiesOut) {
  const double D = 0.05, H = 0.1, h = 5e-3;
  pd::Model m = test::cylinder_sample(D, H, h, test::cement(3.015 * h));
  const std::size_t n_sample = m.points.size(), layer = points_at(m, 0.0225);
  m.bodies.kind.push_back(static_cast<int>(pd::BodyKind::platen));
  m.bodies.material.push_back(0);
  m.bodies.name.push_back("platen");
  m.bodies.surface.resize(2);
  m.bodies.volume_correction.push_back(1.0);
  for (double z : {0.0225, 0.0275, 0.0725, 0.0775})
    for (int k = 0; k < 4; ++k) {
      m.points.x.insert(m.points.x.end(), {0.1 + k * h, 0.0, z});
      m.points.volume.push_back(h * h * h);
      m.points.radius.push_back(0.5 * h);
      m.points.body.push_back(1);
      m.points.surface.push_back(0);
      m.points.normal.insert(m.points.normal.end(), {0, 0, 0});
    }
  pd::Simulation sim(m, {});
  const pd::Extensometer ext(sim, pd::extensometer_options(m));
  std::vector<double> u = homogeneous_u(m, 1e-3, 0.2, 0.0);
  for (std::size_t i = n_sample; i < m.points.size(); ++i) u[3 * i + 2] = (i % 2 ? 1.0 : -1.0) * 1e-2;
  sim.set_displacement(u);
  EXPECT_NEAR(ext.strain(sim), 1e-3, 1e-12);
  EXPECT_EQ(ext.band_points(0), 2 * layer);  // the sample's two layers only
}

TEST(Extensometer, RefusesAnEmptyBandOrNoSample) {
  const pd::Model m = test::cylinder_sample(0.05, 0.1, 5e-3, test::cement(15e-3));
  pd::Simulation sim(m, {});
  pd::ExtensometerOptions o = pd::extensometer_options(m);
  o.half_thickness = 1e-4;  // between the layers at 22.5 and 27.5 mm: no point
  try {
    pd::Extensometer ext(sim, o);
    FAIL() << "no error for an empty band";
  } catch (const geom::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lower gauge plane"), std::string::npos) << e.what();
  }
  pd::Model bare = m;
  bare.sample.reset();
  EXPECT_THROW(pd::extensometer_options(bare), geom::InputError);
}

// The measurement of a compression run is the same bit for bit on 1 and 2 threads (the
// sums run over the band points in point order), on a cylinder large enough (12.6k points)
// for the solver's loops to run in parallel; and the dynamic run strains the middle half.
TEST(Extensometer, SameForOneAndTwoThreadsInACompressionRun) {
  const pd::Model model = test::cylinder_sample(0.05, 0.1, 2.5e-3, test::cement(7.5e-3));
  ASSERT_GT(model.points.size(), 4096u);
  auto run = [&](int threads) {
    test::ScopedThreads t(threads);
    pd::SolverOptions opt;
    opt.damage = false;
    pd::Simulation sim(model, opt);
    pd::RigidPlatenOptions po = pd::rigid_platen_options(*model.sample);
    po.strain_rate = 20.0;
    po.ramp_time = 1e-5;
    auto platens = std::make_shared<pd::RigidPlatens>(sim, po);
    pd::UniaxialOptions uo;
    uo.max_steps = 120;
    uo.history_every = 10;
    pd::UniaxialTest test(sim, platens, uo);
    test.set_extensometer(std::make_shared<const pd::Extensometer>(sim, pd::extensometer_options(model)));
    std::vector<double> eps;
    test.run([&](const pd::Measurement& m) {
      eps.push_back(m.strain_extensometer);
      return true;
    });
    return eps;
  };
  const std::vector<double> one = run(1), two = run(2);
  ASSERT_EQ(one.size(), 12u);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t k = 0; k < one.size(); ++k) EXPECT_EQ(one[k], two[k]) << "row " << k;  // bit for bit
  EXPECT_GT(one.back(), 0.0);  // compressed between the gauge planes by the last row
}
