// cement_sample on a paper-sized test packing (tests/pd/sample/test_cement_packing.hpp: 70 rockgen
// rocks of 14–20 mm deposited in a 50 mm mould; honest about what it is there). One sample
// per scheme at one of the paper's fractions (the fast path); the largest fraction of each
// scheme's list in CementValidation, every fraction in CementReference (on demand).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <set>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "geom/cement_geometry.hpp"
#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "geom/lattice_volume.hpp"
#include "geom/surface_query.hpp"
#include "geom/truncate.hpp"
#include "pd/bed_profile.hpp"
#include "pd/cement_sample.hpp"
#include "pd/solid_bond_filter.hpp"
#include "test_cement_packing.hpp"
#include "test_support.hpp"

namespace {

constexpr double kSpacing = 0.005;  // coarse points: the geometry is what is tested here

// The packing, made once per build tree and then read back (≈ 30 s to make).
const pd::Model& packing() {
  static const pd::Model m = [] {
    cement_test::PackingOptions o;
    o.spacing = kSpacing;
    return cement_test::test_packing(o, std::filesystem::path(PDCGM_BINARY_DIR) / "tests" / "cement_packing");
  }();
  return m;
}

pd::CementSampleOptions options(const std::string& scheme, double fraction) {
  pd::CementSampleOptions o;
  o.scheme = scheme;
  o.cement.cement_fraction = fraction;
  o.spacing = kSpacing;
  o.seed = 3;
  return o;
}

struct Checked {
  double min_cross_distance = 0;  // closest rock and cement points / spacing
};

// The signed distances of a cement body's vertices from scheme 3's band plane: {lowest, highest}.
std::pair<double, double> band_extent(const geom::Mesh& solid, const geom::CementGeometry& g) {
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t v = 0; v < solid.num_vertices(); ++v) {
    double d = 0;
    for (int k = 0; k < 3; ++k) d += (solid.V[3 * v + k] - g.band_point[k]) * g.band_normal[k];
    lo = std::min(lo, d), hi = std::max(hi, d);
  }
  return {lo, hi};
}

// What every scheme must give (see the checks' comments for the tolerances).
Checked check_sample(const pd::Model& m, const pd::CementSummary& s, const pd::CementSampleOptions& o) {
  Checked c;
  EXPECT_EQ(m.info.stage, pd::Stage::sample);
  EXPECT_NO_THROW(m.check("sample"));
  const pd::SampleInfo& si = *m.sample;
  EXPECT_EQ(si.scheme, o.scheme);
  // Target within ±0.5 % absolute (the tolerance; the void lattice gets it to ~0.05 %).
  EXPECT_NEAR(si.cement_fraction, o.cement.cement_fraction, 0.005);
  EXPECT_DOUBLE_EQ(si.target_cement_fraction, o.cement.cement_fraction);
  // The fixture's rock fraction (0.45 in the central region) inside the paper's 0.50 ± 0.05.
  EXPECT_NEAR(si.rock_fraction, 0.50, 0.05);
  EXPECT_NEAR(si.void_fraction, 1 - si.rock_fraction - si.cement_fraction, 1e-12);
  EXPECT_DOUBLE_EQ(si.diameter, o.diameter);
  EXPECT_DOUBLE_EQ(si.height, o.height);
  EXPECT_EQ(si.axis, (std::array<double, 3>{0, 0, 1}));
  // Exact (CGAL) and Embree-lattice volumes agree within 1 % (the lattice's scatter at
  // 0.5 mm is ~0.1 % of these cement volumes).
  EXPECT_NEAR(s.geometry.lattice_fraction, s.geometry.cement_fraction, 0.01 * s.geometry.cement_fraction);
  EXPECT_EQ(s.cement_points_in_rock, 0u);
  // Bodies: rocks, cement, two platens; point volumes sum to each body's enclosed volume.
  std::vector<int> rocks, cement, platens;
  for (std::size_t b = 0; b < m.bodies.size(); ++b)
    (m.bodies.kind[b] == 0 ? rocks : m.bodies.kind[b] == 1 ? cement : platens).push_back(int(b));
  EXPECT_EQ(platens.size(), 2u);
  EXPECT_EQ(int(cement.size()), s.cement_bodies);
  std::vector<double> vol(m.bodies.size(), 0.0);
  for (std::size_t i = 0; i < m.points.size(); ++i) vol[m.points.body[i]] += m.points.volume[i];
  double cement_volume = 0;
  for (int b : cement) {
    const double v = geom::enclosed_volume(m.bodies.surface[b]);
    EXPECT_NEAR(vol[b], v, 1e-9 * v);
    cement_volume += v;
  }
  EXPECT_NEAR(cement_volume / (std::numbers::pi * 0.25 * o.diameter * o.diameter * o.height), si.cement_fraction, 1e-12);
  // No cement point inside a rock (independent of the summary's count).
  std::vector<geom::Mesh> rock_surfaces;
  for (int b : rocks) rock_surfaces.push_back(m.bodies.surface[b]);
  const geom::SurfaceQuery rq(rock_surfaces);
  std::size_t inside = 0;
  for (std::size_t i = 0; i < m.points.size(); ++i)
    if (m.bodies.kind[m.points.body[i]] == 1) inside += rq.inside(&m.points.x[3 * i]) >= 0;
  EXPECT_EQ(inside, 0u);
  // Bondable pairs: (rock, cement) bodies; every cement body meets some rock.
  std::vector<int> touched(m.bodies.size(), 0);
  for (std::size_t k = 0; k < si.bondable_pairs.size(); k += 2) {
    EXPECT_EQ(m.bodies.kind[si.bondable_pairs[k]], 0);
    EXPECT_EQ(m.bodies.kind[si.bondable_pairs[k + 1]], 1);
    touched[si.bondable_pairs[k + 1]] = 1;
  }
  int floating = 0;
  for (int b : cement) floating += !touched[b];
  ::testing::Test::RecordProperty("cement_bodies_touching_no_rock", floating);
  // Closest rock and cement points relative to the spacing.
  double best = INFINITY;
  {
    std::vector<double> rx;
    for (std::size_t i = 0; i < m.points.size(); ++i)
      if (m.bodies.kind[m.points.body[i]] == 0) rx.insert(rx.end(), &m.points.x[3 * i], &m.points.x[3 * i] + 3);
    const double cell = kSpacing;
    std::unordered_multimap<long long, std::size_t> grid;
    auto key = [&](const double* p) {
      const long long i = std::llround(std::floor(p[0] / cell)), j = std::llround(std::floor(p[1] / cell)),
                      k = std::llround(std::floor(p[2] / cell));
      return (i * 73856093LL) ^ (j * 19349663LL) ^ (k * 83492791LL);
    };
    for (std::size_t i = 0; i < rx.size() / 3; ++i) grid.emplace(key(&rx[3 * i]), i);
    for (std::size_t i = 0; i < m.points.size(); ++i) {
      if (m.bodies.kind[m.points.body[i]] != 1) continue;
      const double* p = &m.points.x[3 * i];
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b)
          for (int d = -1; d <= 1; ++d) {
            const double q[3] = {p[0] + a * cell, p[1] + b * cell, p[2] + d * cell};
            auto range = grid.equal_range(key(q));
            for (auto it = range.first; it != range.second; ++it) {
              const double* r = &rx[3 * it->second];
              best = std::min(best, std::hypot(p[0] - r[0], p[1] - r[1], p[2] - r[2]));
            }
          }
    }
  }
  c.min_cross_distance = best / kSpacing;
  ::testing::Test::RecordProperty("min_rock_cement_point_distance_over_spacing", std::to_string(c.min_cross_distance));
  return c;
}

}  // namespace

