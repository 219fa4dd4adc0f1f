// The touch-aware contact's pieces against closed forms (DESIGN.md §3.4, issue "contact"):
// the pair force of eqs. 11–12, damping, stick–slip friction and its history, the current
// normals, the candidate search and its skin, bonded pairs, broken-bond repulsion, prescribed
// motion and deformable platens. The core is driven through plain arrays, as a rigid-body
// model would.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "../physics/contact_fixtures.hpp"
#include "../physics/pd_fixtures.hpp"
#include "geom/error.hpp"
#include "pd/body_platens.hpp"
#include "pd/contact.hpp"
#include "pd/contact_force.hpp"
#include "pd/loading.hpp"
#include "pd/prescribed_motion.hpp"
#include "pd/surface_normals.hpp"
#include "pd/wrap_sample.hpp"

namespace {

using test::kH;
constexpr double kV = kH * kH * kH;

/// Two single-point bodies (or one body when `same_body`) as plain arrays.
struct TwoPoints {
  std::vector<double> x{0, 0, 0, kH, 0, 0}, y = x, v = std::vector<double>(6, 0.0);
  std::vector<double> radius{kH / 2, kH / 2}, volume{kV, kV}, density{2300, 2300}, K{11.1e9, 11.1e9};
  std::vector<int> body{0, 1};
  std::vector<std::uint8_t> surface{1, 1};
  std::vector<pd::BodyKind> kind{pd::BodyKind::rock, pd::BodyKind::rock};
  // Families: none, or the bond 0–1 (intact when intact_bond, else broken).
  std::vector<std::uint64_t> offset{0, 0, 0};
  std::vector<std::uint32_t> intact{0, 0}, neighbor;

