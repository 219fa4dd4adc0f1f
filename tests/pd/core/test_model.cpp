#include <gtest/gtest.h>

#include "geom/error.hpp"
#include "pd/model.hpp"

TEST(Model, DefaultMaterialsAreThePapers) {
  // DESIGN.md §4: granite E 55 GPa, cement E 20 GPa ρ 2300, ν 0.2 for both.
  auto rock = pd::default_material("rock");
  auto cement = pd::default_material("cement");
  EXPECT_DOUBLE_EQ(rock.youngs_modulus, 55e9);
  EXPECT_DOUBLE_EQ(cement.density, 2300.0);
  EXPECT_DOUBLE_EQ(cement.critical_stretch, 1e-4);
  // K = E/(3(1−2ν)), G = E/(2(1+ν)) recover E = 9KG/(3K+G).
  double K = rock.bulk_modulus(), G = rock.shear_modulus();
  EXPECT_NEAR(9 * K * G / (3 * K + G), rock.youngs_modulus, 1e-3);
  EXPECT_THROW(pd::default_material("cheese"), geom::InputError);
}

TEST(Model, CheckNamesTheInconsistency) {
  pd::Model m;
  m.materials.push_back(pd::default_material("rock"));
  m.bodies.kind = {0};
  m.bodies.material = {0};
  m.bodies.name = {"a"};
  m.bodies.surface.resize(1);
  m.bodies.volume_correction = {1.0};
  m.points.x = {0, 0, 0};
  m.points.volume = {1e-9};
  m.points.radius = {1e-3};
  m.points.body = {1};
  m.points.surface = {0};
  m.points.normal = {0, 0, 0};
  try {
    m.check("t.h5");
    FAIL() << "expected an error";
  } catch (const geom::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("belongs to body 1"), std::string::npos) << e.what();
  }
  m.points.body = {0};
  EXPECT_NO_THROW(m.check("t.h5"));
}