// What the fixture is (see its header): 70 bodies, a packing, denser than random loose.
TEST(CementPacking, FixtureIsPaperSized) {
  const pd::Model& m = packing();
  EXPECT_EQ(m.info.stage, pd::Stage::packing);
  EXPECT_EQ(m.bodies.size(), 70u);
  ASSERT_TRUE(m.packing);
  EXPECT_DOUBLE_EQ(m.packing->mould_diameter, 0.05);
  double zmax = 0;
  for (const auto& s : m.bodies.surface)
    for (std::size_t v = 0; v < s.num_vertices(); ++v) zmax = std::max(zmax, s.V[3 * v + 2]);
  geom::SampleCylinder mid;
  mid.radius = 0.025, mid.z0 = 0.25 * zmax, mid.height = 0.5 * zmax;
  const double phi = geom::lattice_volume(m.bodies.surface, mid, 1e-3).fraction();
  ::testing::Test::RecordProperty("central_rock_fraction", std::to_string(phi));
  EXPECT_NEAR(phi, 0.46, 0.03);
}

// The cut window lies in the bed's dense interior over the sample's disc: one mean rock size
// above the bed's lower edge and one below its top (docs/cement.md, "Cut window"). And that
// interior is denser than the ends: the fixture's bed, cut at the floor or at its top, holds
// less rock over H than the window cement chose (the loose layers the old rule, uniform up
// to V/(A φ), let into the sample).
TEST(CementSample, CutWindowInsideTheDenseInterior) {
  const auto o = options("bonds", 0.05);
  pd::CementSummary s;
  const pd::Model m = pd::cement_sample(packing(), o, &s);
  ASSERT_TRUE(m.sample);
  EXPECT_TRUE(s.window_in_dense);
  EXPECT_GT(s.mean_size, 0.014);  // rockgen's 14–20 mm
  EXPECT_LT(s.mean_size, 0.020);
  EXPECT_NEAR(s.dense_bottom, s.bed_base + s.mean_size, 1e-12);
  EXPECT_NEAR(s.dense_top, s.bed_surface - s.mean_size, 1e-12);
  EXPECT_GE(s.sample_z0, s.dense_bottom);
  EXPECT_LE(s.sample_z0 + o.height, s.dense_top);
  EXPECT_NEAR(m.sample->center[2], s.sample_z0 + 0.5 * o.height, 1e-12);
  // The rock fraction over a window of height H, from the same profile cement uses.
  pd::ProfileGrid g;
  g.radius = 0.5 * o.diameter, g.dr = g.radius;
  g.bottom = s.bed_base - 0.01, g.top = s.bed_surface + 0.01, g.dz = 0.001;
  const pd::BedProfile p = pd::bed_profile(packing().bodies.surface, g, 0.001);
  const auto window = [&](double z0) {
    const int k0 = static_cast<int>(std::lround((z0 - g.bottom) / g.dz));
    return p.fraction(-1, k0, k0 + static_cast<int>(std::lround(o.height / g.dz)));
  };
  const double chosen = window(s.sample_z0), at_floor = window(s.bed_base), at_top = window(s.bed_surface - o.height);
  ::testing::Test::RecordProperty("window_fraction", std::to_string(chosen));
  EXPECT_GT(chosen, at_floor);
  EXPECT_GT(chosen, at_top);
  // The profile's window agrees with the exact volumes of the cut rocks (lattice at 1 mm: ~1 %).
  EXPECT_NEAR(chosen, m.sample->rock_fraction, 0.01);
}

