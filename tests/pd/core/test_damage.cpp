// Critical stretch, bond breaking and damage (DESIGN §3.2, §3.3).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "../physics/pd_fixtures.hpp"
#include "geom/error.hpp"
#include "pd/critical_stretch.hpp"
#include "pd/damage.hpp"
#include "pd/simulation.hpp"

namespace {

TEST(CriticalStretch, FromEnergyReleaseRateByEquationNine) {
  // Cement (E 20 GPa, ν 0.2: K = 11.11 GPa, G = 8.333 GPa), δ = 10 mm, G₀ = 760 J/m²:
  // 3G + (3/4)⁴ (K − 5G/3) = 25e9 − 0.3164·2.778e9 = 24.121e9 Pa, s_c = sqrt(760/(24.121e9·0.01))
  // = 1.775e-3 (DESIGN §3.2: "≈ 1.8e-3").
  const pd::Material c = pd::default_material("cement");
  const double s = pd::critical_stretch_from_energy_release_rate(760, c.bulk_modulus(), c.shear_modulus(), 0.01);
  const double K = c.bulk_modulus(), G = c.shear_modulus();
  EXPECT_NEAR(s, std::sqrt(760 / ((3 * G + std::pow(0.75, 4) * (K - 5 * G / 3)) * 0.01)), 1e-15);
  EXPECT_NEAR(s, 1.775e-3, 1e-6);
  EXPECT_THROW(pd::critical_stretch_from_energy_release_rate(-1, K, G, 0.01), geom::InputError);
  EXPECT_THROW(pd::critical_stretch_from_energy_release_rate(760, K, G, std::nan("")), geom::InputError);
}

pd::Model damage_block(double s_c) {
  return test::one_body_model(test::lattice_box(6, 6, 6, 1e-3), 1e-3, test::cement(3e-3, s_c));
}

std::vector<double> stretch(const pd::Model& m, double s0) {
  std::vector<double> u(m.points.x.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = s0 * m.points.x[i];
  return u;
}

TEST(Damage, TensionOnlyAndAllOrNothingUnderUniformStretch) {
  const pd::Model m = damage_block(1e-4);
  {
    pd::Simulation sim(m);
    sim.set_displacement(stretch(m, -1e-2));  // compression 100 × s_c: nothing breaks
    sim.compute_forces();
    EXPECT_EQ(sim.broken_bonds(), 0u);
  }
  {
    pd::Simulation sim(m);
    sim.set_displacement(stretch(m, 0.9e-4));  // every bond at s = 0.9 s_c
    sim.compute_forces();
    EXPECT_EQ(sim.broken_bonds(), 0u);
    for (double phi : sim.damage()) EXPECT_EQ(phi, 0.0);
    sim.set_displacement(stretch(m, 1.1e-4));  // every bond past s_c
    sim.compute_forces();
    EXPECT_EQ(sim.broken_bonds(), sim.bonds().size() / 2);
    for (double phi : sim.damage()) EXPECT_DOUBLE_EQ(phi, 1.0);
    // Broken for good: back to zero stretch, the bonds stay broken.
    sim.set_displacement(stretch(m, 0.0));
    sim.compute_forces();
    EXPECT_EQ(sim.broken_bonds(), sim.bonds().size() / 2);
  }
  {
    pd::SolverOptions opt;
    opt.damage = false;
    pd::Simulation sim(m, opt);
    sim.set_displacement(stretch(m, 1e-2));
    sim.compute_forces();
    EXPECT_EQ(sim.broken_bonds(), 0u);
  }
}

// A random field near s_c breaks some bonds; bond (i, j) and bond (j, i) see bitwise the same
// stretch and break together, and φ = 1 − Σ intact V'/Σ V' per point.
TEST(Damage, BreaksSymmetricallyAndMeasuresTheLostVolumeFraction) {
  for (auto correction : {pd::SurfaceCorrection::none, pd::SurfaceCorrection::affine}) {
    const pd::Model m = damage_block(1e-4);
    pd::SolverOptions opt;
    opt.surface_correction = correction;
    pd::Simulation sim(m, opt);
    std::mt19937_64 rng(5);
    std::vector<double> u = stretch(m, 0.6e-4);
    for (double& v : u) v += 1e-7 * (2 * test::unit_double(rng) - 1);
    sim.set_displacement(u);
    sim.compute_forces();
    const pd::Bonds& b = sim.bonds();
    ASSERT_GT(sim.broken_bonds(), 0u);
    ASSERT_LT(sim.broken_bonds(), b.size() / 2);
    std::set<std::pair<std::size_t, std::size_t>> intact;
    for (std::size_t i = 0; i < b.points(); ++i)
      for (auto k = b.offset[i]; k < b.offset[i] + b.intact_count[i]; ++k) intact.insert({i, b.neighbor[k]});
    for (const auto& [i, j] : intact) EXPECT_TRUE(intact.count({j, i})) << i << "–" << j;
    const std::vector<double> phi = sim.damage();
    for (std::size_t i = 0; i < b.points(); ++i) {
      double all = 0, kept = 0;
      for (auto k = b.offset[i]; k < b.offset[i + 1]; ++k) {
        all += b.weight[k];
        if (b.intact(i, k)) kept += b.weight[k];
      }
      EXPECT_NEAR(phi[i], 1 - kept / all, 1e-12);
    }
    // Intact rows stay ascending in j, broken ones too (the canonical order).
    for (std::size_t i = 0; i < b.points(); ++i) {
      const auto split = b.offset[i] + b.intact_count[i];
      EXPECT_TRUE(std::is_sorted(b.neighbor.begin() + b.offset[i], b.neighbor.begin() + split));
      EXPECT_TRUE(std::is_sorted(b.neighbor.begin() + split, b.neighbor.begin() + b.offset[i + 1]));
    }
  }
}

// Rock (s_c 2.7e-4) and cement (1e-4) bodies side by side, bondable: interface bonds take the
// smaller s_c unless an interface s_c is given (DESIGN §3.3); s_c = 0 means unbreakable.
TEST(Damage, InterfaceBondsTakeTheSmallerCriticalStretch) {
  const double h = 1e-3;
  pd::Model m = test::one_body_model(test::lattice_box(8, 4, 4, h), h, test::cement(3 * h, 1e-4));
  pd::Material rock = pd::default_material("rock");
  rock.horizon = 3 * h;
  m.materials.push_back(rock);
  m.bodies.kind = {static_cast<int>(pd::BodyKind::cement), static_cast<int>(pd::BodyKind::rock)};
  m.bodies.material = {0, 1};
  m.bodies.name = {"cement", "rock"};
  m.bodies.surface.resize(2);
  m.bodies.volume_correction = {1, 1};
  for (std::size_t i = 0; i < m.points.size(); ++i) m.points.body[i] = m.points.x[3 * i] < 4 * h ? 0 : 1;
  m.sample = pd::SampleInfo{};
  m.sample->bondable_pairs = {0, 1};
  auto interface_s_c = [&](const pd::SolverOptions& opt) {
    pd::Simulation sim(m, opt);
    const pd::Bonds& b = sim.bonds();
    std::set<double> s;
    for (std::size_t i = 0; i < b.points(); ++i)
      for (auto k = b.offset[i]; k < b.offset[i + 1]; ++k)
        if (sim.points().body[i] != sim.points().body[b.neighbor[k]])
          s.insert(sim.critical_stretch_by_type()[b.type[k]]);
    return s;
  };
  pd::SolverOptions opt;
  EXPECT_EQ(interface_s_c(opt), (std::set<double>{1e-4}));
  opt.interface_critical_stretch = 5e-5;
  EXPECT_EQ(interface_s_c(opt), (std::set<double>{5e-5}));
  opt.interface_critical_stretch = 0;
  EXPECT_EQ(interface_s_c(opt), (std::set<double>{std::numeric_limits<double>::infinity()}));
  opt.interface_critical_stretch = -1;
  opt.damage = false;
  EXPECT_EQ(interface_s_c(opt), (std::set<double>{std::numeric_limits<double>::infinity()}));
  m.materials[0].critical_stretch = 0;  // unbreakable cement: the rock's s_c is the smaller
  opt.damage = true;
  EXPECT_EQ(interface_s_c(opt), (std::set<double>{2.7e-4}));
  // A sample made by cement --interface-factor carries its rule: it reaches the rock–cement
  // bonds (and only them), and a run's own value still wins.
  m.materials[0].critical_stretch = 1e-4;
  m.sample->interface_critical_stretch = 3e-5;
  EXPECT_EQ(interface_s_c(opt), (std::set<double>{3e-5}));
  {
    pd::Simulation sim(m, opt);
    const pd::Bonds& b = sim.bonds();
    std::set<double> within;
    for (std::size_t i = 0; i < b.points(); ++i)
      for (auto k = b.offset[i]; k < b.offset[i + 1]; ++k)
        if (sim.points().body[i] == sim.points().body[b.neighbor[k]])
          within.insert(sim.critical_stretch_by_type()[b.type[k]]);
    EXPECT_EQ(within, (std::set<double>{1e-4, 2.7e-4}));
  }
  opt.interface_critical_stretch = 5e-5;
  EXPECT_EQ(interface_s_c(opt), (std::set<double>{5e-5}));
}

}  // namespace
