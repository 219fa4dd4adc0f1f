// bed_profile (rock fraction by radius and height) on solids whose fractions are known, and
// dense_interior on a profile shaped like a measured bed (docs/cement.md, "Cut window").
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <vector>

#include "geom/sample_cylinder.hpp"
#include "pd/bed_profile.hpp"

namespace {

geom::Mesh cylinder(double radius, double z0, double height) {
  geom::SampleCylinder c;
  c.radius = radius, c.z0 = z0, c.height = height;
  return c.mesh();
}

}  // namespace

// A slab of rock 10..30 mm high, wider than the grid, and a rod of radius 5 mm on the axis:
// slabs below 10 mm hold only the rod, those inside the slab are full. The faces lie on
// lattice planes' midpoints (h = 1 mm, cell centres at (k + ½) mm), so the slab's counts are
// exact; the rod's circle is resolved to ~h/R of its annulus (tolerance 0.05).
TEST(BedProfile, SlabAndRodFractions) {
  const std::vector<geom::Mesh> rocks{cylinder(0.04, 0.01, 0.02), cylinder(0.005, -0.001, 0.009)};
  pd::ProfileGrid g;
  g.radius = 0.02, g.bottom = 0, g.top = 0.04, g.dr = 0.005, g.dz = 0.01;
  const pd::BedProfile p = pd::bed_profile(rocks, g, 0.001);
  ASSERT_EQ(p.nr, 4);
  ASSERT_EQ(p.nz, 4);
  const auto h = p.by_height();
  EXPECT_NEAR(h[0], 0.8 / 16, 0.005);  // the rod: 1/16 of the disc's area, 8 of the slab's 10 mm
  EXPECT_DOUBLE_EQ(h[1], 1.0);
  EXPECT_DOUBLE_EQ(h[2], 1.0);
  EXPECT_DOUBLE_EQ(h[3], 0.0);
  // Inside the rod's radius only: the rod fills its annulus up to 8 mm.
  EXPECT_NEAR(p.by_height(1)[0], 0.8, 0.05);
  const auto r = p.by_radius(1, 3);
  for (double f : r) EXPECT_DOUBLE_EQ(f, 1.0);
  const auto r0 = p.by_radius(0, 1);
  EXPECT_NEAR(r0[0], 0.8, 0.05);
  EXPECT_NEAR(r0[1], 0.0, 0.05);
  EXPECT_DOUBLE_EQ(r0[3], 0.0);
  EXPECT_DOUBLE_EQ(p.fraction(-1, 1, 3), 1.0);
}

// The same counts on one and two threads (integer counts per lattice layer).
TEST(BedProfile, SameCountsAnyThreads) {
  const std::vector<geom::Mesh> rocks{cylinder(0.007, 0.003, 0.021)};
  pd::ProfileGrid g;
  g.cx = 0.001, g.radius = 0.01, g.bottom = 0, g.top = 0.03, g.dr = 0.003, g.dz = 0.004;
  const auto a = pd::bed_profile(rocks, g, 0.0007);
  const int t = omp_get_max_threads();
  omp_set_num_threads(2);
  const auto b = pd::bed_profile(rocks, g, 0.0007);
  omp_set_num_threads(t);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.inside, b.inside);
  EXPECT_GT(a.fraction(-1, 0, a.nz), 0.2);
}

// A profile shaped like the quickstart's bed over a sample's disc: a loose layer at the floor
// (0.30 for half a particle size), a plateau of 0.52 up to 150 mm, then the rough top falling
// linearly to 0 over 1.5 d̄. The interior must lie one d̄ above the floor and one below the
// surface (the half-plateau height, 150 + 0.75 d̄), and hold only plateau slabs.
TEST(DenseInterior, AwayFromTheFloorAndTheTop) {
  const double d = 0.017, dz = d / 20, z0 = 0.002;
  std::vector<double> phi;
  for (double z = 0.5 * dz; z < 0.2; z += dz) {
    double f = 0.52;
    if (z < 0.5 * d) f = 0.30;
    else if (z > 0.15) f = std::max(0.0, 0.52 * (1 - (z - 0.15) / (1.5 * d)));
    phi.push_back(f);
  }
  const pd::DenseInterior di = pd::dense_interior(phi, z0, dz, d);
  EXPECT_NEAR(di.plateau, 0.52, 1e-12);
  EXPECT_NEAR(di.surface, z0 + 0.15 + 0.75 * d, 2 * dz);  // the smoothing is symmetric: no shift
  EXPECT_DOUBLE_EQ(di.bottom, z0 + d);
  EXPECT_DOUBLE_EQ(di.top, di.surface - d);
  for (std::size_t k = 0; k < phi.size(); ++k) {
    const double zc = z0 + (k + 0.5) * dz;
    if (zc >= di.bottom && zc <= di.top) {
      EXPECT_DOUBLE_EQ(phi[k], 0.52) << "slab at " << zc << " m";
    }
  }
  // The same bed held 60 mm off the floor (pack --body-force isotropic): its lower edge is
  // where the smoothed profile (the empty slabs below now in its window) reaches half the
  // plateau, within its loose 0.30 layer; the interior starts one d̄ above that edge.
  std::vector<double> held(static_cast<std::size_t>(0.06 / dz), 0.0);
  const double start = z0 + held.size() * dz;
  held.insert(held.end(), phi.begin(), phi.end());
  const pd::DenseInterior dh = pd::dense_interior(held, z0, dz, d);
  EXPECT_GE(dh.base, start - dz);
  EXPECT_LE(dh.base, start + 0.25 * d);
  EXPECT_NEAR(dh.bottom, dh.base + d, 1e-9);
  EXPECT_NEAR(dh.surface, di.surface + start - z0, 2 * dz);
  EXPECT_NEAR(dh.plateau, 0.52, 1e-12);
  // A bed too short for an interior says so (top below bottom).
  const std::vector<double> thin(static_cast<std::size_t>(1.5 * d / dz), 0.5);
  const pd::DenseInterior t = pd::dense_interior(thin, 0, dz, d);
  EXPECT_LT(t.top, t.bottom);
}