// Scheme 1 at 10 %: the checks, and cement only inside the bond cylinders.
TEST(CementSample, BondsScheme) {
  const auto o = options("bonds", 0.10);
  pd::CementSummary s;
  const pd::Model m = pd::cement_sample(packing(), o, &s);
  check_sample(m, s, o);
  const auto& g = s.geometry;
  ASSERT_GT(g.bond_gap.size(), 40u);  // ≈ 2.5 per rock in a 40-rock sample
  for (double gap : g.bond_gap) EXPECT_LT(gap, o.cement.bond_gap);
  double worst = -INFINITY;
  for (const auto& solid : g.solids)
    for (std::size_t v = 0; v < solid.num_vertices(); ++v) {
      const double* p = &solid.V[3 * v];
      double best = INFINITY;  // how far outside the nearest bond cylinder (circumradius) [m]
      for (std::size_t k = 0; k < g.bond_kept.size(); ++k) {
        const double* a = &g.bond_axis[6 * k];
        const double* b = a + 3;
        double e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const double L = std::hypot(e[0], e[1], e[2]);
        for (double& x : e) x /= L;
        const double r[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
        const double t = r[0] * e[0] + r[1] * e[1] + r[2] * e[2];
        const double radial = std::hypot(r[0] - t * e[0], r[1] - t * e[1], r[2] - t * e[2]);
        best = std::min(best, std::max({-t, t - L, radial - g.bond_radius[k]}));
      }
      worst = std::max(worst, best);
    }
  EXPECT_LE(worst, 1e-9);  // vertices rounded to doubles: 1e-16 relative

  // The interface: a cement face whose corners lie on a rock is a piece of that rock's
  // surface, so a short segment through it from the cement into the rock stays in solid
  // (SurfaceQuery treats the coincident faces as shared; pdsolve's bond filter, DESIGN
  // §3.3), while one through a cement face on the void leaves it.
  std::vector<geom::Mesh> all;  // rocks and cement (platens would close the sample's ends)
  for (std::size_t b = 0; b < m.bodies.size(); ++b)
    if (m.bodies.kind[b] != 2) all.push_back(m.bodies.surface[b]);
  const geom::SurfaceQuery q(all);
  std::vector<geom::Mesh> rock_surfaces;
  for (std::size_t b = 0; b < m.bodies.size(); ++b)
    if (m.bodies.kind[b] == 0) rock_surfaces.push_back(m.bodies.surface[b]);
  const geom::SurfaceQuery rq(rock_surfaces);
  int interface = 0, interface_solid = 0, open = 0, open_solid = 0;
  for (std::size_t b = 0; b < m.bodies.size() && interface < 200; ++b) {
    if (m.bodies.kind[b] != 1) continue;
    const geom::Mesh& c = m.bodies.surface[b];
    for (std::size_t f = 0; f < c.num_faces(); f += 7) {
      const double* v[3] = {&c.V[3 * c.F[3 * f]], &c.V[3 * c.F[3 * f + 1]], &c.V[3 * c.F[3 * f + 2]]};
      double u[3], w[3], n[3], x[3];
      for (int k = 0; k < 3; ++k) u[k] = v[1][k] - v[0][k], w[k] = v[2][k] - v[0][k], x[k] = (v[0][k] + v[1][k] + v[2][k]) / 3;
      n[0] = u[1] * w[2] - u[2] * w[1], n[1] = u[2] * w[0] - u[0] * w[2], n[2] = u[0] * w[1] - u[1] * w[0];
      const double area2 = std::hypot(n[0], n[1], n[2]);
      if (area2 < 1e-10) continue;  // faces under ~0.01 mm², too small to aim at
      for (double& k : n) k /= area2;
      bool on_rock = rq.closest(x, 1e-9).body >= 0;  // centroid and corners on a rock
      for (const double* p : v) on_rock = on_rock && rq.closest(p, 1e-9).body >= 0;
      const double eps = 2e-6;
      const double a[3] = {x[0] - eps * n[0], x[1] - eps * n[1], x[2] - eps * n[2]};
      const double e[3] = {x[0] + eps * n[0], x[1] + eps * n[1], x[2] + eps * n[2]};
      if (q.inside(a) != int(b)) continue;  // the cement thinner than eps here
      const bool solid = q.segment_stays_in_solid(a, e, int(b));
      if (on_rock) ++interface, interface_solid += solid;
      else if (rq.closest(x, 1e-4).body < 0) ++open, open_solid += solid;  // well away from rocks
    }
  }
  ASSERT_GT(interface, 50);
  ASSERT_GT(open, 50);
  EXPECT_EQ(interface_solid, interface);
  EXPECT_EQ(open_solid, 0);
}

// Scheme 2 at 21.5 %: bonds at 2 %, clogs the rest.
// The material rules reach the sample: the rocks' s_c (a calibrated granite) and the
// rock–cement bonds' s_c as a factor of the cement's (/sample@interface_critical_stretch).
TEST(CementSample, ClogsScheme) {
  auto o = options("clogs", 0.215);
  o.rock_critical_stretch = 7.9e-4;
  o.interface_factor = 0.4;
  pd::CementSummary s;
  const pd::Model m = pd::cement_sample(packing(), o, &s);
  check_sample(m, s, o);
  EXPECT_NEAR(s.geometry.bond_fraction, 0.02, 1e-4);
  EXPECT_GT(s.geometry.clog_centre.size(), 3 * 30u);
  EXPECT_EQ(m.sample->interface_critical_stretch, 0.4 * o.cement_material.critical_stretch);
  int rocks = 0, cements = 0;
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const double s_c = m.materials[static_cast<std::size_t>(m.bodies.material[b])].critical_stretch;
    if (m.bodies.kind[b] == static_cast<int>(pd::BodyKind::rock)) {
      EXPECT_EQ(s_c, 7.9e-4);
      ++rocks;
    }
    if (m.bodies.kind[b] == static_cast<int>(pd::BodyKind::cement)) {
      EXPECT_EQ(s_c, o.cement_material.critical_stretch);
      ++cements;
    }
  }
  EXPECT_GT(rocks, 0);
  EXPECT_GT(cements, 0);
}

