// The paper's eq. 13 read term by term (the `indirect` distribution, a library option until
// issue 20 moved it here, docs/contact.md §2), against the library's direct distribution:
// each term F_kj = ½ c Δ_i V_k V_j/|y_k − y_j| of a direct contact (i, j*) acts on its own
// pair (k, j), k ∈ {i} ∪ H_i, j ∈ L_i ∩ L_k, instead of the sum acting on (i, j*). The two
// put the same force on each body; the indirect one spreads it over the family. Only for
// comparison: its stiffness is not symmetric (an indirect point feels i's overlap, i nothing
// of its), and a block on a plate has a divergent mode with it (docs/contact.md §2).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../physics/contact_fixtures.hpp"
#include "pd/contact.hpp"

namespace {

using test::kH;

double dist(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// Two lattice blocks, B (3 × 3 × 2) on A (4 × 4 × 2), shifted by 0.1 h along x and y (no
// symmetry hides a term) and lowered until each of B's bottom points is 1 % of h into touch
// with the point of A below it; families within δ = 3h, all bonds intact.
struct Blocks {
  std::vector<double> x, y, v, radius, volume, density, K;
  std::vector<int> body;
  std::vector<std::uint8_t> surface;
  std::vector<pd::BodyKind> kind{pd::BodyKind::rock, pd::BodyKind::rock};
  std::vector<std::uint64_t> offset{0};
  std::vector<std::uint32_t> intact, neighbor;

  Blocks() {
    const test::BodyPoints a = test::lattice_block(4, 4, 2, kH, {0, 0, 0});
    const test::BodyPoints b = test::lattice_block(3, 3, 2, kH, {0.1 * kH, 0.1 * kH, 1.98 * kH});
    for (const auto* p : {&a, &b}) {
      x.insert(x.end(), p->x.begin(), p->x.end());
      radius.insert(radius.end(), p->radius.begin(), p->radius.end());
      volume.insert(volume.end(), p->volume.begin(), p->volume.end());
      surface.insert(surface.end(), p->surface.begin(), p->surface.end());
      body.insert(body.end(), p->size(), p == &a ? 0 : 1);
    }
    const std::size_t n = volume.size();
    y = x;
    v.assign(3 * n, 0.0);
    density.assign(n, 2300);
    K.assign(n, 11.1e9);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j)
        if (j != i && body[j] == body[i] && dist(&x[3 * i], &x[3 * j]) <= 3 * kH)
          neighbor.push_back(static_cast<std::uint32_t>(j));
      offset.push_back(neighbor.size());
      intact.push_back(static_cast<std::uint32_t>(offset[i + 1] - offset[i]));
    }
  }
  std::size_t size() const { return volume.size(); }
  pd::ContactPoints points() const { return {x, y, v, radius, volume, density, K, body, surface}; }
  pd::ContactFamilies families() const { return {offset, intact, neighbor, {}, {}, {}, {}}; }
};

// The indirect distribution of the library's contacts (centre-line normals, no damping, no
// friction): #N×3 forces, and each contact's Σ_kj F_kj.
struct Indirect {
  std::vector<double> force;
  std::vector<double> normal_force;
};

Indirect indirect(const Blocks& s, const pd::TouchAwareContact& c) {
  Indirect out{std::vector<double>(3 * s.size(), 0.0), {}};
  const double rc = c.contact_radius();
  for (const pd::DirectContact& dc : c.contacts()) {
    const std::uint32_t i = dc.point;
    const double* yi = &s.y[3 * i];
    const double d = dist(yi, &s.y[3 * dc.partner]);
    const double delta = (s.radius[i] + s.radius[dc.partner] - d) / d;  // eq. 11
    double n[3];
    for (int q = 0; q < 3; ++q) n[q] = (s.y[3 * dc.partner + q] - yi[q]) / d;
    std::vector<std::uint32_t> ks{i};
    for (std::uint64_t e = s.offset[i]; e < s.offset[i] + s.intact[i]; ++e) ks.push_back(s.neighbor[e]);
    double total = 0;
    for (std::uint32_t k : ks)
      for (std::uint32_t j = 0; j < s.size(); ++j) {
        if (s.body[j] != dc.body || !(dist(yi, &s.y[3 * j]) < rc)) continue;
        const double r = dist(&s.y[3 * k], &s.y[3 * j]);
        if (!(r < rc)) continue;
        const double F = 0.5 * c.c() * delta * s.volume[k] * s.volume[j] / r;  // eq. 13
        for (int q = 0; q < 3; ++q) {
          out.force[3 * k + q] -= F * n[q];
          out.force[3 * j + q] += F * n[q];
        }
        total += F;
      }
    out.normal_force.push_back(total);
  }
  return out;
}

TEST(IndirectContact, SameForceOnEachBodyAsTheDirectPairSpreadOverTheFamily) {
  Blocks s;
  pd::ContactOptions o;
  o.friction = 0;
  o.damping_ratio = 0;
  pd::TouchAwareContact c(o, 3 * kH, {s.kind, {}}, s.points());
  c.evaluate(s.points(), s.families(), {}, 1e-9);
  ASSERT_GE(c.contacts().size(), 18u);  // B's 9 bottom points on A, and A's under them on B
  const Indirect ind = indirect(s, c);
  // Each contact's terms sum to the direct pair's N = ½ c Δ_i S (summation order only).
  for (std::size_t k = 0; k < c.contacts().size(); ++k)
    EXPECT_NEAR(ind.normal_force[k], c.contacts()[k].normal_force, 1e-12 * c.contacts()[k].normal_force);
  // Both distributions: the same force on each body, opposite on the two bodies.
  for (int b = 0; b < 2; ++b) {
    double sum[3] = {0, 0, 0};
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.body[i] == b)
        for (int q = 0; q < 3; ++q) sum[q] += ind.force[3 * i + q];
    const double scale = std::abs(c.body_force()[3 * b + 2]);
    ASSERT_GT(scale, 0.0);
    for (int q = 0; q < 3; ++q) EXPECT_NEAR(sum[q], c.body_force()[3 * b + q], 1e-12 * scale);
    EXPECT_NEAR(c.body_force()[3 * b + 2], -c.body_force()[3 * (1 - b) + 2], 1e-12 * scale);
  }
  // The indirect one loads points that are no direct pair's, pushing A down and B up there.
  std::size_t direct_loaded = 0, indirect_loaded = 0, beyond_pairs = 0;
  std::vector<std::uint8_t> paired(s.size(), 0);
  for (const pd::DirectContact& dc : c.contacts()) paired[dc.point] = paired[dc.partner] = 1;
  for (std::size_t i = 0; i < s.size(); ++i) {
    direct_loaded += c.force()[3 * i + 2] != 0;
    indirect_loaded += ind.force[3 * i + 2] != 0;
    if (!paired[i] && ind.force[3 * i + 2] != 0) {
      ++beyond_pairs;
      EXPECT_EQ(ind.force[3 * i + 2] < 0, s.body[i] == 0) << "point " << i;
    }
  }
  EXPECT_GT(beyond_pairs, 0u);
  EXPECT_GT(indirect_loaded, direct_loaded);
}

}  // namespace
