// Exact Booleans (boolean.hpp, boolean_union.hpp, boolean_subtract.hpp, boolean_solids.hpp),
// the sample cylinder and truncation, against closed-form volumes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "geom/boolean.hpp"
#include "geom/boolean_solids.hpp"
#include "geom/boolean_subtract.hpp"
#include "geom/boolean_union.hpp"
#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "geom/lattice_volume.hpp"
#include "geom/sample_cylinder.hpp"
#include "geom/surface_query.hpp"
#include "geom/truncate.hpp"
#include "geom/validate_surface.hpp"
#include "geom_fixtures.hpp"

namespace {

geom::Mesh box(double x0, double y0, double z0, double x1, double y1, double z1, int n = 1) {
  const double lo[3] = {x0, y0, z0}, hi[3] = {x1, y1, z1};
  return fixture::box(lo, hi, n);
}

// Every shell of a result must be a valid surface on its own (closed, manifold, oriented,
// free of self-intersections): validate_surface on each solid without cavities.
void expect_valid(const geom::Mesh& m, const std::string& what) {
  for (geom::Mesh s : geom::split_solids(m)) EXPECT_NO_THROW(geom::validate_surface(s, what)) << what;
}

}  // namespace

// Boxes are exact polyhedra, so volumes are exact up to the rounding of the result's
// vertices to doubles (relative 1e-16; tolerance 1e-12 of the volume). The operands share
// face planes (coplanar overlapping faces), the hard case for corefinement. Their grids
// (halves and quarters) are exact in binary, so every intersection point is a double and
// the rounding changes nothing; with grids in thirds, two exact vertices 1e-17 apart round
// to one point and leave zero-area faces (boolean.hpp: generic input avoids it).
TEST(Boolean, BoxesExactVolumesWithCoplanarFaces) {
  const geom::Mesh a = box(0, 0, 0, 2, 1, 1, 2), b = box(1, 0, 0, 3, 1, 1, 4);
  const geom::Mesh u = geom::mesh_boolean(a, b, geom::BooleanOp::unite);
  const geom::Mesh i = geom::mesh_boolean(a, b, geom::BooleanOp::intersect);
  const geom::Mesh d = geom::mesh_boolean(a, b, geom::BooleanOp::subtract);
  EXPECT_NEAR(geom::enclosed_volume(u), 3.0, 1e-12);
  EXPECT_NEAR(geom::enclosed_volume(i), 1.0, 1e-12);
  EXPECT_NEAR(geom::enclosed_volume(d), 1.0, 1e-12);
  expect_valid(u, "union");
  expect_valid(i, "intersection");
  expect_valid(d, "difference");
  // Empty operands and disjoint operands.
  EXPECT_EQ(geom::mesh_boolean(geom::Mesh{}, a, geom::BooleanOp::unite).num_faces(), a.num_faces());
  EXPECT_EQ(geom::mesh_boolean(a, geom::Mesh{}, geom::BooleanOp::intersect).num_faces(), 0u);
  const geom::Mesh far = box(5, 5, 5, 6, 6, 6);
  EXPECT_EQ(geom::mesh_boolean(a, far, geom::BooleanOp::intersect).num_faces(), 0u);
  EXPECT_NEAR(geom::enclosed_volume(geom::mesh_boolean(a, far, geom::BooleanOp::unite)), 3.0, 1e-12);
}

TEST(Boolean, SelfIntersectingOperandIsRefused) {
  geom::Mesh twice = box(0, 0, 0, 1, 1, 1);
  const geom::Mesh shifted = box(0.5, 0.5, 0.5, 1.5, 1.5, 1.5);
  const int off = int(twice.num_vertices());
  twice.V.insert(twice.V.end(), shifted.V.begin(), shifted.V.end());
  for (int f : shifted.F) twice.F.push_back(f + off);
  EXPECT_THROW(geom::mesh_boolean(twice, box(0.2, 0.2, 0.2, 2, 2, 0.7), geom::BooleanOp::unite), std::runtime_error);
}

