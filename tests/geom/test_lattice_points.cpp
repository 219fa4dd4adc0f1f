#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <omp.h>

#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "geom/lattice_points.hpp"
#include "geom/read_surface.hpp"
#include "geom/surface_query.hpp"
#include "geom/validate_surface.hpp"
#include "geom_fixtures.hpp"
#include "test_support.hpp"

namespace {

geom::LatticeOptions lattice_with_spacing(double h) {
  geom::LatticeOptions o;
  o.spacing = h;
  return o;
}

// Lattice invariants: volume h³ and radius h/2 per point, all points inside, surface points
// exactly those within h of the surface with an outward unit normal (n points from p to its
// closest surface point c: outward of the closest face, and out of the body through c when
// c lies inside that face), interior points with zero normal.
void check_lattice_sample(const geom::Mesh& m, const geom::PointSample& s, double h, const std::string& what) {
  geom::SurfaceQuery q({m});
  std::size_t outside = 0, wrong_flag = 0, bad_normal = 0, surface = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double* x = &s.x[3 * i];
    const double* n = &s.normal[3 * i];
    EXPECT_EQ(s.volume[i], h * h * h);
    EXPECT_EQ(s.radius[i], 0.5 * h);
    if (!q.inside(x, 0)) ++outside;
    const geom::SurfaceQuery::Closest c = q.closest(x);
    if ((c.distance < h) != bool(s.surface[i])) ++wrong_flag;
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (s.surface[i]) {
      ++surface;
      const double step = c.distance + 1e-3 * h;  // just past the closest surface point
      const double y[3] = {x[0] + step * n[0], x[1] + step * n[1], x[2] + step * n[2]};
      const double along = n[0] * c.normal[0] + n[1] * c.normal[1] + n[2] * c.normal[2];
      if (std::abs(len - 1) > 1e-12 || !(along > 0)) ++bad_normal;
      // Closest point inside a face: n is that face's normal and leads straight out. (At an
      // edge or vertex of a polyhedral saddle the exterior can be a thin wedge beside n.)
      if (along > 1 - 1e-9 && q.inside(y, 0)) ++bad_normal;
    } else if (len != 0) {
      ++bad_normal;
    }
  }
  EXPECT_EQ(outside, 0u) << what;
  EXPECT_EQ(wrong_flag, 0u) << what;
  EXPECT_EQ(bad_normal, 0u) << what;
  EXPECT_GT(surface, 0u) << what;
}

}  // namespace

// h = size/20: the staircase error is a surface-sampling error of random sign, O(h/size)
// per cut cell but averaging out; 2 % is the bound.
TEST(LatticePoints, VolumeWithinTwoPercent) {
  struct Case {
    std::string name;
    geom::Mesh mesh;
    double h;
  };
  std::vector<Case> cases = {{"sphere", fixture::sphere(1.0, 4), 0.1},
                             {"torus", fixture::torus(1.0, 0.4, 64, 32), 2.8 / 20}};
  if (!test::nist_dir().empty())
    for (const std::string id : {"00002", "00039", "00076"}) {
      geom::Mesh m = geom::read_surface(test::nist_stl(id), 1e-3);
      double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
      for (std::size_t i = 0; i < m.V.size(); ++i)
        lo[i % 3] = std::min(lo[i % 3], m.V[i]), hi[i % 3] = std::max(hi[i % 3], m.V[i]);
      const double size = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
      cases.push_back({id, m, size / 20});
    }
  for (auto& c : cases) {
    geom::validate_surface(c.mesh, c.name);
    const geom::PointSample s = geom::lattice_points(c.mesh, lattice_with_spacing(c.h));
    const double V = geom::enclosed_volume(c.mesh);
    EXPECT_EQ(s.volume_correction, 1.0);
    EXPECT_NEAR(s.uncorrected_volume_error, (double(s.size()) * c.h * c.h * c.h - V) / V, 1e-12);
    EXPECT_LT(std::abs(s.uncorrected_volume_error), 0.02) << c.name;
    check_lattice_sample(c.mesh, s, c.h, c.name);
  }
}

// A box on the grid of multiples of h is filled exactly: N = (1/h)(0.5/h)(2/h) cube centres.
TEST(LatticePoints, GridAlignedBoxIsExact) {
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 0.5, 2};
  geom::Mesh b = fixture::box(lo, hi, 3);
  const geom::PointSample s = geom::lattice_points(b, lattice_with_spacing(0.1));
  EXPECT_EQ(s.size(), 10u * 5u * 20u);
  EXPECT_NEAR(s.uncorrected_volume_error, 0.0, 1e-12);
  // First point: the cube centre nearest the origin, (h/2, h/2, h/2).
  EXPECT_DOUBLE_EQ(s.x[0], 0.05);
  EXPECT_DOUBLE_EQ(s.x[1], 0.05);
  EXPECT_DOUBLE_EQ(s.x[2], 0.05);
  check_lattice_sample(b, s, 0.1, "box");
  // Shifting the origin by h/2 puts points on the box faces' planes ±h/2 away: 9·4·19 inside
  // is impossible to miss and 11·6·21 impossible to reach; the faces split the difference.
  geom::LatticeOptions o = lattice_with_spacing(0.1);
  o.origin = {0.05, 0.05, 0.05};
  const geom::PointSample t = geom::lattice_points(b, o);
  EXPECT_GE(t.size(), 9u * 4u * 19u);
  EXPECT_LE(t.size(), 11u * 6u * 21u);
}

TEST(LatticePoints, SameResultForOneAndTwoThreads) {
  geom::Mesh m = fixture::torus(1.0, 0.4, 48, 24);
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const geom::PointSample a = geom::lattice_points(m, lattice_with_spacing(0.05));
  omp_set_num_threads(2);
  const geom::PointSample b = geom::lattice_points(m, lattice_with_spacing(0.05));
  omp_set_num_threads(before);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.surface, b.surface);
  EXPECT_EQ(a.normal, b.normal);
}

TEST(LatticePoints, RefusesBadInput) {
  geom::Mesh s = fixture::sphere(1.0, 2);
  EXPECT_THROW(geom::lattice_points(s, lattice_with_spacing(0.0)), geom::InputError);
  EXPECT_THROW(geom::lattice_points(fixture::flipped(s), lattice_with_spacing(0.1)), geom::InputError);
  EXPECT_THROW(geom::lattice_points(s, lattice_with_spacing(1e-5)), geom::InputError);  // 2^33 candidates
  EXPECT_THROW(geom::lattice_points(s, lattice_with_spacing(5.0)), geom::InputError);   // none inside
}
