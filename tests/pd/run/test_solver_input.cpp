// Bad parameters are refused with a message that names the value (issue item 6).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "../physics/pd_fixtures.hpp"
#include "geom/error.hpp"
#include "test_support.hpp"
#include "pd/simulation.hpp"

namespace {

pd::Model good_model() {
  return test::one_body_model(test::lattice_box(4, 4, 4, 1e-3), 1e-3, test::cement(3e-3));
}

TEST(SolverInput, BadParametersNameTheProblem) {
  struct Case {
    std::function<void(pd::Model&, pd::SolverOptions&)> change;
    std::string expect;  // a phrase the message must contain
  };
  const Case cases[] = {
      {[](pd::Model& m, pd::SolverOptions&) { m.materials[0].youngs_modulus = std::nan(""); }, "Young's modulus"},
      {[](pd::Model& m, pd::SolverOptions&) { m.materials[0].youngs_modulus = -20e9; }, "Young's modulus"},
      {[](pd::Model& m, pd::SolverOptions&) { m.materials[0].poisson_ratio = 0.5; }, "Poisson's ratio 0.5"},
      {[](pd::Model& m, pd::SolverOptions&) { m.materials[0].poisson_ratio = 0.7; }, "Poisson's ratio"},
      {[](pd::Model& m, pd::SolverOptions&) { m.materials[0].poisson_ratio = -1; }, "Poisson's ratio"},
      {[](pd::Model& m, pd::SolverOptions&) { m.materials[0].density = 0; }, "density"},
      {[](pd::Model& m, pd::SolverOptions&) { m.materials[0].critical_stretch = -1e-4; }, "critical stretch"},
      {[](pd::Model& m, pd::SolverOptions&) { m.materials[0].horizon = 0.5e-3; }, "point spacing"},
      {[](pd::Model& m, pd::SolverOptions&) { m.materials[0].horizon = std::nan(""); }, "horizon"},
      {[](pd::Model&, pd::SolverOptions& o) { o.horizon = 0.9e-3; }, "point spacing"},
      {[](pd::Model& m, pd::SolverOptions&) { m.points.x[4] = std::nan(""); }, "non-finite"},
      {[](pd::Model& m, pd::SolverOptions&) { m.points.volume[3] = -1; }, "volume"},
      {[](pd::Model&, pd::SolverOptions& o) { o.safety_factor = 1.5; }, "safety factor"},
      {[](pd::Model&, pd::SolverOptions& o) { o.time_step = -1; }, "time step"},
      {[](pd::Model&, pd::SolverOptions& o) {
         o.mass_scaling.enabled = true;
         o.mass_scaling.time_step = -1e-7;
       }, "mass-scaling target"},
      {[](pd::Model&, pd::SolverOptions& o) {
         o.mass_scaling.enabled = true;
         o.mass_scaling.max_added_mass = 0;
       }, "cap on the added mass"},
      {[](pd::Model&, pd::SolverOptions& o) {
         o.mass_scaling.enabled = true;
         o.mass_scaling.safety_factor = 1.2;
       }, "mass-scaled points' safety factor"},
      {[](pd::Model&, pd::SolverOptions& o) {
         o.mass_scaling.enabled = true;
         o.time_step = 1e-8;
       }, "mass scaling sets"},
      {[](pd::Model& m, pd::SolverOptions&) {
         pd::Material other = m.materials[0];
         other.name = "cement2";
         other.horizon = 4e-3;
         m.materials.push_back(other);
         m.bodies.kind.push_back(1);
         m.bodies.material.push_back(1);
         m.bodies.name.push_back("b");
         m.bodies.surface.emplace_back();
         m.bodies.volume_correction.push_back(1);
       }, "different horizons"},
      {[](pd::Model& m, pd::SolverOptions&) {
         m.bodies.kind = {0};  // rock
         m.sample = pd::SampleInfo{};
         m.sample->bondable_pairs = {0, 0};
       }, "twice"},
  };
  for (const Case& c : cases) {
    pd::Model m = good_model();
    pd::SolverOptions o;
    c.change(m, o);
    const std::string msg = test::input_error_of([&] { pd::Simulation sim(m, o); });
    EXPECT_NE(msg.find(c.expect), std::string::npos) << "expected '" << c.expect << "', got '" << msg << "'";
  }
  EXPECT_EQ(test::input_error_of([] { pd::Simulation sim(good_model()); }), "");
}

// A target step whose static springs need more mass than the cap: refused before the first
// step, with the share it would take; the same target under a cap that covers it runs.
TEST(SolverInput, MassScalingBeyondItsCapIsRefused) {
  pd::SolverOptions o;
  // Plain LPS: its points' own stable steps are nearly uniform, so the closed form below holds
  // for the stiffest point; under the affine correction the block's surface points step lower
  // and a 1.2× target needs 128 % more mass.
  o.surface_correction = pd::SurfaceCorrection::none;
  o.mass_scaling.enabled = true;
  o.mass_scaling.time_step = 1e-6;  // ~10× the bonds' stable step: every point needs ~100× its mass
  pd::Simulation capped(good_model(), o);
  const std::string msg = test::input_error_of([&] { capped.time_step(); });
  EXPECT_NE(msg.find("heavier in all (the cap is 30 %)"), std::string::npos) << msg;
  o.mass_scaling.max_added_mass = 1;
  pd::SolverOptions plain;
  plain.surface_correction = o.surface_correction;
  o.mass_scaling.time_step = 1.2 * o.safety_factor * pd::Simulation(good_model(), plain).bonds_only_time_step();
  pd::Simulation sim(good_model(), o);
  EXPECT_EQ(sim.time_step(), o.mass_scaling.time_step);
  EXPECT_GT(sim.mass_scaled_points(), 0u);
  // The points that needed it step at s_m = 0.5 of their own stable step, ρ' = ½ k (Δt/s_m)²:
  // the stiffest point (the one that sets the bonds' step) is (1.2 × 0.7/0.5)² = 2.8224× heavier.
  double most = 0;
  for (std::size_t i = 0; i < sim.points().size(); ++i)
    most = std::max(most, sim.inertia()[i] / sim.points().density[i]);
  EXPECT_NEAR(most, 2.8224, 1e-12);
  EXPECT_GT(sim.added_mass(), 0.0);
}

}  // namespace
