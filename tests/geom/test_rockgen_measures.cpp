// shape_measures against closed forms (ellipsoid), invariance under rigid motion, and the NIST
// geom file's L, W, T; write_stl round trip and failure modes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "geom/enclosed_volume.hpp"
#include "geom/error.hpp"
#include "geom/icosphere.hpp"
#include "geom/shape_measures.hpp"
#include "geom/spherical_harmonics_mesh.hpp"
#include "geom/spherical_harmonics_read.hpp"
#include "geom/write_stl.hpp"
#include "test_rockgen_support.hpp"
#include "test_support.hpp"

namespace {

using std::numbers::pi;

geom::Mesh ellipsoid(double a, double b, double c, int level) {
  auto m = geom::icosphere(level);
  for (std::size_t i = 0; i < m.num_vertices(); ++i) {
    m.V[3 * i] *= a;
    m.V[3 * i + 1] *= b;
    m.V[3 * i + 2] *= c;
  }
  return m;
}

}  // namespace

TEST(ShapeMeasures, EllipsoidClosedForms) {
  // Level-5 icosphere scaled to semi-axes 3, 2, 1 (20,480 faces). Volume 4π abc/3 and the
  // equivalent-ellipsoid axes (a, b, c) carry the faceting loss, 0.2 % for this mesh (volume:
  // measured −0.21 %). L = 2a (the icosphere has vertices on the axes from level 1 on). W
  // and T are chords within |cos| < 0.1 of perpendicular: the longest chord of the ellipsoid
  // in direction d is 2 / sqrt(Σ d_i²/a_i²), so W ≤ 2b / sqrt(0.99 + 0.01 (b/a)²) = 2b·1.003;
  // T may tilt by |cos| < 0.1 from both L and W, and W itself is tilted towards L, so
  // T ≤ 2c / sqrt(0.976 + 0.012 (c/a)² + 0.012 (c/b)²) = 2c·1.010 (measured +0.90 %).
  const auto m = geom::shape_measures(ellipsoid(3, 2, 1, 5));
  EXPECT_NEAR(m.volume / (4 * pi * 6 / 3), 1.0, 0.003);
  EXPECT_NEAR(m.esd, std::cbrt(6 * m.volume / pi), 1e-12);
  EXPECT_NEAR(m.length / 6, 1.0, 1e-12);
  EXPECT_GT(m.width / 4, 0.995);
  EXPECT_LT(m.width / 4, 1.0035);
  EXPECT_GT(m.thickness / 2, 0.995);
  EXPECT_LT(m.thickness / 2, 1.011);
  EXPECT_NEAR(m.ellipsoid_axes[0] / 3, 1.0, 0.003);
  EXPECT_NEAR(m.ellipsoid_axes[1] / 2, 1.0, 0.003);
  EXPECT_NEAR(m.ellipsoid_axes[2] / 1, 1.0, 0.003);
  EXPECT_NEAR(m.b_over_a, 2.0 / 3, 0.002);
  EXPECT_NEAR(m.c_over_b, 0.5, 0.002);
  EXPECT_NEAR(m.c_over_a, 1.0 / 3, 0.002);
  EXPECT_DOUBLE_EQ(m.l_over_t, m.length / m.thickness);
  EXPECT_DOUBLE_EQ(m.t_over_w, m.thickness / m.width);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(m.centroid[k], 0.0, 1e-12);
  // Axes: L along x, T along z (up to sign); principal axes x, y, z.
  EXPECT_NEAR(std::abs(m.length_axis[0]), 1.0, 1e-3);
  EXPECT_NEAR(std::abs(m.principal_axes[0][0]), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(m.principal_axes[1][1]), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(m.principal_axes[2][2]), 1.0, 1e-9);
}

TEST(ShapeMeasures, InvariantUnderRotationAndTranslation) {
  // A lumpy SH particle, then rotated and moved: every measure equal up to round-off (1e−9
  // relative; L, W, T are maxima over the same vertex pairs).
  auto c = geom::ShCoefficients::zeros(4);
  c.at(0, 0) = {10, 0};
  c.at(2, 0) = {-1.2, 0};
  c.at(2, 2) = {0.7, 0.3};
  c.at(3, 1) = {0.3, -0.2};
  c.at(4, 3) = {0.1, 0.15};
  const auto mesh = geom::sh_mesh(c, 4);
  const auto a = geom::shape_measures(mesh);
  auto moved = mesh;
  const double t = 0.7, s = std::sin(t), co = std::cos(t);
  for (std::size_t i = 0; i < moved.num_vertices(); ++i) {
    double* p = &moved.V[3 * i];
    const double x = co * p[0] - s * p[1], y = s * p[0] + co * p[1];
    const double y2 = co * y - s * p[2], z2 = s * y + co * p[2];
    p[0] = x + 5;
    p[1] = y2 - 3;
    p[2] = z2 + 1;
  }
  const auto b = geom::shape_measures(moved);
  EXPECT_NEAR(b.volume / a.volume, 1.0, 1e-9);
  EXPECT_NEAR(b.length / a.length, 1.0, 1e-9);
  EXPECT_NEAR(b.width / a.width, 1.0, 1e-9);
  EXPECT_NEAR(b.thickness / a.thickness, 1.0, 1e-9);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b.ellipsoid_axes[k] / a.ellipsoid_axes[k], 1.0, 1e-9);
  EXPECT_NEAR(b.centroid[0] - 5, co * a.centroid[0] - s * a.centroid[1], 1e-9);
}

