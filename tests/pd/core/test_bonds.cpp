// Neighbour search and the bond rules of DESIGN §3.3.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "../physics/pd_fixtures.hpp"
#include "geom/error.hpp"
#include "pd/bonds.hpp"
#include "pd/neighbors.hpp"

namespace {

std::set<std::pair<std::uint32_t, std::uint32_t>> as_set(const pd::NeighborList& nl) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> s;
  for (std::size_t i = 0; i + 1 < nl.offset.size(); ++i)
    for (auto k = nl.offset[i]; k < nl.offset[i + 1]; ++k) s.insert({static_cast<std::uint32_t>(i), nl.neighbor[k]});
  return s;
}

TEST(Neighbors, MatchBruteForceAreSymmetricSortedAndThreadIndependent) {
  std::mt19937_64 rng(7);
  std::vector<double> x(3 * 600);
  for (double& v : x) v = test::unit_double(rng);
  const double r = 0.15;
  // Keep a deterministic subset, to check that the filter applies to both directions.
  const pd::PairFilter keep = [](std::uint32_t i, std::uint32_t j, double) { return (i + j) % 3 != 0; };
  pd::NeighborList nl1, nl2;
  {
    test::ScopedThreads t(1);
    nl1 = pd::find_neighbors(x, r, keep);
  }
  {
    test::ScopedThreads t(2);
    nl2 = pd::find_neighbors(x, r, keep);
  }
  EXPECT_EQ(nl1.offset, nl2.offset);
  EXPECT_EQ(nl1.neighbor, nl2.neighbor);
  std::set<std::pair<std::uint32_t, std::uint32_t>> brute;
  for (std::uint32_t i = 0; i < 600; ++i)
    for (std::uint32_t j = 0; j < 600; ++j) {
      if (i == j || (i + j) % 3 == 0) continue;
      const double d = std::hypot(x[3 * j] - x[3 * i], x[3 * j + 1] - x[3 * i + 1], x[3 * j + 2] - x[3 * i + 2]);
      if (d <= r) brute.insert({i, j});
    }
  EXPECT_EQ(as_set(nl1), brute);
  for (std::size_t i = 0; i < 600; ++i)
    EXPECT_TRUE(std::is_sorted(nl1.neighbor.begin() + nl1.offset[i], nl1.neighbor.begin() + nl1.offset[i + 1]));
}

TEST(Neighbors, RejectBadInput) {
  std::vector<double> x{0, 0, 0, 1, 1};
  EXPECT_THROW(pd::find_neighbors(x, 1.0), geom::InputError);
  x = {0, 0, 0, std::nan(""), 0, 0};
  EXPECT_THROW(pd::find_neighbors(x, 1.0), geom::InputError);
  x = {0, 0, 0, 1, 0, 0};
  EXPECT_THROW(pd::find_neighbors(x, -1.0), geom::InputError);
}

// Five bodies in slabs of two lattice layers along x (h = 1, δ = 3): rock, cement, rock,
// platen, cement. Neighbouring slabs lie within the horizon of each other.
struct Slabs {
  std::vector<double> x, volume;
  std::vector<int> body;
  std::vector<pd::BodyKind> kind{pd::BodyKind::rock, pd::BodyKind::cement, pd::BodyKind::rock,
                                 pd::BodyKind::platen, pd::BodyKind::cement};
  Slabs() {
    x = test::lattice_box(10, 3, 3, 1.0);
    volume.assign(x.size() / 3, 1.0);
    for (std::size_t i = 0; i < volume.size(); ++i) body.push_back(static_cast<int>(x[3 * i] / 2.0));
  }
  pd::BondInput input(const std::vector<int>& pairs) const { return {x, volume, body, kind, pairs}; }
};