  void bond(bool intact_bond) {
    offset = {0, 1, 2};
    neighbor = {1, 0};
    intact = intact_bond ? std::vector<std::uint32_t>{1, 1} : std::vector<std::uint32_t>{0, 0};
  }
  pd::ContactPoints points() const { return {x, y, v, radius, volume, density, K, body, surface}; }
  pd::ContactFamilies families() const { return {offset, intact, neighbor, {}, {}, {}, {}}; }
  pd::ContactBodies bodies(const std::vector<int>& bondable = {}) const { return {kind, bondable}; }
};

// Normals along ±x: point 0 faces +x, point 1 faces −x.
const pd::NormalFunction kFacing = [](const pd::NormalRequest& r, std::span<double> n) {
  for (std::size_t k = 0; k < r.points.size(); ++k) {
    n[3 * k] = r.points[k] == 0 ? 1.0 : -1.0;
    n[3 * k + 1] = n[3 * k + 2] = 0;
  }
};

pd::ContactOptions frictionless() {
  pd::ContactOptions o;
  o.friction = 0;
  o.damping_ratio = 0;
  return o;
}

TEST(Contact, PairForceOfEquations11And12) {
  TwoPoints t;
  const double d = 0.999 * kH;  // overlap 1 µm: R = r_0 + r_1 = h
  t.y[3] = d;
  const double delta = 3 * kH;
  pd::TouchAwareContact c(frictionless(), delta, t.bodies(), t.points());
  EXPECT_DOUBLE_EQ(c.c(), 18 * 550e6 / (std::numbers::pi * std::pow(delta, 4)));
  c.evaluate(t.points(), t.families(), kFacing, 1e-9);
  ASSERT_EQ(c.stats().direct_contacts, 2u);  // 0 touches body 1, 1 touches body 0
  // Each direction: S = V_0 V_1/d (k = i, L_i = {j}), F = ½ c Δ S, Δ = (R − d)/d; the two
  // directions together push each point away with c Δ V²/d.
  const double Delta = (kH - d) / d;
  const double F = c.c() * Delta * kV * kV / d;
  const auto f = c.force();
  EXPECT_NEAR(f[0], -F, 1e-12 * F);
  EXPECT_NEAR(f[3], F, 1e-12 * F);
  EXPECT_EQ(f[0] + f[3], 0.0);  // an equal and opposite pair
  EXPECT_EQ(f[1], 0.0);
  EXPECT_EQ(c.body_force()[0], f[0]);
  for (const pd::DirectContact& dc : c.contacts()) EXPECT_NEAR(dc.normal_force, F / 2, 1e-12 * F);
  // Apart: nothing.
  t.y[3] = 1.01 * kH;
  c.evaluate(t.points(), t.families(), kFacing, 1e-9);
  EXPECT_EQ(c.stats().direct_contacts, 0u);
  EXPECT_EQ(c.force()[0], 0.0);
}

TEST(Contact, DampingOpposesTheNormalApproach) {
  TwoPoints t;
  const double d = 0.999 * kH, vn = 0.3;
  t.y[3] = d;
  t.v[0] = vn / 2;  // approaching at vn
  t.v[3] = -vn / 2;
  pd::ContactOptions o = frictionless();
  o.damping_ratio = 0.05;
  pd::TouchAwareContact c(o, 3 * kH, t.bodies(), t.points());
  c.evaluate(t.points(), t.families(), kFacing, 1e-9);
  // Per contact: N = F_el + 2ζ sqrt(m* k_n) v_n, k_n = ½ c S R/d², m* = m/2 (DESIGN §3.4).
  const double S = kV * kV / d, Fel = 0.5 * c.c() * (kH - d) / d * S, kn = 0.5 * c.c() * S * kH / (d * d);
  const double m = 2300 * kV, N = Fel + 2 * 0.05 * std::sqrt(0.5 * m * kn) * vn;
  EXPECT_NEAR(c.force()[3], 2 * N, 1e-12 * N);
  // Separating fast, the dashpot would pull: the force is clipped at zero.
  t.v[0] = -100;
  t.v[3] = 100;
  c.evaluate(t.points(), t.families(), kFacing, 1e-9);
  EXPECT_EQ(c.force()[3], 0.0);
}

TEST(Contact, EngagedStiffnessIsTheTangentOfTheNormalForce) {
  TwoPoints t;
  const double R = kH, d = 0.999 * kH;
  t.y[3] = d;
  pd::ContactOptions o = frictionless();
  o.step_bound = pd::ContactStepBound::measured;
  pd::TouchAwareContact c(o, 3 * kH, t.bodies(), t.points());
  // The measured bound leaves the static estimate out.
  std::vector<double> estimate(2, 0.0);
  c.add_stiffness(t.points(), t.families(), {}, estimate);
  EXPECT_EQ(estimate[0], 0.0);
  c.evaluate(t.points(), t.families(), kFacing, 1e-9);
  // Each direction: k_n = ½ c S R/d², S = V²/d.
  const double kn = 0.5 * c.c() * (kV * kV / d) * R / (d * d);
  ASSERT_EQ(c.contacts().size(), 2u);
  for (const pd::DirectContact& dc : c.contacts()) EXPECT_NEAR(dc.stiffness, kn, 1e-12 * kn);
  // The pair's force along x, F(d) = c V² (R − d)/d², falls with d at c V² (2R − d)/d³; the
  // two springs give 2 k_n = c V² R/d³: the same to O((R − d)/d) = 0.1 %.
  auto force_on_1 = [&](double dd) {
    t.y[3] = dd;
    c.evaluate(t.points(), t.families(), kFacing, 0.0);
    return c.force()[3];
  };
  const double e = 1e-4 * (R - d);
  const double tangent = (force_on_1(d - e) - force_on_1(d + e)) / (2 * e);
  EXPECT_NEAR(tangent, 2 * kn, 2e-3 * 2 * kn);
  force_on_1(d);
  // Both points are i of one contact and j* of the other: κ = 2 k_n/V each. For the pair
  // (masses m joined by 2 k_n) sqrt(2ρ/κ) = sqrt(m/k_n) is the exact critical step 2/ω,
  // ω² = 2 (2 k_n)/m.
  std::vector<double> kappa(2, 0.0);
  std::vector<std::uint32_t> engaged;
  c.add_engaged_stiffness(t.volume, kappa, engaged);
  ASSERT_EQ(engaged.size(), 2u);
  EXPECT_NEAR(kappa[0], 2 * kn / kV, 1e-12 * kn / kV);
  EXPECT_EQ(kappa[0], kappa[1]);
  const double m = 2300 * kV, omega = std::sqrt(2 * (2 * kn) / m);
  EXPECT_NEAR(std::sqrt(2 * 2300 / kappa[0]), 2 / omega, 1e-12 / omega);
  // Apart: nothing engaged.
  force_on_1(1.01 * kH);
  engaged.clear();
  std::fill(kappa.begin(), kappa.end(), 0.0);
  c.add_engaged_stiffness(t.volume, kappa, engaged);
  EXPECT_TRUE(engaged.empty());
}

TEST(Contact, StickSlipFrictionAndItsHistory) {
  TwoPoints t;
  const double d = 0.999 * kH, vt = 1.0, dt = 1e-9, mu = 0.5;
  t.y[3] = d;
  t.v[1] = vt;  // point 0 slides along +y
  pd::ContactOptions o = frictionless();
  o.friction = mu;
  pd::TouchAwareContact c(o, 3 * kH, t.bodies(), t.points());
  const double S = kV * kV / d, N = 0.5 * c.c() * (kH - d) / d * S, kn = 0.5 * c.c() * S * kH / (d * d);
  c.evaluate(t.points(), t.families(), kFacing, dt);
  // Stick: the spring of stiffness k_n takes the slip v_t dt; on point 0 the two contacts
  // (its own and point 1's) oppose its motion.
  const auto h = c.history();
  EXPECT_NEAR(h[1], -kn * vt * dt, 1e-12 * kn * vt * dt);
  EXPECT_EQ(h[3], 1.0);  // slot of point 0 belongs to body 1
  EXPECT_NEAR(c.force()[1], -2 * kn * vt * dt, 1e-12 * kn * vt * dt);
  // Slip: the spring stops at μ N.
  for (int s = 0; s < 2000; ++s) c.evaluate(t.points(), t.families(), kFacing, dt);
  EXPECT_NEAR(h[1], -mu * N, 1e-12 * N);
  EXPECT_NEAR(c.force()[1], -2 * mu * N, 1e-12 * N);
  EXPECT_NEAR(c.force()[0], -2 * N, 1e-12 * N);
  // dt = 0 re-evaluates the same configuration: the history is untouched, the force equal.
  const std::vector<double> before(h.begin(), h.end());
  const double f1 = c.force()[1];
  c.evaluate(t.points(), t.families(), kFacing, 0.0);
  EXPECT_EQ(std::vector<double>(h.begin(), h.end()), before);
  EXPECT_EQ(c.force()[1], f1);
  // Apart: the springs go.
  t.y[3] = 2 * kH;
  c.evaluate(t.points(), t.families(), kFacing, dt);
  EXPECT_EQ(h[1], 0.0);
  EXPECT_EQ(h[3], -1.0);
}

TEST(Contact, BondedPairsDoNotTouchUntilTheBondBreaks) {
  TwoPoints t;
  t.y[3] = 0.999 * kH;
  t.bond(true);
  pd::TouchAwareContact c(frictionless(), 3 * kH, t.bodies({0, 1}), t.points());
  c.evaluate(t.points(), t.families(), kFacing, 1e-9);
  EXPECT_EQ(c.stats().direct_contacts, 0u);  // rock–cement cohesive bond intact: no contact
  t.bond(false);
  c.evaluate(t.points(), t.families(), kFacing, 1e-9);
  EXPECT_EQ(c.stats().direct_contacts, 2u);
  EXPECT_LT(c.force()[0], 0.0);
}

TEST(Contact, RepulsionAcrossABrokenBondOfOneBody) {
  TwoPoints t;
  t.body = {0, 0};
  t.kind = {pd::BodyKind::rock};
  t.bond(false);
  const double d = 0.99 * kH, delta = 3 * kH;
  t.y[3] = d;
  pd::TouchAwareContact c(frictionless(), delta, t.bodies(), t.points());
  c.evaluate(t.points(), t.families(), kFacing, 1e-9);
  EXPECT_EQ(c.stats().direct_contacts, 0u);  // one body: no touch-aware contact
  EXPECT_EQ(c.stats().repulsion_pairs, 2u);
  // F = c_b V² (d_r − d)/|ξ|, d_r = min(r_0 + r_1, |ξ|) = h, c_b = 18K/(πδ⁴): the bond's own
  // compression stiffness.
  const double cb = 18 * 11.1e9 / (std::numbers::pi * std::pow(delta, 4));
  const double F = cb * kV * kV * (kH - d) / kH;
  EXPECT_NEAR(c.force()[3], F, 1e-12 * F);
  EXPECT_EQ(c.force()[0], -c.force()[3]);
  // Not closer than d_r: nothing; an intact bond: nothing (the PD bond acts).
  t.y[3] = 1.001 * kH;
  c.evaluate(t.points(), t.families(), kFacing, 1e-9);
  EXPECT_EQ(c.stats().repulsion_pairs, 0u);
  t.y[3] = d;
  t.bond(true);
  c.evaluate(t.points(), t.families(), kFacing, 1e-9);
  EXPECT_EQ(c.stats().repulsion_pairs, 0u);
}

TEST(Contact, SearchRunsOnlyWhenAPointMovedMoreThanTheSkin) {
  TwoPoints t;
  t.y[3] = 1.1 * kH;
  pd::TouchAwareContact c(frictionless(), 3 * kH, t.bodies(), t.points());
  EXPECT_DOUBLE_EQ(c.skin(), 0.0625 * kH);  // an eighth of the median radius
  c.evaluate(t.points(), t.families(), kFacing, 1e-9);
  EXPECT_EQ(c.stats().searches, 1u);
  t.y[0] = 0.06 * kH;  // each moved 0.06 h < skin, now 0.98 h apart: touches, found without a search
  t.y[3] = 1.1 * kH - 0.06 * kH;
  c.evaluate(t.points(), t.families(), kFacing, 1e-9);
  EXPECT_EQ(c.stats().searches, 1u);
  EXPECT_EQ(c.stats().direct_contacts, 2u);
  t.y[3] = 3 * kH;  // moved past the skin
  c.evaluate(t.points(), t.families(), kFacing, 1e-9);
  EXPECT_EQ(c.stats().searches, 2u);
}

// The surface-normal direction's normals (ContactDirection::surface_normal) take each contact
// point's family within 2 r_c at the evaluation, whenever the candidate lists were built: a
// jittered 5 × 5 × 5 block (δ 4.5 h, families past 2 r_c = 3 h) pressed by a point of a second
// body, searched once at rest and evaluated stretched by 1 % (no point moved past the skin),
// asks for the same neighbours, and gives the same forces bit for bit, as a contact searched at
// the stretched configuration itself (as a restart does). Until 2026-12-25 the normals summed
// the whole list, within 2 r_c + 2 skin of the last search, and a restart went another way.
TEST(Contact, SurfaceNormalsDoNotDependOnWhenTheSearchRan) {
  const int n = 5;
  const double delta = 4.5 * kH;
  std::vector<double> x;
  std::uint32_t seed = 7;
  auto jitter = [&] {
    seed = seed * 1664525u + 1013904223u;
    return 0.04 * kH * (static_cast<double>(seed >> 8) / 16777216.0 - 0.5);
  };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) x.insert(x.end(), {i * kH + jitter(), j * kH + jitter(), k * kH + jitter()});
  const std::size_t block = x.size() / 3;
  x.insert(x.end(), {-0.95 * kH, 2 * kH, 2 * kH});  // the probe touches the x = 0 face's centre
  const std::size_t N = block + 1;
  std::vector<double> radius(N, kH / 2), volume(N, kV), density(N, 2300), K(N, 11.1e9), v(3 * N, 0.0);
  std::vector<int> body(N, 0);
  body[block] = 1;
  std::vector<std::uint8_t> surface(N, 1);
  std::vector<pd::BodyKind> kind{pd::BodyKind::rock, pd::BodyKind::rock};
  std::vector<std::uint64_t> offset{0};
  std::vector<std::uint32_t> intact, neighbor;
  for (std::size_t i = 0; i < N; ++i) {
    std::uint32_t count = 0;
    for (std::size_t k = 0; k < N; ++k) {
      double d2 = 0;
      for (int q = 0; q < 3; ++q) d2 += (x[3 * k + q] - x[3 * i + q]) * (x[3 * k + q] - x[3 * i + q]);
      if (k != i && body[k] == body[i] && d2 < delta * delta) neighbor.push_back(static_cast<std::uint32_t>(k)), ++count;
    }
    intact.push_back(count);
    offset.push_back(neighbor.size());
  }
  std::vector<double> stretched = x;
  for (std::size_t i = 0; i < block; ++i) stretched[3 * i] *= 1.01;  // ≤ 0.04 h: below the skin h/16
  pd::ContactOptions opt = frictionless();
  opt.direction = pd::ContactDirection::surface_normal;
  const pd::ContactFamilies fam{offset, intact, neighbor, {}, {}, {}, {}};
  const pd::ContactBodies bodies{kind, {}};
  // Records each request's neighbours; the normals themselves: −x for the block, +x for the probe.
  std::vector<std::vector<std::uint32_t>> asked;
  const pd::NormalFunction record = [&](const pd::NormalRequest& r, std::span<double> out) {
    asked.assign(N, {});
    for (std::size_t u = 0; u < r.points.size(); ++u) {
      const std::uint32_t i = r.points[u];
      asked[i].assign(r.neighbor.begin() + static_cast<std::ptrdiff_t>(r.neighbor_offset[u]),
                      r.neighbor.begin() + static_cast<std::ptrdiff_t>(r.neighbor_offset[u + 1]));
      out[3 * u] = i == block ? 1.0 : -1.0;
      out[3 * u + 1] = out[3 * u + 2] = 0;
    }
  };
  auto points = [&](const std::vector<double>& y) {
    return pd::ContactPoints{x, y, v, radius, volume, density, K, body, surface};
  };
  pd::TouchAwareContact early(opt, delta, bodies, points(x));
  early.evaluate(points(x), fam, record, 1e-9);
  early.evaluate(points(stretched), fam, record, 0);
  EXPECT_EQ(early.stats().searches, 1u);
  ASSERT_GT(early.stats().direct_contacts, 0u);
  const std::vector<std::vector<std::uint32_t>> asked_early = asked;
  const std::vector<double> force_early(early.force().begin(), early.force().end());
  pd::TouchAwareContact late(opt, delta, bodies, points(stretched));
  late.evaluate(points(stretched), fam, record, 0);
  const double rc = late.contact_radius();
  std::size_t beyond = 0;  // family members the lists hold past 2 r_c (what the old normals summed)
  for (std::size_t i = 0; i < N; ++i) {
    EXPECT_EQ(asked_early[i], asked[i]) << "point " << i;
    if (asked[i].empty()) continue;
    std::vector<std::uint32_t> within;
    for (std::uint64_t e = offset[i]; e < offset[i + 1]; ++e) {
      const std::uint32_t k = neighbor[e];
      double d2 = 0;
      for (int q = 0; q < 3; ++q) d2 += (stretched[3 * k + q] - stretched[3 * i + q]) * (stretched[3 * k + q] - stretched[3 * i + q]);
      if (d2 < 4 * rc * rc)
        within.push_back(k);
      else if (d2 < std::pow(2 * rc + 2 * late.skin(), 2))
        ++beyond;
    }
    EXPECT_EQ(asked[i], within) << "point " << i;
  }
  EXPECT_GT(beyond, 0u) << "no family member between 2 r_c and 2 r_c + 2 skin: the case tests nothing";
  ASSERT_EQ(force_early.size(), late.force().size());
  for (std::size_t k = 0; k < force_early.size(); ++k) EXPECT_EQ(force_early[k], late.force()[k]) << k;
}