// Scheme 3 at 26.5 %: the clog-free band splits the cement into parts on its two sides; no
// cement body spans it; some bonds are missing.
TEST(CementSample, DefectsScheme) {
  const auto o = options("clogs-defects", 0.265);
  pd::CementSummary s;
  const pd::Model m = pd::cement_sample(packing(), o, &s);
  check_sample(m, s, o);
  const auto& g = s.geometry;
  int missing = 0;
  for (auto k : g.bond_kept) missing += !k;
  EXPECT_GT(missing, 0);
  const double half = 0.5 * g.band_width, tol = 1e-9;
  int below = 0, above = 0;
  for (const auto& solid : g.solids) {
    const auto [lo, hi] = band_extent(solid, g);
    EXPECT_FALSE(lo < -half - tol && hi > half + tol) << "a cement body spans the band: " << lo << " .. " << hi;
    below += lo < -half - tol;
    above += hi > half + tol;
  }
  EXPECT_GE(below, 1);
  EXPECT_GE(above, 1);
}

// Same seed, same sample, with 1 or 2 threads; another seed, another sample. A shorter
// sample (D 50 × H 40 mm) keeps it quick. With min_point_distance 0.3 no rock and cement
// points are closer than 0.3 × spacing (without it, tet points of the two sides meet at
// ~0.03 × spacing: each lies just inside its own surface), and the cement keeps its volume.
TEST(CementSample, SameSeedSameSampleAnyThreads) {
  auto o = options("clogs", 0.115);
  o.height = 0.04;
  o.min_point_distance = 0.3;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  pd::CementSummary s;
  const pd::Model a = pd::cement_sample(packing(), o, &s);
  EXPECT_GT(s.cement_points_thinned, 0u);
  EXPECT_GE(check_sample(a, s, o).min_cross_distance, 0.3);
  omp_set_num_threads(2);
  const pd::Model b = pd::cement_sample(packing(), o);
  omp_set_num_threads(threads);
  EXPECT_EQ(a.points.x, b.points.x);
  EXPECT_EQ(a.points.volume, b.points.volume);
  EXPECT_EQ(a.points.body, b.points.body);
  EXPECT_EQ(a.points.normal, b.points.normal);
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (std::size_t k = 0; k < a.bodies.size(); ++k) {
    EXPECT_EQ(a.bodies.surface[k].V, b.bodies.surface[k].V);
    EXPECT_EQ(a.bodies.surface[k].F, b.bodies.surface[k].F);
  }
  EXPECT_EQ(a.sample->cement_fraction, b.sample->cement_fraction);
  EXPECT_EQ(a.sample->bondable_pairs, b.sample->bondable_pairs);
  o.seed = 4;
  const pd::Model c = pd::cement_sample(packing(), o);
  EXPECT_NE(a.sample->center, c.sample->center);
}

// Cement bodies below min_cement_body × h³ are dropped before they get points: below the
// resolution, their few points at h/8 or finer are stiffer than the stable step allows (a
// 16-point body of h³/256 diverged in the campaign: docs/validation.md §7). The fraction loses
// exactly the dropped volume (a sum of the same volumes: 1e-12), and no body of the sample is
// smaller than the threshold.
TEST(CementSample, BodiesBelowTheResolutionAreDropped) {
  auto o = options("clogs", 0.265);
  o.cement_method = o.rock_method = "lattice";
  o.min_cement_body = 0;
  pd::CementSummary all, kept;
  const pd::Model a = pd::cement_sample(packing(), o, &all);
  EXPECT_EQ(all.cement_bodies_too_small, 0);
  o.min_cement_body = 0.25;
  const pd::Model b = pd::cement_sample(packing(), o, &kept);
  ASSERT_GT(kept.cement_bodies_too_small, 0) << "the fixture has no cement body below h³/4: pick another one";
  EXPECT_EQ(all.cement_bodies - kept.cement_bodies, kept.cement_bodies_too_small);
  const double h3 = kSpacing * kSpacing * kSpacing, dropped = kept.cement_volume_dropped - all.cement_volume_dropped;
  EXPECT_GT(dropped, 0);
  EXPECT_LT(dropped, kept.cement_bodies_too_small * 0.25 * h3);
  EXPECT_NEAR((a.sample->cement_fraction - b.sample->cement_fraction) * M_PI / 4 * o.diameter * o.diameter * o.height,
              dropped, 1e-12 * h3);
  std::vector<double> body_volume(b.bodies.size(), 0.0);
  for (std::size_t i = 0; i < b.points.size(); ++i) body_volume[b.points.body[i]] += b.points.volume[i];
  for (std::size_t k = 0; k < b.bodies.size(); ++k) {
    if (b.bodies.kind[k] == 1) {
      EXPECT_GE(body_volume[k], 0.25 * h3 * (1 - 1e-9)) << b.bodies.name[k];
    }
  }
  o.min_cement_body = 1;
  EXPECT_THROW(pd::cement_sample(packing(), o), geom::InputError);
  o.min_cement_body = NAN;
  EXPECT_THROW(pd::cement_sample(packing(), o), geom::InputError);
}

