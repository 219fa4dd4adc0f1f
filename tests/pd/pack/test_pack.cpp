// pack (libpd/include/pd/pack.hpp): the packing file's contents (/packing per DESIGN.md §2,
// the rigid transforms that carry the particles file onto the packing), the same bits on 1
// and 2 threads, and the named errors of bad input. Small, short runs; the paper-sized
// packing is tests/physics/test_pack.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "../physics/pack_fixtures.hpp"
#include "../physics/pd_fixtures.hpp"
#include "geom/error.hpp"
#include "pd/pack_placement.hpp"
#include "pd/rigid_body.hpp"

namespace {

// The first `n` rocks of the rockgen test set.
pd::Model first_rocks(std::size_t n) {
  const pd::Model all = pack_test::rockgen_particles();
  pd::Model m;
  m.info = all.info;
  m.materials = all.materials;
  for (std::size_t i = 0; i < all.points.size(); ++i) {
    const int b = all.points.body[i];
    if (static_cast<std::size_t>(b) >= n) continue;
    m.points.x.insert(m.points.x.end(), &all.points.x[3 * i], &all.points.x[3 * i] + 3);
    m.points.normal.insert(m.points.normal.end(), &all.points.normal[3 * i], &all.points.normal[3 * i] + 3);
    m.points.volume.push_back(all.points.volume[i]);
    m.points.radius.push_back(all.points.radius[i]);
    m.points.body.push_back(b);
    m.points.surface.push_back(all.points.surface[i]);
  }
  for (std::size_t b = 0; b < n; ++b) {
    m.bodies.kind.push_back(all.bodies.kind[b]);
    m.bodies.material.push_back(all.bodies.material[b]);
    m.bodies.name.push_back(all.bodies.name[b]);
    m.bodies.surface.push_back(all.bodies.surface[b]);
    m.bodies.volume_correction.push_back(all.bodies.volume_correction[b]);
  }
  return m;
}

// A short drop of 12 particles (a few hundred steps: they fall, touch the floor and each other).
pd::PackOptions short_drop() {
  pd::PackOptions o;
  o.count = 12;
  o.max_time = 0.15;
  return o;
}

}  // namespace

TEST(Pack, FileHoldsTheTransformsThatCarryTheParticles) {
  const pd::Model particles = first_rocks(4);
  const pd::PackOptions o = short_drop();
  pd::PackReport r;
  const pd::Model p = pd::pack(particles, o, &r);
  ASSERT_TRUE(p.packing.has_value());
  EXPECT_EQ(p.info.stage, pd::Stage::packing);
  const std::size_t B = p.bodies.size(), N = p.points.size();
  ASSERT_EQ(B, 12u);
  const pd::PackingInfo& k = *p.packing;
  EXPECT_EQ(k.rotation.size(), 4 * B);
  EXPECT_EQ(k.translation.size(), 3 * B);
  EXPECT_EQ(k.contact_force.size(), 3 * N);
  EXPECT_EQ(k.history.size() % 3, 0u);
  EXPECT_GE(k.history.size() / 3, 2u);
  EXPECT_EQ(k.model, "rigid");
  EXPECT_EQ(k.body_force, "gravity");
  EXPECT_DOUBLE_EQ(k.mould_diameter, 0.05);
  EXPECT_DOUBLE_EQ(k.friction, 0.5);
  EXPECT_GT(r.steps, 100u);

  // Body b is a copy of particle b mod 4: x' = R(q_b) x + t_b maps its points onto the
  // packing's, to round-off of the chained rotations (1e-9 m on 20 mm: 1e-7 relative).
  std::vector<std::vector<std::size_t>> of(4), placed(B);
  for (std::size_t i = 0; i < particles.points.size(); ++i) of[particles.points.body[i]].push_back(i);
  for (std::size_t i = 0; i < N; ++i) placed[p.points.body[i]].push_back(i);
  double worst = 0;
  for (std::size_t b = 0; b < B; ++b) {
    const auto& src = of[b % 4];
    ASSERT_EQ(src.size(), placed[b].size());
    const auto R = pd::rotation_matrix({k.rotation[4 * b], k.rotation[4 * b + 1], k.rotation[4 * b + 2], k.rotation[4 * b + 3]});
    for (std::size_t u = 0; u < src.size(); ++u) {
      const double* x = &particles.points.x[3 * src[u]];
      const double* y = &p.points.x[3 * placed[b][u]];
      for (int d = 0; d < 3; ++d) {
        const double m = R[3 * d] * x[0] + R[3 * d + 1] * x[1] + R[3 * d + 2] * x[2] + k.translation[3 * b + d];
        worst = std::max(worst, std::abs(m - y[d]));
      }
    }
    EXPECT_NE(p.bodies.name[b].find('#'), std::string::npos);
  }
  EXPECT_LT(worst, 1e-9);

  // Newton's third law between particles: the contact forces sum to the mould's reaction, so
  // their total cannot exceed the weight by much during a drop; at least some points carry
  // a force once the particles have landed.
  double total = 0;
  for (double f : k.contact_force) total += std::abs(f);
  EXPECT_GT(total, 0.0);

  // Written and read back: the same packing.
  const auto dir = test::scratch_dir("pack_file");
  pd::write_model((dir / "packing.h5").string(), p);
  const pd::Model q = pd::read_model((dir / "packing.h5").string(), {pd::Stage::packing});
  ASSERT_TRUE(q.packing.has_value());
  EXPECT_EQ(q.points.x, p.points.x);
  EXPECT_EQ(q.packing->rotation, k.rotation);
  EXPECT_EQ(q.packing->contact_force, k.contact_force);
  EXPECT_EQ(q.packing->history, k.history);
  EXPECT_DOUBLE_EQ(q.packing->rock_fraction, k.rock_fraction);
}