// The pair sums test, for each j, only the k that the search found within r_c + 2 skin of j,
// and a k bonded to j then is checked again only after its row lost a bond (docs/contact.md
// §1). Neither may change a force: two blocks (lattice ± 0.15 h) of bondable bodies (rock, cement)
// facing across 0.95 h, half their facing pairs bonded, searched at rest, then evaluated with
// block B moved towards A by 0.035–0.055 h (under the skin h/16) and with bonds broken in between — some
// across the interface, some in A's families — give the forces, bit for bit, of a contact
// searched at the moved configuration itself, as a restart does. Searching within r_c alone
// (no skin) fails it (30 (i, j, k) come into reach as B moves: 248 terms for 269), and so
// does keeping a bonded-at-search k skipped after its bond broke.
TEST(Contact, PairSumsDoNotDependOnWhenTheSearchRan) {
  const int n = 5, layers = 3;
  const double delta = 3 * kH;
  std::uint32_t seed = 11;
  auto jitter = [&](double a) {
    seed = seed * 1664525u + 1013904223u;
    return a * kH * (static_cast<double>(seed >> 8) / 16777216.0 - 0.5);
  };
  std::vector<double> x;
  std::vector<int> body;
  for (int b = 0; b < 2; ++b)
    for (int k = 0; k < layers; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const double z = b == 0 ? k * kH : (layers - 1 + 0.95 + k) * kH;
          x.insert(x.end(), {i * kH + jitter(0.3), j * kH + jitter(0.3), z + jitter(0.3)});
          body.push_back(b);
        }
  const std::size_t N = body.size();
  auto d2 = [&](const std::vector<double>& y, std::size_t a, std::size_t b) {
    double s = 0;
    for (int q = 0; q < 3; ++q) s += (y[3 * a + q] - y[3 * b + q]) * (y[3 * a + q] - y[3 * b + q]);
    return s;
  };
  // Bonds: within δ in a body; across, between facing points of which the lower has i + j
  // even (within 1.2 h: the facing layers only).
  auto bonded = [&](std::size_t a, std::size_t b) {
    if (body[a] == body[b]) return d2(x, a, b) < delta * delta;
    const std::size_t lo = body[a] == 0 ? a : b;
    return (lo % n + (lo / n) % n) % 2 == 0 && d2(x, a, b) < 1.44 * kH * kH;
  };
  // Rows with the broken bonds of `broken` (pairs, both directions) after the intact ones.
  auto rows = [&](const std::vector<std::pair<std::size_t, std::size_t>>& broken, std::vector<std::uint64_t>& offset,
                  std::vector<std::uint32_t>& intact, std::vector<std::uint32_t>& neighbor) {
    offset = {0}, intact.clear(), neighbor.clear();
    for (std::size_t a = 0; a < N; ++a) {
      std::vector<std::uint32_t> live, dead;
      for (std::size_t b = 0; b < N; ++b) {
        if (b == a || !bonded(a, b)) continue;
        bool gone = false;
        for (const auto& [p, q] : broken) gone = gone || (p == a && q == b) || (p == b && q == a);
        (gone ? dead : live).push_back(static_cast<std::uint32_t>(b));
      }
      intact.push_back(static_cast<std::uint32_t>(live.size()));
      neighbor.insert(neighbor.end(), live.begin(), live.end());
      neighbor.insert(neighbor.end(), dead.begin(), dead.end());
      offset.push_back(neighbor.size());
    }
  };
  const std::size_t top = (layers - 1) * n * n, face = layers * n * n;  // A's top layer, B's bottom
  std::vector<std::pair<std::size_t, std::size_t>> broken;
  for (std::size_t a = top; a < top + n * n; ++a)
    for (std::size_t b = face; b < face + n * n && broken.size() < 6; ++b)
      if (bonded(a, b) && a % 3 == 0) broken.emplace_back(a, b);
  const std::size_t across = broken.size();
  broken.emplace_back(top + 6, top + 7);  // in A's families: k leaves i's family
  broken.emplace_back(top + 12, top - n * n + 12);
  ASSERT_GT(across, 2u);
  std::vector<std::uint64_t> off0, off1;
  std::vector<std::uint32_t> int0, nb0, int1, nb1;
  rows({}, off0, int0, nb0);
  rows(broken, off1, int1, nb1);
  const pd::ContactFamilies whole{off0, int0, nb0, {}, {}, {}, {}}, cracked{off1, int1, nb1, {}, {}, {}, {}};
  std::vector<double> moved = x;
  for (std::size_t p = face; p < N; ++p) {
    moved[3 * p] += jitter(0.02);
    moved[3 * p + 1] += jitter(0.02);
    moved[3 * p + 2] += -0.045 * kH + jitter(0.02);
  }
  std::vector<double> radius(N, kH / 2), volume(N, kV), density(N, 2300), K(N, 11.1e9), v(3 * N, 0.0);
  std::vector<std::uint8_t> surface(N, 1);
  std::vector<pd::BodyKind> kind{pd::BodyKind::rock, pd::BodyKind::cement};
  const std::vector<int> bondable{0, 1};
  const pd::ContactBodies bodies{kind, bondable};
  const pd::NormalFunction to_partner = [](const pd::NormalRequest&, std::span<double> out) {
    std::fill(out.begin(), out.end(), 0.0);
  };
  auto points = [&](const std::vector<double>& y) {
    return pd::ContactPoints{x, y, v, radius, volume, density, K, body, surface};
  };
  pd::TouchAwareContact early(frictionless(), delta, bodies, points(x));
  early.evaluate(points(x), whole, to_partner, 0);
  early.evaluate(points(moved), cracked, to_partner, 0);
  EXPECT_EQ(early.stats().searches, 1u);
  pd::TouchAwareContact late(frictionless(), delta, bodies, points(moved));
  late.evaluate(points(moved), cracked, to_partner, 0);
  ASSERT_GT(late.stats().direct_contacts, 10u);
  EXPECT_EQ(early.stats().pair_terms, late.stats().pair_terms);
  for (std::size_t c = 0; c < 3 * N; ++c) ASSERT_EQ(early.force()[c], late.force()[c]) << "component " << c;
}