// With drop_unresolved the cut rock pieces and cement bodies that the lattice at h cannot
// point (they would get a finer one) are dropped (docs/solver.md §5: their fine points set
// the measured step bound): the pieces fall by the number dropped, no cut piece or cement
// body is left with only sub-lattice points (each holds a point of at least h³/2; the whole
// rocks keep the packing's points), the cement lost is counted, and the rock fraction falls
// (the pieces' space is void). The cement's geometry is the default's: every rock and cement
// point left is one of the default sample's, bit for bit (a first version dropped the pieces
// before the cement was made, and the clogs of the whole sample moved with them). The
// platens, centred on the points' centroid, may gain or lose a rim point.
TEST(CementSample, DropUnresolvedLeavesNoBodyBelowTheLattice) {
  auto o = options("clogs", 0.165);
  o.height = 0.04;
  o.cement_method = o.rock_method = "lattice";
  pd::CementSummary all, kept;
  const pd::Model a = pd::cement_sample(packing(), o, &all);
  EXPECT_EQ(all.rock_pieces_unresolved + all.cement_bodies_unresolved, 0);
  o.drop_unresolved = true;
  const pd::Model b = pd::cement_sample(packing(), o, &kept);
  ASSERT_GT(kept.rock_pieces_unresolved, 0) << "the fixture cuts no rock piece below the lattice: pick another seed";
  ASSERT_GT(kept.cement_bodies_unresolved, 0) << "the fixture has no cement body below the lattice: pick another seed";
  EXPECT_EQ(all.rock_pieces - kept.rock_pieces, kept.rock_pieces_unresolved);
  EXPECT_GT(kept.cement_volume_dropped, all.cement_volume_dropped);
  EXPECT_LT(b.sample->rock_fraction, a.sample->rock_fraction);
  EXPECT_LT(b.sample->cement_fraction, a.sample->cement_fraction);
  const double h3 = kSpacing * kSpacing * kSpacing;
  std::vector<double> largest(b.bodies.size(), 0.0);
  for (std::size_t i = 0; i < b.points.size(); ++i)
    largest[b.points.body[i]] = std::max(largest[b.points.body[i]], b.points.volume[i]);
  for (std::size_t k = 0; k < b.bodies.size(); ++k) {
    const bool cut = b.bodies.kind[k] == 0 && b.bodies.name[k].find("#cut") != std::string::npos;
    if (!cut && b.bodies.kind[k] != 1) continue;
    EXPECT_GE(largest[k], 0.5 * h3) << b.bodies.name[k];
  }
  std::set<std::array<double, 4>> in_a;
  for (std::size_t i = 0; i < a.points.size(); ++i)
    in_a.insert({a.points.x[3 * i], a.points.x[3 * i + 1], a.points.x[3 * i + 2], a.points.volume[i]});
  std::size_t foreign = 0;
  for (std::size_t i = 0; i < b.points.size(); ++i)
    foreign += b.bodies.kind[b.points.body[i]] != 2 &&
               in_a.count({b.points.x[3 * i], b.points.x[3 * i + 1], b.points.x[3 * i + 2], b.points.volume[i]}) == 0;
  EXPECT_EQ(foreign, 0u) << "of " << b.points.size() << " points";
  EXPECT_LT(b.points.size(), a.points.size());
}

// Lattice samples end at the grid's top layer, z0 + ⌊H/h⌋·h, when H is not a whole number of
// spacings (here 41 mm = 8.2 h): points of bodies at a finer spacing above it are removed, so
// the top platen rests on the layer every coarse body reaches. (One clog fragment's point
// above it held the platen 1.65 mm off a quickstart sample, which then carried no load.)
TEST(CementSample, FinerPointsEndAtTheGridTop) {
  auto o = options("clogs", 0.265);
  o.height = 0.041;
  o.cement_method = o.rock_method = "lattice";
  pd::CementSummary s;
  const pd::Model m = pd::cement_sample(packing(), o, &s);
  ASSERT_TRUE(m.sample);
  const double z0 = s.sample_z0, top = z0 + 8 * kSpacing;
  EXPECT_GT(s.cement_bodies_refined, 0);
  EXPECT_GT(s.points_above_top, 0u) << "the fixture no longer has finer points in the top 1 mm: pick another seed";
  double zmax = -INFINITY, zmin = INFINITY;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    if (m.bodies.kind[m.points.body[i]] == 2) continue;
    zmax = std::max(zmax, m.points.x[3 * i + 2] + m.points.radius[i]);
    zmin = std::min(zmin, m.points.x[3 * i + 2] - m.points.radius[i]);
  }
  // Layer faces are sums of spacings: exact to rounding (1e-9 h).
  EXPECT_NEAR(zmax, top, 1e-9 * kSpacing);
  EXPECT_NEAR(m.sample->platen_top, top, 1e-9 * kSpacing);
  EXPECT_NEAR(zmin, z0, 1e-9 * kSpacing);
  EXPECT_NEAR(m.sample->platen_bottom, z0, 1e-9 * kSpacing);
  EXPECT_NO_THROW(m.check("sample"));
}

// Rocks kept whole have their own lattice (the packing's): at some heights their points reach
// past the grid's top layer or below z0, and the platens would seat on one rock alone. They
// are clipped too: every body then ends on the grid's end layers.
TEST(CementSample, WholeRocksEndAtTheGridLayersToo) {
  std::size_t clipped = 0;
  for (const double height : {0.0412, 0.0418}) {
    auto o = options("bonds", 0.1);
    // Seed 1 cuts where whole rocks reach past the end layers (23 and 45 points at these
    // heights) since cement cuts in the bed's dense interior; seed 3's window has none there.
    o.seed = 1;
    o.height = height;
    o.cement_method = o.rock_method = "lattice";
    pd::CementSummary s;
    const pd::Model m = pd::cement_sample(packing(), o, &s);
    ASSERT_TRUE(m.sample);
    clipped += s.whole_rock_points_clipped;
    const double z0 = s.sample_z0, top = z0 + std::floor(height / kSpacing + 1e-9) * kSpacing;
    for (std::size_t i = 0; i < m.points.size(); ++i) {
      if (m.bodies.kind[m.points.body[i]] == 2) continue;
      ASSERT_LE(m.points.x[3 * i + 2] + m.points.radius[i], top + 1e-9 * kSpacing) << "H " << height;
      ASSERT_GE(m.points.x[3 * i + 2] - m.points.radius[i], z0 - 1e-9 * kSpacing) << "H " << height;
    }
    EXPECT_NEAR(m.sample->platen_top, top, 1e-9 * kSpacing);
    EXPECT_NEAR(m.sample->platen_bottom, z0, 1e-9 * kSpacing);
  }
  EXPECT_GT(clipped, 0u) << "no whole rock reached past the end layers at these heights: pick others";
}

