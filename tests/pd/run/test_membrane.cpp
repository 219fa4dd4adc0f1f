// The triaxial membrane's points and areas (pd/membrane.hpp, DESIGN §3.5): the rim of the
// sample's cylinder only, whatever /points/surface flags inside it; no load on debris; areas
// ∝ V with the virial Σ A N·r⊥ = 2V.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "../physics/pd_fixtures.hpp"
#include "geom/error.hpp"
#include "pd/membrane.hpp"
#include "pd/simulation.hpp"

namespace {

constexpr double kD = 0.02, kH = 0.02, kSpacing = 2e-3;

// The lattice cylinder with every point flagged surface (as a CGM sample flags each grain's
// surface, inside it too), plus one loose point of its own body at the rim, out of bond reach
// of the rest (a grain's sliver cut to one point).
pd::Model flagged_cylinder() {
  pd::Model m = test::cylinder_sample(kD, kH, kSpacing, test::cement(3 * kSpacing));
  std::fill(m.points.surface.begin(), m.points.surface.end(), 1);
  for (std::size_t i = 0; i < m.points.size(); ++i) m.points.normal[3 * i + 2] = 1;  // any non-radial normal
  m.bodies.kind.push_back(static_cast<int>(pd::BodyKind::rock));
  m.bodies.material.push_back(0);
  m.bodies.name.push_back("sliver");
  m.bodies.surface.emplace_back();
  m.bodies.volume_correction.push_back(1.0);
  m.points.x.insert(m.points.x.end(), {0.5 * kD - 0.25 * kSpacing, 0, 0.5 * kH});
  m.points.volume.push_back(0.25 * kSpacing * kSpacing * kSpacing);
  m.points.radius.push_back(0.5 * kSpacing);
  m.points.body.push_back(1);
  m.points.surface.push_back(1);
  m.points.normal.insert(m.points.normal.end(), {1, 0, 0});
  return m;
}

pd::MembraneOptions rim_options(const pd::Model& m) {
  pd::MembraneOptions mo;
  mo.pressure = 1e6;
  mo.radius = 0.5 * kD;
  mo.centre = m.sample->center;
  return mo;
}

// Exact by construction: the selection is a comparison of r⊥ with R − h, and the calibration
// a sum (tolerance: rounding of the sum, 1e-12).
TEST(Membrane, LoadsTheRimOnlyAndNotDebris) {
  pd::Model m = flagged_cylinder();
  pd::SolverOptions opt;
  opt.damage = false;
  const pd::Simulation sim(m, opt);
  const pd::Membrane membrane(sim, rim_options(m));
  const pd::SolverPoints& P = sim.points();
  const std::size_t N = P.size();
  std::size_t rim = 0;
  double volume = 0;
  for (std::size_t i = 0; i < N; ++i) {
    if (P.body[i] != 0) continue;
    volume += P.volume[i];
    rim += std::hypot(P.x[3 * i], P.x[3 * i + 1]) >= 0.5 * kD - kSpacing ? 1 : 0;
  }
  ASSERT_GT(rim, 0u);
  EXPECT_EQ(membrane.points().size(), rim);  // the bonded rim, all of it, and nothing else
  double virial = 0;
  for (std::size_t k = 0; k < membrane.points().size(); ++k) {
    const std::uint32_t i = membrane.points()[k];
    EXPECT_EQ(P.body[i], 0) << "the loose sliver point is loaded";
    EXPECT_GE(std::hypot(P.x[3 * i], P.x[3 * i + 1]), 0.5 * kD - kSpacing);
    virial += membrane.areas()[k] * std::hypot(P.x[3 * i], P.x[3 * i + 1]);
    EXPECT_NEAR(membrane.areas()[k] / P.volume[i], membrane.areas()[0] / P.volume[membrane.points()[0]],
                1e-12 * membrane.areas()[0] / P.volume[membrane.points()[0]]);  // A ∝ V
  }
  // The virial with the centre on the lattice's axis; the sliver's own volume counts in V.
  volume += 0.25 * kSpacing * kSpacing * kSpacing;
  EXPECT_NEAR(virial, 2 * volume, 1e-12 * 2 * volume);
}

// The sleeve spans pores: a rim point moved inward by more than h/4 carries no load, one moved
// by less does (exact: a comparison of u·N with h/4).
TEST(Membrane, UnloadsAPointPressedIntoAPore) {
  pd::Model m = flagged_cylinder();
  pd::SolverOptions opt;
  opt.damage = false;
  opt.reorder_points = false;  // internal order = input order, for set_displacement
  pd::Simulation sim(m, opt);
  pd::Membrane membrane(sim, rim_options(m));
  const pd::SolverPoints& P = sim.points();
  const std::uint32_t deep = membrane.points()[0], shallow = membrane.points()[1];
  const auto force_on = [&](double depth_deep, double depth_shallow) {
    std::vector<double> u(3 * P.size(), 0.0);
    for (const auto& [i, depth] : {std::pair{deep, depth_deep}, {shallow, depth_shallow}}) {
      const double r = std::hypot(P.x[3 * i], P.x[3 * i + 1]);
      u[3 * i] = -depth * kSpacing * P.x[3 * i] / r;
      u[3 * i + 1] = -depth * kSpacing * P.x[3 * i + 1] / r;
    }
    sim.set_displacement(u);
    std::vector<double> f(3 * P.size(), 0.0);
    membrane.add_forces(sim, pd::ForceEvaluation{1.0, 0.0}, f);
    return std::array<double, 2>{std::hypot(f[3 * deep], f[3 * deep + 1], f[3 * deep + 2]),
                                 std::hypot(f[3 * shallow], f[3 * shallow + 1], f[3 * shallow + 2])};
  };
  const auto a = force_on(0.3, 0.2);
  EXPECT_EQ(a[0], 0.0) << "a point 0.3 h inside is still pressed";
  EXPECT_GT(a[1], 0.0) << "a point 0.2 h inside is not pressed";
  const auto b = force_on(0.0, 0.0);
  EXPECT_GT(b[0], 0.0);
}

TEST(Membrane, RefusesACylinderWithoutPoints) {
  pd::Model m = flagged_cylinder();
  pd::SolverOptions opt;
  opt.damage = false;
  const pd::Simulation sim(m, opt);
  pd::MembraneOptions mo = rim_options(m);
  mo.radius = 10 * kD;  // far outside the sample: no point within a spacing
  EXPECT_THROW(pd::Membrane(sim, mo), geom::InputError);
  mo.radius = -1;
  EXPECT_THROW(pd::Membrane(sim, mo), geom::InputError);
}

}  // namespace