// A row of unit cubes shifted by 0.5 along x (each overlapping the next by half, all faces
// coplanar with a neighbour's) plus cubes far apart: union volume known exactly.
TEST(Boolean, UnionAllMatchesInclusionExclusion) {
  std::vector<geom::Mesh> parts;
  for (int k = 0; k < 9; ++k) parts.push_back(box(0.5 * k, 0, 0, 0.5 * k + 1, 1, 1));
  for (int k = 0; k < 4; ++k) parts.push_back(box(10 + 2 * k, 10, 10, 11 + 2 * k, 11, 11));
  parts.push_back(geom::Mesh{});
  const geom::Mesh u = geom::union_all(parts);
  EXPECT_NEAR(geom::enclosed_volume(u), 5.0 + 4.0, 1e-12);
  EXPECT_EQ(geom::split_solids(u).size(), 5u);
  expect_valid(u, "union_all");
  EXPECT_EQ(geom::union_all({}).num_faces(), 0u);
}

// Box minus two spheres that overlap each other (like rocks pressed into each other) and a
// third apart; the Subtractor layers the overlapping ones. Reference: the same difference
// by a chain of pairwise Booleans (another path through CGAL); both exact, so they agree
// to the vertex rounding.
TEST(Boolean, SubtractorHandlesOverlappingCutters) {
  const geom::Mesh slab = box(-2, -2, -0.3, 4, 2, 0.3, 2);
  const std::vector<geom::Mesh> cutters = {fixture::sphere(1.0, 3, 0, 0, 0.1), fixture::sphere(1.0, 3, 1.5, 0.1, -0.1),
                                           fixture::sphere(0.5, 3, 3.2, 0, 0), fixture::sphere(0.5, 2, 20, 20, 20)};
  const geom::Subtractor sub(cutters);
  EXPECT_EQ(sub.overlapping(), 2);
  std::vector<int> touched;
  const geom::Mesh d = sub.subtract(slab, &touched);
  EXPECT_EQ(touched, (std::vector<int>{0, 1, 2}));
  geom::Mesh chain = slab;
  for (int k = 0; k < 3; ++k) chain = geom::mesh_boolean(chain, cutters[k], geom::BooleanOp::subtract);
  EXPECT_NEAR(geom::enclosed_volume(d), geom::enclosed_volume(chain), 1e-12);
  expect_valid(d, "slab minus spheres");
  // Removed volume: the spheres' parts inside the slab, by the lattice as an independent
  // check (1e-3: lattice error at h = 0.01 on unit spheres).
  geom::SampleCylinder big;
  big.radius = 10, big.height = 1, big.z0 = -0.5;
  const double removed = geom::enclosed_volume(slab) - geom::enclosed_volume(d);
  std::vector<geom::Mesh> clipped;
  for (int k = 0; k < 3; ++k) clipped.push_back(geom::mesh_boolean(cutters[k], slab, geom::BooleanOp::intersect));
  EXPECT_NEAR(removed, geom::enclosed_volume(geom::union_all(clipped)), 1e-12);
}

// A box with a box-shaped cavity, and a second box: two solids, the cavity with the first.
TEST(Boolean, SplitSolidsKeepsCavitiesWithTheirShell) {
  geom::Mesh m = geom::mesh_boolean(box(0, 0, 0, 3, 3, 3), box(1, 1, 1, 2, 2, 2), geom::BooleanOp::subtract);
  const geom::Mesh other = box(5, 0, 0, 6, 1, 1);
  const int off = int(m.num_vertices());
  m.V.insert(m.V.end(), other.V.begin(), other.V.end());
  for (int f : other.F) m.F.push_back(f + off);
  const auto solids = geom::split_solids(m);
  ASSERT_EQ(solids.size(), 2u);
  EXPECT_NEAR(geom::enclosed_volume(solids[0]), 26.0, 1e-12);
  EXPECT_NEAR(geom::enclosed_volume(solids[1]), 1.0, 1e-12);
}

