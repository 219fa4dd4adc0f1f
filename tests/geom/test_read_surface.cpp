#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "geom/error.hpp"
#include "geom/read_surface.hpp"
#include "geom/validate_surface.hpp"
#include "geom_fixtures.hpp"
#include "test_support.hpp"

namespace {

// Expects read_surface(path) to throw InputError whose message holds `needle` and the path.
void expect_surface_error(const std::string& path, const std::string& needle) {
  try {
    geom::read_surface(path);
    FAIL() << "no InputError for " << path;
  } catch (const geom::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
  }
}

}  // namespace

// Every format gives back the same welded surface: the sphere's vertex count (STL repeats
// each vertex per triangle, welding recovers the sharing) and its volume to float rounding
// (assimp holds coordinates as 32-bit float whatever the format: relative 6e-8 per
// coordinate, measured 2e-8 on the volume; bound 1e-6).
TEST(ReadSurface, AllFormatsWeldToTheSameSurface) {
  const geom::Mesh s = fixture::sphere(0.01, 2);
  const auto dir = test::scratch_dir("read_formats");
  const double v0 = fixture::volume(s);
  struct Case {
    std::string name;
    void (*write)(const geom::Mesh&, const std::string&);
    double tol;
  };
  for (const Case& c : {Case{"a.stl", fixture::write_ascii_stl, 1e-6}, Case{"b.stl", fixture::write_binary_stl, 1e-6},
                        Case{"c.obj", fixture::write_obj, 1e-6}, Case{"d.ply", fixture::write_ply, 1e-6},
                        Case{"e.off", fixture::write_off, 1e-6}}) {
    const std::string path = (dir / c.name).string();
    c.write(s, path);
    geom::ReadSurfaceInfo info;
    geom::Mesh m = geom::read_surface(path, 1.0, &info);
    EXPECT_EQ(m.num_faces(), s.num_faces()) << c.name;
    EXPECT_EQ(m.num_vertices(), s.num_vertices()) << c.name;
    EXPECT_EQ(info.dropped_degenerate, 0) << c.name;
    EXPECT_NEAR(fixture::volume(m), v0, c.tol * v0) << c.name;
    EXPECT_NO_THROW(geom::validate_surface(m, c.name)) << c.name;
  }
}

// scale multiplies every coordinate: mm → m is 1e-3, volume × 1e-9 (to assimp's float
// rounding, 1e-6).
TEST(ReadSurface, ScaleConvertsUnits) {
  const geom::Mesh s = fixture::sphere(10.0, 1);  // "mm"
  const auto path = (test::scratch_dir("read_scale") / "mm.obj").string();
  fixture::write_obj(s, path);
  const geom::Mesh m = geom::read_surface(path, 1e-3);
  EXPECT_NEAR(fixture::volume(m), fixture::volume(s) * 1e-9, 1e-6 * fixture::volume(s) * 1e-9);
  EXPECT_THROW(geom::read_surface(path, 0.0), geom::InputError);
}

// A face collapsed by welding (two corners at one point) is dropped; a needle whose apex lies
// on its longest edge is dropped and the face across that edge split, so the surface stays
// closed and keeps its volume exactly (the split adds no area or volume).
TEST(ReadSurface, DropsDegenerateFacesWithoutOpeningTheSurface) {
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  geom::Mesh b = fixture::box(lo, hi, 1);
  // Split face 0 = (a, b, c) at the midpoint m of its edge c→a, closing the T-junction with
  // the needle (a, m, c), as marching-cubes output often does.
  const int a = b.F[0], bb = b.F[1], c = b.F[2];
  const int m = int(b.num_vertices());
  for (int k = 0; k < 3; ++k) b.V.push_back(0.5 * (b.V[3 * a + k] + b.V[3 * c + k]));
  b.F[0] = a, b.F[1] = bb, b.F[2] = m;
  b.F.insert(b.F.end(), {m, bb, c, a, m, c});
  // And a face with a repeated corner.
  b.F.insert(b.F.end(), {a, a, bb});
  const auto path = (test::scratch_dir("read_degenerate") / "needle.obj").string();
  fixture::write_obj(b, path);
  geom::ReadSurfaceInfo info;
  geom::Mesh r = geom::read_surface(path, 1.0, &info);
  EXPECT_EQ(info.dropped_degenerate, 2);
  EXPECT_EQ(info.split_faces, 1);
  const geom::SurfaceReport rep = geom::validate_surface(r, "needle");
  EXPECT_NEAR(rep.volume, 1.0, 1e-14);
}