TEST(Bonds, FollowTheBodyRules) {
  const Slabs s;
  const std::vector<int> pairs{0, 1, 1, 2};  // rock 0 – cement 1 – rock 2
  pd::BondOptions opt;
  opt.horizon = 3.0;
  // Veto a deterministic subset of the pairs (a stand-in for the "segment in solid" query).
  const pd::BondFilter allow = [](std::size_t i, std::size_t j) { return (i * 7 + j) % 5 != 0; };
  const pd::Bonds b = pd::build_bonds(s.input(pairs), opt, allow);
  ASSERT_EQ(b.points(), s.volume.size());
  std::set<std::pair<std::size_t, std::size_t>> bonded;
  for (std::size_t i = 0; i < b.points(); ++i)
    for (auto k = b.offset[i]; k < b.offset[i + 1]; ++k) bonded.insert({i, b.neighbor[k]});
  const std::size_t N = s.volume.size();
  std::size_t cross = 0;
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = 0; j < N; ++j) {
      if (i == j) continue;
      const double d = std::hypot(s.x[3 * j] - s.x[3 * i], s.x[3 * j + 1] - s.x[3 * i + 1], s.x[3 * j + 2] - s.x[3 * i + 2]);
      const int bi = s.body[i], bj = s.body[j];
      const bool pair_ok = bi == bj || (std::min(bi, bj) == 0 && std::max(bi, bj) == 1) ||
                           (std::min(bi, bj) == 1 && std::max(bi, bj) == 2);
      const bool vetoed = (std::min(i, j) * 7 + std::max(i, j)) % 5 == 0;
      const bool expect = d < 3.5 && pair_ok && !vetoed;  // partial-volume cutoff δ + h/2
      EXPECT_EQ(bonded.count({i, j}) == 1, expect) << i << "–" << j << " bodies " << bi << "," << bj;
      if (expect && bi != bj) ++cross;
    }
  EXPECT_GT(cross, 0u);  // the rock–cement bonds exist
  for (std::size_t i = 0; i < N; ++i) EXPECT_EQ(b.intact_count[i], b.offset[i + 1] - b.offset[i]);
}

TEST(Bonds, PartialVolumeWeightsAndInfluence) {
  const Slabs s;
  pd::BondOptions opt;
  opt.horizon = 3.0;
  for (pd::Influence w : {pd::Influence::unit, pd::Influence::inverse_length}) {
    for (bool partial : {true, false}) {
      opt.influence = w;
      opt.partial_volumes = partial;
      const pd::Bonds b = pd::build_bonds(s.input({}), opt);
      for (std::size_t i = 0; i < b.points(); ++i)
        for (auto k = b.offset[i]; k < b.offset[i + 1]; ++k) {
          const std::size_t j = b.neighbor[k];
          const double d = std::hypot(s.x[3 * j] - s.x[3 * i], s.x[3 * j + 1] - s.x[3 * i + 1], s.x[3 * j + 2] - s.x[3 * i + 2]);
          // β = (δ + h/2 − |ξ|)/h capped at 1 (DESIGN §3.1): 0.5 at |ξ| = δ, 0.036 at √12.
          const double beta = partial ? std::min(1.0, 3.5 - d) : 1.0;
          const double omega = w == pd::Influence::unit ? 1.0 : 3.0 / d;
          EXPECT_FLOAT_EQ(b.xi_len[k], static_cast<float>(d));
          EXPECT_FLOAT_EQ(b.weight[k], static_cast<float>(omega * beta));
          EXPECT_LT(d, partial ? 3.5 : 3.0 + 1e-12);
          EXPECT_EQ(s.body[i], s.body[j]);  // no bondable pairs given
        }
    }
  }
  static_assert(pd::Bonds::bytes_per_bond == 13, "neighbor 4 + |ξ| 4 + weight 4 + type 1");
}

TEST(Bonds, RejectForbiddenPairsAndBadHorizon) {
  const Slabs s;
  pd::BondOptions opt;
  opt.horizon = 3.0;
  auto message = [&](const std::vector<int>& pairs, double horizon) {
    opt.horizon = horizon;
    try {
      pd::build_bonds(s.input(pairs), opt);
    } catch (const geom::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({0, 2}, 3.0).find("rock"), std::string::npos);     // two rocks
  EXPECT_NE(message({3, 4}, 3.0).find("platen"), std::string::npos);   // a platen
  EXPECT_NE(message({1, 1}, 3.0).find("twice"), std::string::npos);
  EXPECT_NE(message({1, 9}, 3.0).find("outside"), std::string::npos);
  EXPECT_NE(message({}, 0.9).find("point spacing"), std::string::npos);  // δ < h
  EXPECT_NE(message({}, std::nan("")).find("horizon"), std::string::npos);
  Slabs dup;
  dup.x[3] = dup.x[0];
  dup.x[4] = dup.x[1];
  dup.x[5] = dup.x[2];
  opt.horizon = 3.0;
  try {
    pd::build_bonds(dup.input({}), opt);
    FAIL() << "coincident points accepted";
  } catch (const geom::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("coincide"), std::string::npos) << e.what();
  }
}

}  // namespace
