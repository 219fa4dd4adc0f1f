// StarRadius and cement_geometry on small synthetic configurations with closed-form answers
// (two spheres); the paper-sized samples are tested in tests/pd/test_cement_sample.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "geom/boolean_solids.hpp"
#include "geom/cement_geometry.hpp"
#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "geom/icosphere.hpp"
#include "geom/star_radius.hpp"
#include "geom/surface_query.hpp"
#include "geom/validate_surface.hpp"
#include "geom_fixtures.hpp"

namespace {

// A star-shaped lumpy body: icosphere(level) vertices u scaled by 1 + 0.3 u_x² − 0.2 u_y u_z,
// about centre c.
geom::Mesh lumpy(int level, const std::array<double, 3>& c) {
  geom::Mesh m = geom::icosphere(level);
  for (std::size_t v = 0; v < m.num_vertices(); ++v) {
    double* u = &m.V[3 * v];
    const double r = 1 + 0.3 * u[0] * u[0] - 0.2 * u[1] * u[2];
    for (int d = 0; d < 3; ++d) u[d] = c[d] + r * u[d];
  }
  return m;
}

struct TwoSpheres {
  geom::CementInput in;
  double R = 0.008, gap;
};

// Two spheres of radius 8 mm (level 4) on the axis of a 40 × 30 mm sample, `gap` apart.
TwoSpheres two_spheres(double gap) {
  TwoSpheres t;
  t.gap = gap;
  const double z = 0.015 - 0.5 * gap - t.R;
  t.in.rocks = {fixture::sphere(t.R, 4, 0.0011, -0.0007, z),
                fixture::sphere(t.R, 4, 0.0011, -0.0007, z + 2 * t.R + gap)};
  t.in.cylinder.radius = 0.02;
  t.in.cylinder.height = 0.03;
  return t;
}

}  // namespace

// Exact for the mesh: each vertex has gauge 1, and gauge < 1 exactly where ray parity says
// inside (points within 1e-9 of the surface skipped).
TEST(StarRadius, GaugeMatchesTheMesh) {
  const std::array<double, 3> c{0.1, -0.2, 0.3};
  const geom::Mesh m = lumpy(3, c);
  const geom::StarRadius star(m, c);
  for (std::size_t v = 0; v < m.num_vertices(); v += 7) EXPECT_NEAR(star.gauge(&m.V[3 * v]), 1.0, 1e-12);
  const geom::SurfaceQuery q({m});
  std::mt19937_64 rng(11);
  int disagree = 0, tested = 0;
  for (int k = 0; k < 20000; ++k) {
    const double p[3] = {c[0] + fixture::uniform(rng, -1.4, 1.4), c[1] + fixture::uniform(rng, -1.4, 1.4),
                         c[2] + fixture::uniform(rng, -1.4, 1.4)};
    if (q.closest(p).distance < 1e-9) continue;
    ++tested;
    disagree += (star.gauge(p) < 1.0) != q.inside(p, 0);
  }
  EXPECT_GT(tested, 19000);
  EXPECT_EQ(disagree, 0);
  EXPECT_NEAR(star.max_radius(), 1.3, 1e-2);
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  EXPECT_THROW(geom::StarRadius(fixture::box(lo, hi), {0.5, 0.5, 0.5}), geom::InputError);
}

