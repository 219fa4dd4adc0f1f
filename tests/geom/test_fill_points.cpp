// The filled sample (cement_geometry with fill_voids, fill_points; docs/cement.md "Filled
// voids") on a small cylinder of spheres: one whole, two pressed 0.2 mm into each other (as
// rocks of a contact packing), two cut by the cylinder's side and bottom. The paper-sized
// sample is tested in tests/pd/test_cement_sample.cpp.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <set>
#include <tuple>

#include "geom/cement_geometry.hpp"
#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "geom/fill_points.hpp"
#include "geom/surface_query.hpp"
#include "geom/truncate.hpp"
#include "geom_fixtures.hpp"

namespace {

struct Filled {
  geom::CementInput in;
  double rock_volume = 0;  // Σ enclosed volumes of the rocks (pieces) [m³]
};

// D 40 × H 30 mm, turned by a phase; the rocks are level-3 spheres (1,280 faces).
Filled filled_cylinder() {
  Filled f;
  geom::SampleCylinder& cyl = f.in.cylinder;
  cyl.radius = 0.02, cyl.height = 0.03, cyl.phase = 0.013;
  const geom::Mesh spheres[] = {
      fixture::sphere(0.006, 3, 0.0011, 0.0003, 0.0120),   // overlaps the next by 0.2 mm
      fixture::sphere(0.006, 3, 0.0011, 0.0003, 0.0238),
      fixture::sphere(0.005, 3, -0.0102, 0.0085, 0.0150),  // whole
      fixture::sphere(0.007, 3, -0.0163, -0.0021, 0.0100), // cut by the side
      fixture::sphere(0.005, 3, 0.0104, -0.0083, 0.0021),  // cut by the bottom
  };
  for (const auto& s : spheres) {
    const geom::TruncateResult r = geom::truncate_to_cylinder(s, cyl);
    for (const auto& p : r.pieces) {
      f.in.rocks.push_back(p);
      f.rock_volume += geom::enclosed_volume(p);
    }
  }
  return f;
}

geom::LatticeOptions grid(const geom::SampleCylinder& cyl, double h) {
  geom::LatticeOptions o;
  o.spacing = h;
  o.origin = {cyl.cx, cyl.cy, cyl.z0};
  return o;
}

}  // namespace

// The fill's geometry: one solid, cement + rock = the cylinder (exact volumes, to rounding),
// the independent lattice count within 1 % (the other schemes' tolerance, docs/cement.md),
// every rock met. Its surface (prism + rock surfaces turned inward) encloses that volume.
TEST(CementGeometry, FillVoidsIsTheCylinderLessTheRocks) {
  const Filled f = filled_cylinder();
  ASSERT_EQ(f.in.rocks.size(), 5u);
  const double V = f.in.cylinder.volume();
  geom::CementOptions opt;
  opt.fill_voids = true;
  opt.cement_fraction = 0.9;  // the name of this sample's point (it holds 10 % rock)
  opt.lattice_spacing = 0.4e-3;
  const geom::CementGeometry g = geom::cement_geometry(f.in, opt);
  ASSERT_EQ(g.solids.size(), 1u);
  EXPECT_NEAR(g.volume[0] + f.rock_volume, V, 1e-12 * V);
  EXPECT_NEAR(g.cement_fraction, 1 - f.rock_volume / V, 1e-12);
  EXPECT_NEAR(geom::enclosed_volume(g.solids[0]), g.volume[0], 1e-9 * g.volume[0]);
  EXPECT_NEAR(g.lattice_fraction, g.cement_fraction, 0.01 * g.cement_fraction);
  EXPECT_EQ(g.target_fraction, 0.9);
  EXPECT_TRUE(g.bond_gap.empty());
  EXPECT_EQ(g.touch_rock, (std::vector<int>{0, 1, 2, 3, 4}));

  // The target names the paper's point; one more than 0.1 from the fill is refused, and so
  // is the fill with another scheme.
  opt.cement_fraction = 0.5;
  try {
    geom::cement_geometry(f.in, opt);
    ADD_FAILURE() << "no error for a target 0.5 on a fill of " << g.cement_fraction;
  } catch (const geom::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--fill-voids fills every void"), std::string::npos) << e.what();
  }
  opt.cement_fraction = 0.9;
  opt.scheme = "clogs";
  EXPECT_THROW(geom::cement_geometry(f.in, opt), geom::InputError);
}

