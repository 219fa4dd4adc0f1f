// Energy of a glancing collision between two lattice blocks, one turned against the other
// (docs/contact.md §2, "Direction"): without damping and friction the contact is elastic, so
// the kinetic energy after the blocks separate must not exceed that before. The pair force
// along the line between the touching points is central and conserves energy; along the
// surface normal n_i it is not central and, where n_i and −n_j* differ (the corner of a turned
// lattice block on a face), it does net work — the energy pump that blew up packed samples.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "contact_fixtures.hpp"
#include "pd/contact_force.hpp"
#include "pd_fixtures.hpp"

namespace {

// Rotation about x by a, then about z by b.
void turn(test::BodyPoints& bp, double a, double b, const std::array<double, 3>& c) {
  auto rot = [&](double* v, bool shift) {
    double p[3] = {v[0], v[1], v[2]};
    if (shift)
      for (int q = 0; q < 3; ++q) p[q] -= c[q];
    const double y1 = std::cos(a) * p[1] - std::sin(a) * p[2], z1 = std::sin(a) * p[1] + std::cos(a) * p[2];
    const double x2 = std::cos(b) * p[0] - std::sin(b) * y1, y2 = std::sin(b) * p[0] + std::cos(b) * y1;
    v[0] = x2, v[1] = y2, v[2] = z1;
    if (shift)
      for (int q = 0; q < 3; ++q) v[q] += c[q];
  };
  for (std::size_t i = 0; i < bp.size(); ++i) {
    rot(&bp.x[3 * i], true);
    rot(&bp.normal[3 * i], false);
  }
}

struct Bounce {
  double ke_before = 0, ke_after = 0;
  bool touched = false, separated = false;
};

Bounce bounce(pd::ContactDirection direction) {
  test::ScopedThreads one(1);
  const double h = 1e-3;
  pd::Material m = test::cement(3 * h, 0.0);
  test::ModelBuilder mb;
  mb.add(test::lattice_block(8, 8, 3, h, {-4 * h, -4 * h, -3 * h}), m, pd::BodyKind::rock);
  // A 4 × 4 × 4 block turned by 35° and 25°, its lowest point 0.05 h above the plate's face:
  // closer than touching to the plate's top points (z = −h/2, both radii h/2), as the points
  // of touching rocks in a packed sample are; the touch-free radii make them just touch.
  test::BodyPoints top = test::lattice_block(4, 4, 4, h, {-2 * h, -2 * h, 0});
  turn(top, 35 * M_PI / 180, 25 * M_PI / 180, {0, 0, 2 * h});
  double zmin = 1;
  for (std::size_t i = 0; i < top.size(); ++i) zmin = std::min(zmin, top.x[3 * i + 2]);
  for (std::size_t i = 0; i < top.size(); ++i) top.x[3 * i + 2] += -zmin + 0.05 * h;
  const int b = mb.add(top, m, pd::BodyKind::rock);
  pd::SolverOptions so;
  so.precision = pd::Precision::double_precision;
  pd::Simulation sim(mb.m, so);
  pd::ContactOptions co;
  co.damping_ratio = 0;
  co.friction = 0;
  co.direction = direction;
  auto contact = std::make_shared<pd::ContactForce>(sim, co);
  sim.add_external_force(contact);
  std::vector<double> v(mb.m.points.x.size(), 0.0);
  for (std::size_t i = 0; i < mb.m.points.size(); ++i)
    if (mb.m.points.body[i] == b) v[3 * i + 2] = -1.0;
  sim.set_velocity(v);
  Bounce r;
  r.ke_before = sim.kinetic_energy();
  int apart = 0;
  for (int s = 0; s < 40000 && apart < 2000; ++s) {
    sim.step();
    const bool touching = contact->model().stats().direct_contacts > 0;
    r.touched = r.touched || touching;
    apart = r.touched && !touching ? apart + 1 : 0;
  }
  r.separated = apart >= 2000;
  r.ke_after = sim.kinetic_energy();
  return r;
}

TEST(ContactEnergy, CentreLineForceCreatesNoEnergyInAGlancingImpact) {
  const Bounce r = bounce(pd::ContactDirection::centre_line);
  ASSERT_TRUE(r.touched);
  ASSERT_TRUE(r.separated) << "the blocks did not separate";
  // Elastic contact and undamped PD bodies: what the impact puts into vibration is not lost,
  // so the total kinetic energy is at most the initial one (2 % for the explicit step's
  // energy error, ~1e-4 in tests/physics/test_energy_conservation.cpp, and the contact's
  // discrete force changes between steps).
  EXPECT_LT(r.ke_after / r.ke_before, 1.02);
}

// Why surface_normal is not the default: in the same impact it creates energy (measured
// 2026-12-12: KE after/before 3.57, centre line 0.89). Should it stop doing so, the option's
// warning in contact.hpp and docs/contact.md is out of date.
TEST(ContactEnergy, SurfaceNormalForcePumpsEnergyInTheSameImpact) {
  const Bounce r = bounce(pd::ContactDirection::surface_normal);
  ASSERT_TRUE(r.touched);
  EXPECT_GT(r.ke_after / r.ke_before, 1.5);
}

}  // namespace