// --no-truncate on a small packing (12 rocks): every rock kept whole with its points as
// they were, the sample is the mould over the rocks' height, and the cement is clipped to it.
TEST(CementSample, NoTruncateKeepsEveryRock) {
  cement_test::PackingOptions po;
  po.count = 12, po.starts = 8, po.spacing = kSpacing;
  const pd::Model small =
      cement_test::test_packing(po, std::filesystem::path(PDCGM_BINARY_DIR) / "tests" / "cement_packing12");
  auto o = options("bonds", 0.05);
  o.truncate = false;
  pd::CementSummary s;
  const pd::Model m = pd::cement_sample(small, o, &s);
  EXPECT_EQ(s.rocks_inside, 12);
  EXPECT_EQ(s.rocks_cut + s.rocks_dropped, 0);
  double zlo = INFINITY, zhi = -INFINITY;
  for (const auto& b : small.bodies.surface)
    for (std::size_t v = 0; v < b.num_vertices(); ++v) zlo = std::min(zlo, b.V[3 * v + 2]), zhi = std::max(zhi, b.V[3 * v + 2]);
  EXPECT_DOUBLE_EQ(m.sample->height, zhi - zlo);
  EXPECT_DOUBLE_EQ(m.sample->diameter, 0.05);
  EXPECT_NEAR(m.sample->cement_fraction, 0.05, 0.005);
  std::size_t rock_points = 0;
  for (std::size_t i = 0; i < m.points.size(); ++i) rock_points += m.bodies.kind[m.points.body[i]] == 0;
  ASSERT_EQ(rock_points, small.points.size());
  // Rock points come first, in the packing's order, unchanged.
  EXPECT_TRUE(std::equal(small.points.x.begin(), small.points.x.end(), m.points.x.begin()));
}

// rediscretise_rocks (the convergence study's samples at any h from one packing): every rock
// point, whole rocks' too, lies on this sample's lattice (radius h/2, exact for lattice
// points) rather than the packing's points; rock_horizon reaches every rock material and the
// platens' (which take the largest horizon), so the solver sees one horizon.
TEST(CementSample, RediscretiseRocksGivesEveryRockTheSampleSpacing) {
  const double h = 0.004, delta = 0.012;
  auto o = options("bonds", 0.1);
  o.spacing = h;
  o.cement_method = o.rock_method = "lattice";
  o.cement_material.horizon = delta;
  o.rock_horizon = delta;
  pd::CementSummary kept_summary;
  const pd::Model kept = pd::cement_sample(packing(), o, &kept_summary);
  ASSERT_GT(kept_summary.rocks_inside, 0) << "no whole rock in this sample: the test needs one";
  o.rediscretise_rocks = true;
  pd::CementSummary s;
  const pd::Model m = pd::cement_sample(packing(), o, &s);
  EXPECT_EQ(s.rocks_inside + s.rocks_cut, kept_summary.rocks_inside + kept_summary.rocks_cut);
  auto off_lattice = [h](const pd::Model& model) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < model.points.size(); ++i)
      n += model.bodies.kind[model.points.body[i]] == 0 && std::abs(model.points.radius[i] - h / 2) > 1e-12;
    return n;
  };
  EXPECT_GT(off_lattice(kept), 0u) << "the packing's points already have radius h/2: pick another h";
  EXPECT_EQ(off_lattice(m), 0u);
  for (const auto& mat : m.materials) EXPECT_DOUBLE_EQ(mat.horizon, delta) << mat.name;
  o.scheme = "none";
  EXPECT_THROW(pd::cement_sample(packing(), o), geom::InputError);
}