// fill_points at h = 1 mm: points in the prism and in no rock; Σ h³ within 2 % of the exact
// void (the staircase of a lattice at D/h = 40, as lattice_points' bodies); no void left: a
// finer lattice's point in the void lies in the cell of a cement point or within half a
// cell diagonal of a rock or the prism (where that cell's centre falls in a rock or outside);
// surface flags and normals by lattice_points' rule; the same points at 1 and 2 threads.
TEST(FillPoints, EveryVoidAndNothingElse) {
  const Filled f = filled_cylinder();
  const geom::SampleCylinder& cyl = f.in.cylinder;
  const double h = 1e-3;
  const geom::PointSample s = geom::fill_points(f.in.rocks, cyl, grid(cyl, h));
  const double V = cyl.volume() - f.rock_volume;
  EXPECT_NEAR(double(s.size()) * h * h * h, V, 0.02 * V);
  EXPECT_NEAR(s.uncorrected_volume_error, (double(s.size()) * h * h * h - V) / V, 1e-12);
  EXPECT_EQ(s.volume_correction, 1.0);
  ::testing::Test::RecordProperty("volume_error", std::to_string(s.uncorrected_volume_error));

  std::vector<geom::Mesh> bounds = f.in.rocks;
  bounds.push_back(cyl.mesh());
  const geom::SurfaceQuery rocks(f.in.rocks), all(bounds);
  std::set<std::tuple<long, long, long>> cells;
  auto cell = [&](const double* p) {
    return std::make_tuple(std::lround(std::floor((p[0] - cyl.cx) / h)), std::lround(std::floor((p[1] - cyl.cy) / h)),
                           std::lround(std::floor((p[2] - cyl.z0) / h)));
  };
  std::size_t in_rock = 0, outside = 0, wrong_flag = 0, bad_normal = 0, surface = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double* p = &s.x[3 * i];
    const double* n = &s.normal[3 * i];
    EXPECT_EQ(s.volume[i], h * h * h);
    EXPECT_EQ(s.radius[i], 0.5 * h);
    in_rock += rocks.inside(p) >= 0;
    outside += !cyl.contains(p);
    cells.insert(cell(p));
    const geom::SurfaceQuery::Closest c = all.closest(p);
    if ((c.distance < h) != bool(s.surface[i])) ++wrong_flag;
    if (s.surface[i]) {
      ++surface;
      // Outward of the cement: towards the closest point on a rock or the prism.
      double along = 0, len = 0;
      for (int k = 0; k < 3; ++k) along += n[k] * (c.point[k] - p[k]) / c.distance, len += n[k] * n[k];
      if (std::abs(len - 1) > 1e-12 || along < 1 - 1e-9) ++bad_normal;
    } else if (n[0] != 0 || n[1] != 0 || n[2] != 0) {
      ++bad_normal;
    }
  }
  EXPECT_EQ(in_rock, 0u);
  EXPECT_EQ(outside, 0u);
  EXPECT_EQ(wrong_flag, 0u);
  EXPECT_EQ(bad_normal, 0u);
  EXPECT_GT(surface, 0u);

  // No void left. Probe lattice 0.45 h, offset: none of its points on the grid's planes.
  const double t = 0.45 * h, reach = 0.5 * std::sqrt(3.0) * h;
  const double R = cyl.polygon_radius();
  std::size_t probes = 0, in_cell = 0, near_interface = 0, void_left = 0;
  for (double z = cyl.z0 + 0.13 * t; z < cyl.z0 + cyl.height; z += t)
    for (double y = cyl.cy - R + 0.61 * t; y < cyl.cy + R; y += t)
      for (double x = cyl.cx - R + 0.37 * t; x < cyl.cx + R; x += t) {
        const double p[3] = {x, y, z};
        if (!cyl.contains(p) || rocks.inside(p) >= 0) continue;
        ++probes;
        if (cells.count(cell(p))) ++in_cell;
        else if (all.closest(p, reach).body >= 0) ++near_interface;
        else ++void_left;
      }
  EXPECT_GT(probes, 100000u);
  EXPECT_EQ(void_left, 0u);
  EXPECT_GT(in_cell, 0.9 * double(probes));
  ::testing::Test::RecordProperty("probes_near_an_interface", std::to_string(near_interface));

  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const geom::PointSample one = geom::fill_points(f.in.rocks, cyl, grid(cyl, h));
  omp_set_num_threads(2);
  const geom::PointSample two = geom::fill_points(f.in.rocks, cyl, grid(cyl, h));
  omp_set_num_threads(threads);
  EXPECT_EQ(one.x, two.x);
  EXPECT_EQ(one.normal, two.normal);
  EXPECT_EQ(one.x, s.x);
}