// Two disjoint particles in one file are refused; one surface split into two OBJ groups
// (assimp makes two meshes sharing vertex positions) is merged.
TEST(ReadSurface, SeveralMeshes) {
  const auto dir = test::scratch_dir("read_meshes");
  const geom::Mesh s1 = fixture::sphere(1.0, 1), s2 = fixture::sphere(1.0, 1, 5, 0, 0);
  {
    std::ofstream out(dir / "two.obj");
    out.precision(17);
    for (const geom::Mesh* m : {&s1, &s2})
      for (std::size_t v = 0; v < m->num_vertices(); ++v)
        out << "v " << m->V[3 * v] << ' ' << m->V[3 * v + 1] << ' ' << m->V[3 * v + 2] << '\n';
    const int off = int(s1.num_vertices());
    out << "o first\n";
    for (std::size_t f = 0; f < s1.num_faces(); ++f)
      out << "f " << s1.F[3 * f] + 1 << ' ' << s1.F[3 * f + 1] + 1 << ' ' << s1.F[3 * f + 2] + 1 << '\n';
    out << "o second\n";
    for (std::size_t f = 0; f < s2.num_faces(); ++f)
      out << "f " << s2.F[3 * f] + 1 + off << ' ' << s2.F[3 * f + 1] + 1 + off << ' ' << s2.F[3 * f + 2] + 1 + off << '\n';
  }
  expect_surface_error((dir / "two.obj").string(), "2 separate surfaces");
  {
    std::ofstream out(dir / "halves.obj");
    out.precision(17);
    for (std::size_t v = 0; v < s1.num_vertices(); ++v)
      out << "v " << s1.V[3 * v] << ' ' << s1.V[3 * v + 1] << ' ' << s1.V[3 * v + 2] << '\n';
    const std::size_t half = s1.num_faces() / 2;
    for (std::size_t f = 0; f < s1.num_faces(); ++f) {
      if (f == 0) out << "o top\n";
      if (f == half) out << "o bottom\n";
      out << "f " << s1.F[3 * f] + 1 << ' ' << s1.F[3 * f + 1] + 1 << ' ' << s1.F[3 * f + 2] + 1 << '\n';
    }
  }
  geom::ReadSurfaceInfo info;
  geom::Mesh m = geom::read_surface((dir / "halves.obj").string(), 1.0, &info);
  EXPECT_EQ(info.input_meshes, 2);
  EXPECT_EQ(m.num_vertices(), s1.num_vertices());
  EXPECT_NO_THROW(geom::validate_surface(m, "halves"));
}

TEST(ReadSurface, BadFilesNameTheProblem) {
  const auto dir = test::scratch_dir("read_bad");
  expect_surface_error((dir / "missing.stl").string(), "not found");
  { std::ofstream((dir / "empty.stl").string()); }
  expect_surface_error((dir / "empty.stl").string(), "empty");
  for (const std::string name : {"random.stl", "random.obj", "random.ply", "random.bin"}) {
    std::mt19937_64 rng(7);
    std::ofstream out(dir / name, std::ios::binary);
    for (int i = 0; i < 4096 / 8; ++i) {
      const std::uint64_t x = rng();
      out.write(reinterpret_cast<const char*>(&x), 8);
    }
    out.close();
    try {
      geom::read_surface((dir / name).string());
      ADD_FAILURE() << "random bytes accepted as " << name;
    } catch (const geom::InputError& e) {
      const std::string msg = e.what();
      EXPECT_TRUE(msg.find("cannot be read") != std::string::npos ||
                  msg.find("no triangles") != std::string::npos)
          << msg;
    }
  }
  {
    std::ofstream out(dir / "points.obj");
    out << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  }
  try {
    geom::read_surface((dir / "points.obj").string());
    ADD_FAILURE() << "a file without faces accepted";
  } catch (const geom::InputError& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(msg.find("no triangles") != std::string::npos ||
                msg.find("cannot be read") != std::string::npos)
        << msg;
  }
}

// The NIST STLs (icosphere level 4 sampled from the SH fit): 2,562 vertices and 5,120
// triangles after welding (the dataset README), a closed surface.
TEST(ReadSurface, NistParticle) {
  const std::string path = test::nist_stl("00002");
  if (path.empty()) GTEST_SKIP() << "NIST data absent";
  geom::ReadSurfaceInfo info;
  geom::Mesh m = geom::read_surface(path, 1e-3, &info);
  EXPECT_EQ(m.num_vertices(), 2562u);
  EXPECT_EQ(m.num_faces(), 5120u);
  EXPECT_EQ(info.dropped_degenerate, 0);
  const geom::SurfaceReport rep = geom::validate_surface(m, path);
  // NIST volume 2177.3 mm³ (README) is that of the exact SH surface; the level-4 sampling
  // cuts chords (measured −0.75 %).
  EXPECT_NEAR(rep.volume, 2177.3e-9, 0.02 * 2177.3e-9);
}