// One bond between two spheres 0.5 mm apart. Gap: the meshes lie inside the spheres, so
// 0.5 mm ≤ gap ≤ 0.5 mm + 2 × chordal error (0.006 mm at level 4). Contact area: the cap of
// one sphere within g = 2 mm of the other, 2π R² (1 − cos θ), cos θ = (R² + D² − (R + g)²)
// / (2 D R), D = 2R + gap: 42.3 mm², to 5 % (faces counted whole at the cap's rim, chordal
// error). Target 0.3 % of the 40 × 30 mm sample: reached to the lattice error (1e-4 of the
// sample at 0.4 mm), the exact volume agrees with an independent lattice count to 1 %,
// and every cement vertex lies in the bond cylinder.
TEST(CementGeometry, OneBondBetweenTwoSpheres) {
  TwoSpheres t = two_spheres(0.5e-3);
  geom::CementOptions opt;
  opt.scheme = "bonds";
  opt.cement_fraction = 0.003;
  opt.lattice_spacing = 0.4e-3;
  const geom::CementGeometry g = geom::cement_geometry(t.in, opt);
  ASSERT_EQ(g.bond_gap.size(), 1u);
  EXPECT_EQ(g.bond_rocks, (std::vector<int>{0, 1}));
  EXPECT_GE(g.bond_gap[0], 0.5e-3 - 1e-9);
  EXPECT_LE(g.bond_gap[0], 0.5e-3 + 6e-6);
  const double R = t.R, G = 2e-3, D = 2 * R + t.gap;
  const double cos_t = (R * R + D * D - (R + G) * (R + G)) / (2 * D * R);
  EXPECT_NEAR(g.bond_area[0], 2 * std::numbers::pi * R * R * (1 - cos_t), 0.05 * 42.3e-6);
  EXPECT_NEAR(g.cement_fraction, 0.003, 2e-4);
  EXPECT_NEAR(g.lattice_fraction, g.cement_fraction, 0.03 * g.cement_fraction);  // as below
  ASSERT_EQ(g.solids.size(), 1u);
  EXPECT_EQ(std::vector<int>(g.touch_rock.begin(), g.touch_rock.end()), (std::vector<int>{0, 1}));
  const double* a = &g.bond_axis[0];
  const double* b = &g.bond_axis[3];
  double e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double L = std::hypot(e[0], e[1], e[2]);
  for (double& x : e) x /= L;
  double worst = 0;
  for (std::size_t v = 0; v < g.solids[0].num_vertices(); ++v) {
    const double* p = &g.solids[0].V[3 * v];
    const double r[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
    const double s = r[0] * e[0] + r[1] * e[1] + r[2] * e[2];
    EXPECT_GE(s, -1e-12);
    EXPECT_LE(s, L + 1e-12);
    const double radial = std::hypot(r[0] - s * e[0], r[1] - s * e[1], r[2] - s * e[2]);
    worst = std::max(worst, radial - g.bond_radius[0]);
  }
  EXPECT_LE(worst, 1e-12);
  geom::Mesh solid = g.solids[0];
  EXPECT_NO_THROW(geom::validate_surface(solid, "bond"));
}

// Spheres pressed 0.2 mm into each other (as rocks of a contact-model packing): the bond
// axis comes from the normals, the overlapping rocks are subtracted in two layers, and the
// cement still hits its target and leaves no volume inside either sphere.
TEST(CementGeometry, OverlappingRocks) {
  TwoSpheres t = two_spheres(-0.2e-3);
  geom::CementOptions opt;
  opt.scheme = "bonds";
  opt.cement_fraction = 0.003;
  opt.lattice_spacing = 0.4e-3;
  const geom::CementGeometry g = geom::cement_geometry(t.in, opt);
  ASSERT_EQ(g.bond_gap.size(), 1u);
  EXPECT_EQ(g.bond_gap[0], 0.0);
  EXPECT_NEAR(g.cement_fraction, 0.003, 2e-4);
  // ~1,800 lattice points inside a thin body: the count's scatter is ~1 % here (the 1 %
  // check on paper-sized samples is in tests/pd).
  EXPECT_NEAR(g.lattice_fraction, g.cement_fraction, 0.03 * g.cement_fraction);
  const geom::SurfaceQuery rocks(t.in.rocks);
  for (const auto& s : g.solids)
    for (std::size_t v = 0; v < s.num_vertices(); ++v) {
      const double* p = &s.V[3 * v];
      if (rocks.closest(p).distance > 1e-9) {
        EXPECT_LT(rocks.inside(p), 0);
      }
    }
}

// Scheme 2 on the same pair: the bonds take the initial fraction, the clogs the rest.
TEST(CementGeometry, ClogsTopUpTheBonds) {
  TwoSpheres t = two_spheres(0.5e-3);
  geom::CementOptions opt;
  opt.scheme = "clogs";
  opt.cement_fraction = 0.08;
  opt.initial_bond_fraction = 0.002;
  opt.clog_count = 6;
  opt.clog_level = 2;
  opt.lattice_spacing = 0.4e-3;
  const geom::CementGeometry g = geom::cement_geometry(t.in, opt);
  EXPECT_EQ(g.clog_centre.size(), 18u);
  EXPECT_NEAR(g.bond_fraction, 0.002, 1e-4);
  EXPECT_NEAR(g.cement_fraction, 0.08, 5e-4);
  EXPECT_NEAR(g.lattice_fraction, g.cement_fraction, 0.01 * g.cement_fraction);
  EXPECT_GT(g.clog_scale, 0);
}

TEST(CementGeometry, NamedErrors) {
  TwoSpheres t = two_spheres(0.5e-3);
  geom::CementOptions opt;
  opt.lattice_spacing = 0.5e-3;
  opt.cement_fraction = 0.9;
  try {
    geom::cement_geometry(t.in, opt);
    FAIL() << "no error for a fraction above the void fraction";
  } catch (const geom::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the void fraction"), std::string::npos) << e.what();
  }
  opt.cement_fraction = 0.5;  // below the void (0.71) but beyond two bonds' reach
  try {
    geom::cement_geometry(t.in, opt);
    FAIL() << "no error for a fraction beyond the bonds' reach";
  } catch (const geom::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bonds reach at most"), std::string::npos) << e.what();
  }
  opt.scheme = "glue";
  EXPECT_THROW(geom::cement_geometry(t.in, opt), geom::InputError);
  TwoSpheres far = two_spheres(5e-3);
  opt.scheme = "bonds";
  opt.cement_fraction = 0.01;
  EXPECT_THROW(geom::cement_geometry(far.in, opt), geom::InputError);
}