TEST(Pack, SameBitsOnOneAndTwoThreads) {
  // 24 rocks of ~200 surface balls: the contact's loops run in parallel (above its minimum
  // sizes); a few hundred steps with collisions and friction.
  const pd::Model particles = pack_test::rockgen_particles();
  pd::PackOptions o = short_drop();
  o.count = 24;
  o.max_time = 0.1;
  pd::Model one, two;
  {
    test::ScopedThreads t(1);
    one = pd::pack(particles, o);
  }
  {
    test::ScopedThreads t(2);
    two = pd::pack(particles, o);
  }
  ASSERT_EQ(one.points.x.size(), two.points.x.size());
  EXPECT_EQ(0, std::memcmp(one.points.x.data(), two.points.x.data(), one.points.x.size() * sizeof(double)));
  EXPECT_EQ(one.packing->contact_force, two.packing->contact_force);
  EXPECT_EQ(one.packing->history, two.packing->history);
  EXPECT_EQ(one.packing->rotation, two.packing->rotation);
}

TEST(Pack, SameBitsForAnySkin) {
  // The contact's candidate lists are supersets filtered exactly, so the skin (and with it when
  // the searches run, which balls are culled from them and which are watched between them)
  // changes the cost only: a skin of 1/4 of the default (2 mm) and 1.25× it give the same bits.
  // 16 rocks over 0.25 s: falling, landing, friction in the first layer.
  const pd::Model particles = pack_test::rockgen_particles();
  pd::PackOptions o = short_drop();
  o.count = 16;
  o.max_time = 0.25;
  o.contact.skin = 0.5e-3;
  pd::PackReport r_small, r_large;
  const pd::Model small = pd::pack(particles, o, &r_small);
  o.contact.skin = 2.5e-3;
  const pd::Model large = pd::pack(particles, o, &r_large);
  EXPECT_GT(r_small.contact_searches, 2 * r_large.contact_searches);
  ASSERT_EQ(small.points.x.size(), large.points.x.size());
  EXPECT_EQ(0, std::memcmp(small.points.x.data(), large.points.x.data(), small.points.x.size() * sizeof(double)));
  EXPECT_EQ(small.packing->contact_force, large.packing->contact_force);
  EXPECT_EQ(small.packing->history, large.packing->history);
}

TEST(Pack, NamedErrorsForBadInput) {
  const pd::Model particles = first_rocks(2);
  auto message = [&](const pd::Model& m, const pd::PackOptions& o) -> std::string {
    try {
      pd::pack(m, o);
    } catch (const geom::InputError& e) {
      return e.what();
    }
    return "";
  };
  pd::PackOptions narrow = short_drop();
  narrow.mould_diameter = 0.01;  // the rocks are 14–20 mm
  EXPECT_NE(message(particles, narrow).find("narrower than particle"), std::string::npos);
  EXPECT_NE(message(pd::Model{}, short_drop()).find("no particles"), std::string::npos);
  pd::PackOptions none = short_drop();
  none.count = 0;
  EXPECT_NE(message(particles, none).find("--count 0"), std::string::npos);
  pd::PackOptions mu = short_drop();
  mu.contact.friction = -0.1;
  EXPECT_NE(message(particles, mu).find("--friction"), std::string::npos);
}