TEST(Contact, RejectsBadParameters) {
  TwoPoints t;
  auto bad = [&](auto change) {
    pd::ContactOptions o;
    change(o);
    EXPECT_THROW(pd::TouchAwareContact(o, 3 * kH, t.bodies(), t.points()), geom::InputError);
  };
  bad([](pd::ContactOptions& o) { o.stiffness = 0; });
  bad([](pd::ContactOptions& o) { o.stiffness = NAN; });
  bad([](pd::ContactOptions& o) { o.friction = -0.1; });
  bad([](pd::ContactOptions& o) { o.damping_ratio = 1.0; });
  bad([](pd::ContactOptions& o) { o.contact_radius = 0.9 * kH; });  // below the touch distance h
  bad([](pd::ContactOptions& o) { o.skin = -1; });
  bad([](pd::ContactOptions& o) { o.stiffness_cap = -1; });
  t.radius[1] = 0;
  EXPECT_THROW(pd::TouchAwareContact(pd::ContactOptions{}, 3 * kH, t.bodies(), t.points()), geom::InputError);
}

// A lattice block, rotated by 0.3 rad about (1, 2, 2)/3 and translated: Nanson's formula
// carries the reference normals exactly; the centroid normal is exact where the family is
// symmetric about the normal (a face centre) and tilts within δ of edges.
TEST(SurfaceNormals, RigidRotationOfABlock) {
  const test::BodyPoints b = test::lattice_block(7, 7, 7, kH, {0, 0, 0}, -1);
  pd::Model m = test::one_body_model(b.x, kH, test::cement(3 * kH));
  m.points.surface = b.surface;
  m.points.normal = b.normal;
  pd::SolverOptions so;
  so.reorder_points = false;
  pd::Simulation sim(m, so);
  const double ax[3] = {1.0 / 3, 2.0 / 3, 2.0 / 3}, th = 0.3;
  double Rm[9];
  const double c = std::cos(th), s = std::sin(th);
  for (int r = 0; r < 3; ++r)
    for (int q = 0; q < 3; ++q) {
      const double cross[9] = {0, -ax[2], ax[1], ax[2], 0, -ax[0], -ax[1], ax[0], 0};
      Rm[3 * r + q] = (r == q ? c : 0.0) + (1 - c) * ax[r] * ax[q] + s * cross[3 * r + q];
    }
  const auto& P = sim.points();
  std::vector<double> y(P.x.size());
  for (std::size_t i = 0; i < P.size(); ++i)
    for (int r = 0; r < 3; ++r)
      y[3 * i + r] = 0.01 * (r + 1) + Rm[3 * r] * P.x[3 * i] + Rm[3 * r + 1] * P.x[3 * i + 1] + Rm[3 * r + 2] * P.x[3 * i + 2];
  // Each surface point with its whole family (one body, all bonds intact).
  const pd::Bonds& B = sim.bonds();
  std::vector<std::uint32_t> surf, nb;
  std::vector<std::uint64_t> off{0};
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.surface[i]) {
      surf.push_back(static_cast<std::uint32_t>(i));
      nb.insert(nb.end(), B.neighbor.begin() + static_cast<std::ptrdiff_t>(B.offset[i]),
                B.neighbor.begin() + static_cast<std::ptrdiff_t>(B.offset[i + 1]));
      off.push_back(nb.size());
    }
  const pd::NormalRequest request{surf, off, nb};
  std::vector<double> nn(3 * surf.size()), nc(3 * surf.size());
  pd::current_normals(P.x, y, P.volume, P.normal, pd::NormalMethod::deformed_reference, request, nn);
  pd::current_normals(P.x, y, P.volume, P.normal, pd::NormalMethod::centroid, request, nc);
  double worst_nanson = 0, worst_centroid_edge = 0;
  for (std::size_t k = 0; k < surf.size(); ++k) {
    const std::uint32_t i = surf[k];
    double rn[3];
    for (int r = 0; r < 3; ++r)
      rn[r] = Rm[3 * r] * P.normal[3 * i] + Rm[3 * r + 1] * P.normal[3 * i + 1] + Rm[3 * r + 2] * P.normal[3 * i + 2];
    for (int r = 0; r < 3; ++r) worst_nanson = std::max(worst_nanson, std::abs(nn[3 * k + r] - rn[r]));
    // Face centre of the z = 0 face: cell (3, 3, 0) = index 3 + 7·3.
    if (i == 3 + 7 * 3) {
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(nc[3 * k + r], rn[r], 1e-12);
    }
    // One row in from the edge of that face, cell (3, 1, 0) (normal −z): its family is cut
    // by the y = 0 face too, 1.5 h away, and the centroid normal tilts towards −y.
    if (i == 3 + 7 * 1) {
      double dot = 0;
      for (int r = 0; r < 3; ++r) dot += nc[3 * k + r] * rn[r];
      EXPECT_GT(std::acos(std::min(1.0, dot)), 0.1);
    }
    if (i == 0) {  // a corner: the centroid points along the diagonal, as the fixture's normal
      double dot = 0;
      for (int r = 0; r < 3; ++r) dot += nc[3 * k + r] * rn[r];
      worst_centroid_edge = std::acos(std::min(1.0, dot));
    }
  }
  EXPECT_LT(worst_nanson, 1e-12);
  EXPECT_LT(worst_centroid_edge, 1e-6);  // the fixture's corner normal is the diagonal too
}