// Scheme 1's 50 % as the paper made it: every void filled ("only two phases", §5.1). Cement
// + rock = the cylinder exactly, so the achieved fraction is 1 − the rock fraction (and
// the target 0.5 only names the point); the lattice check within 1 % as for every scheme;
// Σ h³ of the cement points within 3 % of its exact volume (the staircase of a 5 mm lattice
// about 15 mm rocks: 1–2 %); no cement point in a rock; no void: every point of the
// sample's grid in the cylinder is in a rock or a cement point, or within h/2 of a rock
// (where inside tests of different queries may differ); every rock meets the cement; and
// pdsolve's bond filter vetoes no bond of the sample (there is no void for a bond to cross:
// rock–cement bonds cross the interface's shared faces, a concave rock's own bonds the cement).
TEST(CementSample, FillVoidsLeavesTwoPhases) {
  auto o = options("bonds", 0.5);
  o.height = 0.04;
  o.cement.fill_voids = true;
  o.cement_method = o.rock_method = "lattice";
  o.spacing = 0.5 * kSpacing;  // 2.5 mm: ≈ 2,900 cement points, for the volume check
  const double h = o.spacing;
  pd::CementSummary s;
  const pd::Model m = pd::cement_sample(packing(), o, &s);
  ASSERT_NO_THROW(m.check("sample"));
  const pd::SampleInfo& si = *m.sample;
  EXPECT_EQ(si.scheme, "bonds");
  EXPECT_EQ(si.target_cement_fraction, 0.5);
  EXPECT_NEAR(si.cement_fraction, 1 - si.rock_fraction, 1e-12);
  EXPECT_EQ(si.void_fraction, 0.0);
  EXPECT_NEAR(s.geometry.lattice_fraction, si.cement_fraction, 0.01 * si.cement_fraction);
  ::testing::Test::RecordProperty("cement_fraction", std::to_string(si.cement_fraction));
  ASSERT_EQ(s.cement_bodies, 1);
  std::vector<int> rocks;
  int cement = -1;
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    if (m.bodies.kind[b] == 0) rocks.push_back(int(b));
    if (m.bodies.kind[b] == 1) cement = int(b);
  }
  ASSERT_GE(cement, 0);
  const double V = std::numbers::pi * 0.25 * o.diameter * o.diameter * o.height;
  EXPECT_NEAR(geom::enclosed_volume(m.bodies.surface[cement]), si.cement_fraction * V, 1e-9 * V);
  double points_volume = 0;
  std::size_t in_rock = 0;
  std::vector<geom::Mesh> rock_surfaces;
  for (int b : rocks) rock_surfaces.push_back(m.bodies.surface[b]);
  const geom::SurfaceQuery rq(rock_surfaces);
  std::set<std::tuple<long, long, long>> cells;
  auto cell = [&](const double* p) {
    return std::make_tuple(std::lround(std::floor((p[0] - si.center[0]) / h)),
                           std::lround(std::floor((p[1] - si.center[1]) / h)),
                           std::lround(std::floor((p[2] - s.sample_z0) / h)));
  };
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    if (m.points.body[i] != cement) continue;
    points_volume += m.points.volume[i];
    in_rock += rq.inside(&m.points.x[3 * i]) >= 0;
    cells.insert(cell(&m.points.x[3 * i]));
  }
  ::testing::Test::RecordProperty("points_volume_error", std::to_string(points_volume / (si.cement_fraction * V) - 1));
  EXPECT_NEAR(points_volume, si.cement_fraction * V, 0.03 * si.cement_fraction * V);
  EXPECT_EQ(in_rock, 0u);
  EXPECT_EQ(s.cement_points_in_rock, 0u);
  // The sample's grid points in a prism a little inside the sample's, whatever its phase
  // (its circumradius 0.999 × 1.0001 R, the sample's inradius 0.9998 R).
  geom::SampleCylinder cyl;
  cyl.cx = si.center[0], cyl.cy = si.center[1], cyl.z0 = s.sample_z0, cyl.radius = 0.999 * 0.5 * o.diameter;
  cyl.height = o.height;
  std::size_t grid = 0, filled = 0, void_left = 0;
  const int n = static_cast<int>(std::ceil(cyl.radius / h)) + 1;
  const int layers = static_cast<int>(std::floor(o.height / h + 1e-9));
  for (int k = 0; k < layers; ++k)
    for (int j = -n; j < n; ++j)
      for (int i = -n; i < n; ++i) {
        const double p[3] = {cyl.cx + (i + 0.5) * h, cyl.cy + (j + 0.5) * h, cyl.z0 + (k + 0.5) * h};
        if (!cyl.contains(p) || rq.inside(p) >= 0) continue;
        ++grid;
        if (cells.count(cell(p))) ++filled;
        else if (rq.closest(p, 0.5 * h).body < 0) ++void_left;
      }
  EXPECT_GT(grid, 100u);
  EXPECT_EQ(void_left, 0u);
  EXPECT_GE(filled, grid - grid / 100);
  std::vector<int> paired;
  for (std::size_t k = 0; k < si.bondable_pairs.size(); k += 2) {
    EXPECT_EQ(si.bondable_pairs[k + 1], cement);
    paired.push_back(si.bondable_pairs[k]);
  }
  EXPECT_EQ(paired, rocks);
  // Every same-body and rock–cement pair within δ (rock–cement bonds cross the interface).
  const double delta = o.cement_material.horizon;
  const pd::BondFilter allow = pd::solid_bond_filter(m, delta);
  std::size_t pairs = 0, across = 0, through_cement = 0, vetoed = 0;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const int bi = m.points.body[i];
    if (m.bodies.kind[bi] == 2) continue;
    for (std::size_t j = i + 1; j < m.points.size(); ++j) {
      const int bj = m.points.body[j];
      if (m.bodies.kind[bj] == 2 || (bi != bj && bj != cement && bi != cement)) continue;
      const double* a = &m.points.x[3 * i];
      const double* b = &m.points.x[3 * j];
      if (std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) > delta) continue;
      ++pairs;
      across += bi != bj;
      // A rock's own bond that leaves it (a concave rock) runs through the cement.
      if (bi == bj && bi != cement) through_cement += !rq.segment_stays_in_solid(a, b, bi);
      vetoed += !allow(i, j);
    }
  }
  ::testing::Test::RecordProperty("rock_bonds_through_cement", std::to_string(through_cement));
  ::testing::Test::RecordProperty("rock_cement_pairs", std::to_string(across));
  EXPECT_GT(across, 100u);
  EXPECT_GT(through_cement, 0u);  // vetoed if the cement had no surface (a void for the filter)
  EXPECT_EQ(vetoed, 0u) << "of " << pairs;
}