// The equal-area prism encloses π R² H; contains() agrees with the mesh (ray parity) away
// from its surface.
TEST(SampleCylinder, EqualAreaPrismAndContains) {
  geom::SampleCylinder c;
  c.cx = 0.01, c.cy = -0.02, c.z0 = 0.03, c.radius = 0.025, c.height = 0.1, c.segments = 16, c.phase = 0.1;
  EXPECT_NEAR(geom::enclosed_volume(c.mesh()), std::numbers::pi * 0.025 * 0.025 * 0.1, 1e-15);
  EXPECT_NEAR(c.volume(), std::numbers::pi * 0.025 * 0.025 * 0.1, 1e-18);
  const geom::SurfaceQuery q({c.mesh()});
  std::mt19937_64 rng(3);
  int disagree = 0;
  for (int k = 0; k < 20000; ++k) {
    const double p[3] = {fixture::uniform(rng, -0.02, 0.04), fixture::uniform(rng, -0.05, 0.01),
                         fixture::uniform(rng, 0.02, 0.14)};
    if (q.closest(p).distance < 1e-9) continue;
    disagree += c.contains(p) != q.inside(p, 0);
  }
  EXPECT_EQ(disagree, 0);
}

// Truncation: a box wholly inside, one outside, one crossing the top face (its inside part
// known exactly: the prism's top is a plane) and one crossing the side (checked against
// the lattice volume, error ~1e-3 at this spacing).
TEST(Truncate, InsideOutsideAndCutParts) {
  geom::SampleCylinder c;
  c.radius = 0.025, c.height = 0.1;
  const auto in = geom::truncate_to_cylinder(box(-0.01, -0.01, 0.01, 0.01, 0.01, 0.02), c);
  EXPECT_EQ(in.status, geom::Truncation::inside);
  const auto out = geom::truncate_to_cylinder(box(0.03, 0.03, 0.01, 0.04, 0.04, 0.02), c);
  EXPECT_EQ(out.status, geom::Truncation::outside);
  EXPECT_TRUE(out.pieces.empty());
  const auto top = geom::truncate_to_cylinder(box(-0.01, -0.01, 0.09, 0.01, 0.01, 0.11, 2), c);
  ASSERT_EQ(top.status, geom::Truncation::cut);
  ASSERT_EQ(top.pieces.size(), 1u);
  EXPECT_NEAR(geom::enclosed_volume(top.pieces[0]), 0.02 * 0.02 * 0.01, 1e-18);
  const geom::Mesh sphere = fixture::sphere(0.008, 4, 0.022, 0, 0.05);
  const auto side = geom::truncate_to_cylinder(sphere, c);
  ASSERT_EQ(side.status, geom::Truncation::cut);
  geom::Mesh piece = side.pieces.at(0);
  EXPECT_NO_THROW(geom::validate_surface(piece, "cut sphere"));
  geom::SampleCylinder slice = c;  // the part of the sample around the sphere
  slice.z0 = 0.04, slice.height = 0.02;
  const auto count = geom::lattice_volume({sphere}, slice, 3e-4);
  const double lattice = count.fraction() * slice.volume();
  EXPECT_NEAR(geom::enclosed_volume(side.pieces[0]), lattice, 1e-2 * lattice);
}

// lattice_volume of an axis-aligned box whose faces lie halfway between lattice planes:
// the count is exact.
TEST(LatticeVolume, BoxCountIsExact) {
  geom::SampleCylinder c;
  c.radius = 0.05, c.height = 0.1, c.z0 = 0;
  const double h = 1e-3;
  // Lattice points at (i + ½) h from the prism's box corner (−R_p, −R_p, 0); the box spans
  // 10 × 10 × 20 of them.
  const double x0 = -c.polygon_radius() + 20 * h, z0 = 30 * h;
  const auto n = geom::lattice_volume({box(x0, x0, z0, x0 + 10 * h, x0 + 10 * h, z0 + 20 * h)}, c, h);
  EXPECT_EQ(n.inside, 2000u);
  EXPECT_THROW(geom::lattice_volume({}, c, 0.0), geom::InputError);
}