TEST(ShapeMeasures, InvertedMeshIsAnError) {
  auto m = geom::icosphere(2);
  for (std::size_t f = 0; f < m.num_faces(); ++f) std::swap(m.F[3 * f + 1], m.F[3 * f + 2]);
  EXPECT_THROW(geom::shape_measures(m), geom::InputError);
}

TEST(ShapeMeasures, NistGeomFileLengths) {
  // Our L, W, T of the level-4 meshes (all degrees) against the geom file (NIST: the smooth
  // series truncated at Nnn, sampled on a Gauss grid and refined). Measured agreement: L within
  // 1.3 %, W and T within 4 % (largest: 00048 W +3.9 %, 00003 T +3.7 %).
  const std::string dir = test::nist_dir();
  if (dir.empty()) GTEST_SKIP() << "NIST MA111 data absent";
  std::ifstream in(dir + "/dat/MA111-7-coarse-geom.orig.dat");
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::array<double, 3>> lwt;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string name;
    ss >> name;
    std::vector<double> v;
    double x;
    while (ss >> x) v.push_back(x);
    if (v.size() >= 15) lwt[name.substr(19, 5)] = {v[13], v[14], v[15]};
  }
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(dir) / "stl")) {
    const std::string id = e.path().stem().string().substr(19, 5);
    SCOPED_TRACE(id);
    ASSERT_TRUE(lwt.count(id));
    const auto m = geom::shape_measures(test::read_stl_mesh(e.path().string()));
    EXPECT_NEAR(m.length / lwt[id][0], 1.0, 0.015);
    EXPECT_NEAR(m.width / lwt[id][1], 1.0, 0.045);
    EXPECT_NEAR(m.thickness / lwt[id][2], 1.0, 0.045);
    ++n;
  }
  EXPECT_EQ(n, 24);
}

TEST(WriteStl, RoundTripAndAtomicity) {
  const auto dir = test::scratch_dir("write_stl");
  auto mesh = geom::icosphere(2);
  for (double& v : mesh.V) v *= 0.01;
  const std::string path = (dir / "s.stl").string();
  geom::write_stl(mesh, path, "pdcgm test");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  EXPECT_EQ(std::filesystem::file_size(path), 84u + 50u * mesh.num_faces());
  std::ifstream in(path, std::ios::binary);
  char header[81] = {};
  in.read(header, 80);
  EXPECT_EQ(std::string(header).substr(0, 10), "pdcgm test");
  // Vertices as float32 in face order; normals outward unit.
  const auto corners = test::read_stl_corners(path);
  ASSERT_EQ(corners.size(), 9 * mesh.num_faces());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        EXPECT_EQ(corners[9 * f + 3 * k + d], static_cast<float>(mesh.V[3 * mesh.F[3 * f + k] + d]));
  in.seekg(84);
  float n[3];
  in.read(reinterpret_cast<char*>(n), 12);
  const double* a = &mesh.V[3 * mesh.F[0]];
  EXPECT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-6);
  EXPECT_GT(n[0] * a[0] + n[1] * a[1] + n[2] * a[2], 0.0);  // outward on a sphere
  // Welded back, it is the same closed surface with the same volume (float32: 1e−6).
  const auto back = test::read_stl_mesh(path);
  EXPECT_EQ(test::closed_surface_problem(back), "");
  EXPECT_NEAR(geom::enclosed_volume(back) / geom::enclosed_volume(mesh), 1.0, 1e-6);
}

TEST(WriteStl, FailuresAreReported) {
  const auto mesh = geom::icosphere(1);
  EXPECT_THROW(geom::write_stl(mesh, "/nonexistent-dir/x.stl", "h"), geom::InputError);
  EXPECT_FALSE(std::filesystem::exists("/nonexistent-dir/x.stl.tmp"));
  const auto dir = test::scratch_dir("write_stl_fail");
  EXPECT_THROW(geom::write_stl(mesh, (dir / "a.stl").string(), "solid x"), geom::InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "a.stl"));
  auto bad = mesh;
  bad.F[4] = 1000;
  EXPECT_THROW(geom::write_stl(bad, (dir / "b.stl").string(), "h"), geom::InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "b.stl"));
}
