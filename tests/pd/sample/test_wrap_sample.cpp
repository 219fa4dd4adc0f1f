#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "geom/cylinder_mesh.hpp"
#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "pd/wrap_sample.hpp"

namespace {

/// Lattice cylinder of radius R and height H (spacing h) as one rock body with its surface.
pd::Model lattice_cylinder(double R, double H, double h) {
  pd::Model m;
  m.info.stage = pd::Stage::particles;
  m.materials = {pd::default_material("rock")};
  m.bodies.kind = {0};
  m.bodies.material = {0};
  m.bodies.name = {"cyl"};
  m.bodies.surface = {geom::cylinder_mesh({0, 0, 0}, R, H, 128)};
  m.bodies.volume_correction = {1.0};
  const int n = static_cast<int>(std::ceil(R / h));
  for (int k = 0; k < static_cast<int>(std::lround(H / h)); ++k)
    for (int j = -n; j < n; ++j)
      for (int i = -n; i < n; ++i) {
        double x = (i + 0.5) * h, y = (j + 0.5) * h, z = (k + 0.5) * h;
        if (std::hypot(x, y) > R - 0.5 * h) continue;
        m.points.x.insert(m.points.x.end(), {x, y, z});
        m.points.volume.push_back(h * h * h);
        m.points.radius.push_back(h / 2);
        m.points.body.push_back(0);
        m.points.surface.push_back(0);
        m.points.normal.insert(m.points.normal.end(), {0, 0, 0});
      }
  return m;
}

}  // namespace

TEST(WrapSample, RigidPlatensTouchTheSampleEnds) {
  auto in = lattice_cylinder(0.025, 0.1, 0.005);
  pd::WrapOptions opt;
  opt.platen_mode = "rigid";
  auto s = pd::wrap_sample(in, opt);
  ASSERT_TRUE(s.sample);
  EXPECT_EQ(s.info.stage, pd::Stage::sample);
  // The surface mesh is exact at its vertices: D = 50 mm, H0 = 100 mm.
  EXPECT_NEAR(s.sample->diameter, 0.05, 1e-12);
  EXPECT_NEAR(s.sample->height, 0.1, 1e-12);
  EXPECT_NEAR(s.sample->platen_bottom, 0.0, 1e-12);
  EXPECT_NEAR(s.sample->platen_top, 0.1, 1e-12);
  EXPECT_EQ(s.points.size(), in.points.size());
  EXPECT_EQ(s.sample->platen_mode, "rigid");
}

TEST(WrapSample, BodyPlatensAreDiscsOfThePlatenMaterial) {
  auto in = lattice_cylinder(0.025, 0.1, 0.005);
  pd::WrapOptions opt;  // body platens, 10 mm thick, 1.2 D
  auto s = pd::wrap_sample(in, opt);
  ASSERT_EQ(s.bodies.size(), 3u);
  auto pb = s.sample->platen_bodies;
  EXPECT_EQ(s.bodies.kind[pb[0]], 2);
  EXPECT_EQ(s.bodies.kind[pb[1]], 2);
  const auto& pm = s.materials[s.bodies.material[pb[0]]];
  EXPECT_DOUBLE_EQ(pm.youngs_modulus, 10 * 55e9);
  EXPECT_DOUBLE_EQ(pm.horizon, in.materials[0].horizon);
  // Platen volume: the lattice disc approximates π R² T within a few cells of the rim.
  double vol[3] = {0, 0, 0}, zmax_bottom = -1, zmin_top = 1;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    int b = s.points.body[i];
    vol[b] += s.points.volume[i];
    if (b == pb[0]) zmax_bottom = std::max(zmax_bottom, s.points.x[3 * i + 2]);
    if (b == pb[1]) zmin_top = std::min(zmin_top, s.points.x[3 * i + 2]);
  }
  const double R = 0.6 * 0.05, T = 0.01;
  EXPECT_NEAR(vol[pb[0]] / (std::numbers::pi * R * R * T), 1.0, 0.05);
  EXPECT_NEAR(geom::enclosed_volume(s.bodies.surface[pb[0]]) / (std::numbers::pi * R * R * T), 1.0, 0.01);
  // Platen point layers sit half a spacing outside the sample's ends.
  EXPECT_NEAR(zmax_bottom, -0.0025, 1e-12);
  EXPECT_NEAR(zmin_top, 0.1025, 1e-12);
  EXPECT_THROW(pd::wrap_sample(s, opt), geom::InputError);  // already has platens
}