TEST(PrescribedMotion, PointsFollowTheRampExactly) {
  pd::SpeedRamp r{2.0, 1e-6};
  EXPECT_EQ(r.velocity(0), 0.0);
  EXPECT_NEAR(r.velocity(0.5e-6), 1.0, 1e-12);
  EXPECT_NEAR(r.distance(3e-6), 2.0 * 2.5e-6, 1e-18);
  for (double t : {0.2e-6, 0.9e-6, 1.5e-6}) {
    const double e = 1e-12;
    EXPECT_NEAR((r.distance(t + e) - r.distance(t - e)) / (2 * e), r.velocity(t), 1e-6);
  }
  const pd::Model m = test::one_body_model(test::lattice_box(4, 4, 4, kH), kH, test::cement(3 * kH));
  pd::Simulation sim(m);
  std::vector<std::uint32_t> pts{0, 5, 7};
  sim.add_prescribed_motion(std::make_shared<pd::PrescribedMotion>(pts, std::array<double, 3>{0, 0, -2}, r));
  for (int s = 0; s < 300; ++s) sim.step();
  const double t = sim.state().time;
  for (std::uint32_t i : pts) {
    EXPECT_EQ(sim.state().u[3 * i + 2], -r.distance(t));
    EXPECT_EQ(sim.state().v[3 * i + 2], -r.velocity(t));
    EXPECT_EQ(sim.state().u[3 * i], 0.0);
  }
  // The others move: the prescribed points pull on them through the bonds.
  EXPECT_NE(sim.state().u[3 * 1 + 2], 0.0);
  EXPECT_THROW(sim.add_prescribed_motion(std::make_shared<pd::PrescribedMotion>(
                   std::vector<std::uint32_t>{1000}, std::array<double, 3>{0, 0, 1}, r)),
               geom::InputError);
}