TEST(CementSample, NamedErrors) {
  auto expect_error = [](const pd::CementSampleOptions& o, const std::string& words) {
    try {
      pd::cement_sample(packing(), o);
      ADD_FAILURE() << "no error; expected one with '" << words << "'";
    } catch (const geom::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  auto o = options("bonds", 0.05);
  o.height = 0.5;
  expect_error(o, "sample height 0.5 m exceeds the packing's");
  o.height = 0.1;
  o.diameter = 0.06;
  expect_error(o, "sample diameter 0.06 m exceeds the packing's 0.05 m");
  o = options("clogs", 0.7);
  expect_error(o, "exceeds the void fraction");
  o = options("bonds", 0.3);
  expect_error(o, "bonds reach at most");
  o = options("glue", 0.1);
  expect_error(o, "--scheme 'glue'");
  o = options("bonds", 0.05);
  o.interface_factor = 0;
  expect_error(o, "--interface-factor 0");
  o = options("bonds", 0.6);
  o.height = 0.04;
  expect_error(o, "(or fill every void: --fill-voids");
  o = options("bonds", 0.5);
  o.cement.fill_voids = true;  // tet points cannot fill the void (no Mesh_3 of the fill)
  expect_error(o, "use --cement-method lattice");
  o = options("clogs", 0.3);
  o.cement.fill_voids = true;
  expect_error(o, "use it with --scheme bonds");
}

// The cut rocks of the fixture's sample cylinder (D 50 × H 100 mm in its dense interior).
geom::CementInput paper_input() {
  const pd::Model& m = packing();
  geom::CementInput in;
  in.cylinder.radius = 0.025, in.cylinder.height = 0.1, in.cylinder.z0 = 0.05, in.cylinder.phase = 0.01;
  for (const auto& s : m.bodies.surface) {
    const auto r = geom::truncate_to_cylinder(s, in.cylinder);
    if (r.status == geom::Truncation::outside) continue;
    for (const auto& p : r.pieces) in.rocks.push_back(p);
    in.subtract.push_back(s);
  }
  return in;
}

// One fraction of the paper's lists (DESIGN §4), geometry only (no points): within ±0.5 %
// absolute, exact and lattice volumes within 1 %, scheme 3's band crossed by no cement body;
// bonds-only 30 % and 50 % are out of reach in this sample and say so. Returns the achieved
// fraction, or −1 when out of reach.
double expect_paper_fraction(const geom::CementInput& in, const std::string& scheme, double f) {
  geom::CementOptions o;
  o.scheme = scheme;
  o.cement_fraction = f;
  try {
    const geom::CementGeometry g = geom::cement_geometry(in, o);
    EXPECT_NEAR(g.cement_fraction, f, 0.005) << scheme << " " << f;
    EXPECT_NEAR(g.lattice_fraction, g.cement_fraction, 0.01 * g.cement_fraction) << scheme << " " << f;
    if (scheme == "clogs-defects") {  // the band separates the cement at every fraction
      const double half = 0.5 * g.band_width, tol = 1e-9;
      int below = 0, above = 0, spanning = 0;
      for (const auto& solid : g.solids) {
        const auto [lo, hi] = band_extent(solid, g);
        spanning += lo < -half - tol && hi > half + tol;
        below += lo < -half - tol, above += hi > half + tol;
      }
      EXPECT_EQ(spanning, 0) << f;
      EXPECT_GE(below, 1) << f;
      EXPECT_GE(above, 1) << f;
    }
    std::printf("%-14s target %.3f achieved %.5f lattice %.5f bonds %zu solids %zu Booleans %.1f s\n", scheme.c_str(),
                f, g.cement_fraction, g.lattice_fraction, g.bond_gap.size(), g.solids.size(), g.seconds_booleans);
    return g.cement_fraction;
  } catch (const geom::InputError& e) {
    EXPECT_TRUE(scheme == "bonds" && f >= 0.30) << scheme << " " << f << ": " << e.what();
    std::printf("%-14s target %.3f: %s\n", scheme.c_str(), f, e.what());
    return -1;
  }
}

// In every run: the largest fraction of each scheme's list that the fixture reaches and the
// first that bonds cannot (≈ 15 s each). CementReference below does all seventeen.
TEST(CementValidation, PaperFractionsLargestOfEachScheme) {
  const geom::CementInput in = paper_input();
  EXPECT_GT(expect_paper_fraction(in, "bonds", 0.15), 0);
  EXPECT_LT(expect_paper_fraction(in, "bonds", 0.30), 0);
  EXPECT_GT(expect_paper_fraction(in, "clogs", 0.365), 0);
  EXPECT_GT(expect_paper_fraction(in, "clogs-defects", 0.415), 0);
}

// Every fraction of the paper's lists (≈ 17 × 15 s; ctest label `reference`). The achieved
// fractions are kept in data/reference/cement-paper-fractions.csv (PDCGM_WRITE_REFERENCE=1
// rewrites it); a remake must reach each within 0.2 % absolute of the committed value (the
// fixture's packing, and so the geometry, may differ on another CPU under -march=native).
TEST(CementReference, EveryPaperFraction) {
  const geom::CementInput in = paper_input();
  const std::vector<std::pair<std::string, std::vector<double>>> lists = {
      {"bonds", {0.02, 0.05, 0.10, 0.15, 0.30, 0.50}},
      {"clogs", {0.065, 0.115, 0.165, 0.215, 0.265, 0.365}},
      {"clogs-defects", {0.165, 0.215, 0.265, 0.365, 0.415}}};
  std::vector<std::pair<std::string, double>> rows;
  for (const auto& [scheme, fractions] : lists)
    for (double f : fractions) {
      char k[64];
      std::snprintf(k, sizeof k, "%s_%.3f", scheme.c_str(), f);
      rows.emplace_back(k, expect_paper_fraction(in, scheme, f));
    }
  if (test::write_reference_requested()) {
    test::write_reference("cement-paper-fractions",
                          "cement geometry of every paper fraction on the test packing (tests/pd/sample/test_cement_packing.hpp), "
                          "achieved cement fraction; -1: out of reach (tests/pd/test_cement_sample.cpp)",
                          "PDCGM_WRITE_REFERENCE=1 ctest --test-dir build -R CementReference", rows);
    return;
  }
  const test::Reference ref("cement-paper-fractions");
  for (const auto& [k, v] : rows) EXPECT_NEAR(v, ref.at(k), 0.002) << k;
}
