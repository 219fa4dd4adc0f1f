#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <omp.h>

#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "geom/read_surface.hpp"
#include "geom/surface_query.hpp"
#include "geom/tetrahedralise.hpp"
#include "geom/validate_surface.hpp"
#include "geom_fixtures.hpp"
#include "test_support.hpp"

namespace {

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

// The invariants every tet sample must satisfy (DESIGN.md §1):
// Σ volume = enclosed volume (after the correction: only rounding of N additions, 1e-9),
// every point strictly inside the input surface, radii > 0, volumes > 0, surface normals unit
// and outward, interior normals zero, both kinds present.
void check_tet_sample(const geom::Mesh& m, const geom::PointSample& s, const geom::TetOptions& opt,
                  const std::string& what) {
  const double V = geom::enclosed_volume(m);
  ASSERT_GT(s.size(), 0u) << what;
  EXPECT_NEAR(sum(s.volume), V, 1e-9 * V) << what;
  EXPECT_NEAR(s.volume_correction, 1.0 / (1.0 + s.uncorrected_volume_error), 1e-12) << what;
  geom::SurfaceQuery q({m});
  std::size_t outside = 0, surface = 0, inward = 0, bad_normal = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double* x = &s.x[3 * i];
    const double* n = &s.normal[3 * i];
    if (!q.inside(x, 0)) ++outside;
    EXPECT_GT(s.radius[i], 0.0) << what;
    EXPECT_GT(s.volume[i], 0.0) << what;
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (s.surface[i]) {
      ++surface;
      if (std::abs(len - 1.0) > 1e-12) ++bad_normal;
      // Outward: leaving p along n by twice (its depth + the chordal bound) exits the body.
      // (A plain n·(face normal) > 0 fails at sharp edges, where the closest input face
      // can be the one round the corner.)
      const geom::SurfaceQuery::Closest c = q.closest(x);
      const double step = 2.0 * (c.distance + opt.facet_distance_ratio * opt.spacing);
      const double y[3] = {x[0] + step * n[0], x[1] + step * n[1], x[2] + step * n[2]};
      if (q.inside(y, 0)) ++inward;
    } else if (len != 0.0) {
      ++bad_normal;
    }
  }
  EXPECT_EQ(outside, 0u) << what;
  EXPECT_EQ(bad_normal, 0u) << what;
  EXPECT_EQ(inward, 0u) << what << ": surface normals pointing into the body";
  EXPECT_GT(surface, 0u) << what;
  EXPECT_LT(surface, s.size()) << what;
}

geom::TetOptions tet_with_spacing(double h) {
  geom::TetOptions o;
  o.spacing = h;
  return o;
}

}  // namespace

// Closed shapes, spacing ≈ size/8. The box keeps its planar faces and protected edges, so
// its tets fill it to rounding (bound 1e-9). Sphere and torus lose the caps between the
// re-meshed facets (chords) and the input polyhedron: each boundary facet lies within about
// facet_distance of the input surface, so |error| ≤ facet_distance × area / volume
// (3.8 % for the sphere at h = R/4, 3 % for the torus); measured −1.8 % and −0.84 %.
TEST(TetPoints, ClosedShapesConserveVolume) {
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 2, 3};
  struct Case {
    std::string name;
    geom::Mesh mesh;
    double h;
    bool planar;
  };
  std::vector<Case> cases = {{"sphere", fixture::sphere(1.0, 3), 0.25, false},
                             {"box", fixture::box(lo, hi, 1), 0.3, true},
                             {"torus", fixture::torus(1.0, 0.4, 48, 24), 0.12, false}};
  for (auto& c : cases) {
    const geom::SurfaceReport rep = geom::validate_surface(c.mesh, c.name);
    const geom::TetOptions opt = tet_with_spacing(c.h);
    const geom::PointSample s = geom::tet_points(c.mesh, opt);
    RecordProperty(c.name + "_uncorrected_error", std::to_string(s.uncorrected_volume_error));
    const double bound =
        c.planar ? 1e-9 : opt.facet_distance_ratio * opt.spacing * rep.area / rep.volume;
    EXPECT_LT(std::abs(s.uncorrected_volume_error), bound) << c.name;
    check_tet_sample(c.mesh, s, opt, c.name);
  }
}

// Three real particles (mm → m) at 1.5 mm. The chordal bound facet_distance × area / volume
// is ~3 % here; measured over all 24 NIST particles at this spacing: −0.25 … −0.65 % (the
// facets are chords of the input surface, so the tets always miss volume). Bound 1 %.
TEST(TetPoints, NistParticlesConserveVolume) {
  if (test::nist_dir().empty()) GTEST_SKIP() << "NIST data absent";
  for (const std::string id : {"00002", "00039", "00076"}) {
    geom::Mesh m = geom::read_surface(test::nist_stl(id), 1e-3);
    geom::validate_surface(m, id);
    const geom::TetOptions opt = tet_with_spacing(1.5e-3);
    const geom::PointSample s = geom::tet_points(m, opt);
    EXPECT_LT(std::abs(s.uncorrected_volume_error), 0.01) << id;
    EXPECT_LT(s.uncorrected_volume_error, 0.0) << id << ": chords cut volume off";
    check_tet_sample(m, s, opt, id);
  }
}

// Same input → identical points, in one thread after another and in two OpenMP threads at
// once (CGAL's default random is thread-local and re-seeded per call).
TEST(TetPoints, DeterministicAndThreadSafe) {
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 2};
  std::vector<geom::Mesh> meshes = {fixture::sphere(1.0, 3), fixture::torus(1.0, 0.4, 32, 16),
                                    fixture::box(lo, hi, 2), fixture::sphere(0.5, 2, 1, 2, 3)};
  for (auto& m : meshes) geom::validate_surface(m, "m");
  const geom::TetOptions opt = tet_with_spacing(0.2);
  std::vector<geom::PointSample> serial(meshes.size()), again(meshes.size()), parallel(meshes.size());
  for (std::size_t i = 0; i < meshes.size(); ++i) serial[i] = geom::tet_points(meshes[i], opt);
  for (std::size_t i = 0; i < meshes.size(); ++i) again[i] = geom::tet_points(meshes[i], opt);
#pragma omp parallel for num_threads(2) schedule(dynamic)
  for (std::size_t i = 0; i < meshes.size(); ++i) parallel[i] = geom::tet_points(meshes[i], opt);
  for (std::size_t i = 0; i < meshes.size(); ++i)
    for (const auto* other : {&again[i], &parallel[i]}) {
      EXPECT_EQ(serial[i].x, other->x) << i;
      EXPECT_EQ(serial[i].volume, other->volume) << i;
      EXPECT_EQ(serial[i].radius, other->radius) << i;
      EXPECT_EQ(serial[i].surface, other->surface) << i;
      EXPECT_EQ(serial[i].normal, other->normal) << i;
    }
}

TEST(TetPoints, RefusesBadInput) {
  geom::Mesh s = fixture::sphere(1.0, 2);
  EXPECT_THROW(geom::tet_points(s, tet_with_spacing(0.0)), geom::InputError);
  EXPECT_THROW(geom::tet_points(s, tet_with_spacing(-1.0)), geom::InputError);
  EXPECT_THROW(geom::tet_points(fixture::flipped(s), tet_with_spacing(0.3)), geom::InputError);
}