// A cement cube wrapped with PD platens (cement --scheme none): the grips are the platens'
// outer layers, the reading is the axial contact force on each platen, and the sample is
// compressed.
TEST(BodyPlatens, GripsReadingAndCompression) {
  test::ScopedThreads one(1);
  pd::Model cube = test::one_body_model(test::lattice_box(6, 6, 6, kH), kH, test::cement(3 * kH));
  cube.points.surface.assign(cube.points.size(), 0);
  const test::BodyPoints b = test::lattice_block(6, 6, 6, kH, {0, 0, 0});
  cube.points.surface = b.surface;
  cube.points.normal = b.normal;
  pd::WrapOptions wo;
  wo.platen_thickness = 2 * kH;
  const pd::Model s = pd::wrap_sample(cube, wo);
  ASSERT_EQ(s.sample->platen_mode, "body");
  pd::SampleInfo rigid = *s.sample;
  rigid.platen_mode = "rigid";
  EXPECT_THROW(pd::body_platen_options(rigid), geom::InputError);

  pd::Simulation sim(s);
  pd::BodyPlatenOptions o = pd::body_platen_options(*s.sample);
  o.strain_rate = 50;
  o.ramp_time = 2e-6;
  auto contact = std::make_shared<pd::ContactForce>(sim);
  auto platens = std::make_shared<pd::BodyPlatens>(sim, o, contact);
  const auto& P = sim.points();
  for (int k = 0; k < 2; ++k) {
    const int body = k == 0 ? o.bottom_body : o.top_body;
    std::size_t n = 0;
    for (std::size_t i = 0; i < P.size(); ++i) n += P.body[i] == body;
    EXPECT_EQ(platens->grip(k).size(), n / 2);  // the outer of two layers
    for (std::uint32_t i : platens->grip(k)) EXPECT_EQ(P.body[i], body);
  }
  pd::UniaxialOptions uo;
  uo.max_strain = 1e-3;
  uo.history_every = 50;
  pd::UniaxialTest test(sim, platens, uo);
  pd::Measurement last;
  test.run([&](const pd::Measurement& m) {
    last = m;
    return true;
  });
  const auto F = contact->body_force();
  EXPECT_EQ(platens->reading().bottom_force, -F[3 * o.bottom_body + 2]);
  EXPECT_EQ(platens->reading().top_force, F[3 * o.top_body + 2]);
  EXPECT_GT(last.stress, 0.0);
  EXPECT_GT(last.contacts, 0u);
  // The top grip moved down by the approach, the bottom one stayed.
  const double d = platens->approach(sim.state().time);
  EXPECT_NEAR(last.strain, d / o.height, 1e-12);
  EXPECT_EQ(sim.state().u[3 * platens->grip(1)[0] + 2], -d);
  EXPECT_EQ(sim.state().u[3 * platens->grip(0)[0] + 2], 0.0);
}

}  // namespace
