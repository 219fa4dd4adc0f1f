#include <gtest/gtest.h>

#include "pd/bonds.hpp"
#include "pd/solid_bond_filter.hpp"

namespace {

/// Closed, outward box [lo, hi].
geom::Mesh box_mesh(const double lo[3], const double hi[3]) {
  geom::Mesh m;
  for (int k = 0; k < 8; ++k)
    m.V.insert(m.V.end(), {k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]});
  m.F = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
         2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  return m;
}

/// Two cement boxes along x, [0, 10] and [10 + gap, 20 + gap] mm, lattice points h = 1 mm,
/// declared bondable: with a gap the segment test must keep bonds from crossing the void.
pd::Model two_boxes(double gap) {
  pd::Model m;
  m.info.stage = pd::Stage::sample;
  m.materials = {pd::default_material("cement")};
  m.materials[0].horizon = 3e-3;
  const double h = 1e-3;
  for (int b = 0; b < 2; ++b) {
    const double x0 = b * (10e-3 + gap);
    const double lo[3] = {x0, 0, 0}, hi[3] = {x0 + 10e-3, 4e-3, 4e-3};
    m.bodies.kind.push_back(1);
    m.bodies.material.push_back(0);
    m.bodies.name.push_back("box" + std::to_string(b));
    m.bodies.surface.push_back(box_mesh(lo, hi));
    m.bodies.volume_correction.push_back(1.0);
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k) {
          m.points.x.insert(m.points.x.end(), {x0 + (i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h});
          m.points.volume.push_back(h * h * h);
          m.points.radius.push_back(h / 2);
          m.points.body.push_back(b);
          m.points.surface.push_back(0);
          m.points.normal.insert(m.points.normal.end(), {0, 0, 0});
        }
  }
  m.sample = pd::SampleInfo{};
  m.sample->bondable_pairs = {0, 1};
  return m;
}

std::size_t cross_bonds(const pd::Model& m, bool filter) {
  std::vector<pd::BodyKind> kinds = {pd::BodyKind::cement, pd::BodyKind::cement};
  pd::BondInput in{m.points.x, m.points.volume, m.points.body, kinds, m.sample->bondable_pairs};
  pd::BondOptions opt;
  opt.horizon = 3e-3;
  pd::Bonds b = pd::build_bonds(in, opt, filter ? pd::solid_bond_filter(m, 3e-3) : pd::BondFilter{});
  std::size_t n = 0;
  for (std::size_t i = 0; i < b.points(); ++i)
    for (std::uint64_t k = b.offset[i]; k < b.offset[i + 1]; ++k)
      n += m.points.body[i] != m.points.body[b.neighbor[k]];
  return n;
}

}  // namespace

// DESIGN §3.3: no bond through void. Two bondable bodies 1 mm apart (the horizon is 3 mm, so
// bonds would reach across) get no bond between them; touching (shared face) they do, and the
// filter keeps every one of them (the segment stays in solid across the shared face).
TEST(SolidBondFilter, NoBondAcrossVoidButAcrossASharedFace) {
  const auto apart = two_boxes(1e-3);
  EXPECT_GT(cross_bonds(apart, false), 0u);
  EXPECT_EQ(cross_bonds(apart, true), 0u);
  const auto touching = two_boxes(0.0);
  const std::size_t all = cross_bonds(touching, false);
  EXPECT_GT(all, 0u);
  EXPECT_EQ(cross_bonds(touching, true), all);
}
