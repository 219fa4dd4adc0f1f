#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "geom/error.hpp"
#include "pd/read_model.hpp"
#include "pd/write_model.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

/// A model that exercises every field of the schema, with distinct values everywhere.
pd::Model full_model() {
  pd::Model m;
  m.info.stage = pd::Stage::sample;
  m.info.creator = "test 0: test --all 'a b'";
  m.info.created = "2026-12-12T00:00:00+0000";
  m.materials = {pd::default_material("rock"), pd::default_material("cement")};
  m.materials[1].critical_stretch = 1.25e-4;
  for (int b = 0; b < 3; ++b) {
    m.bodies.kind.push_back(b == 2 ? 1 : 0);
    m.bodies.material.push_back(b == 2 ? 1 : 0);
    m.bodies.name.push_back("body#" + std::to_string(b) + " ünïcode");
    geom::Mesh s;
    s.V = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 + 0.1 * b};
    s.F = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    m.bodies.surface.push_back(s);
    m.bodies.volume_correction.push_back(1.0 + 0.001 * b);
  }
  const int N = 7;
  for (int i = 0; i < N; ++i) {
    for (int k = 0; k < 3; ++k) {
      m.points.x.push_back(0.1 * i + 0.01 * k + 1e-17);
      m.points.normal.push_back(k == 2 ? 1.0 : 0.0);
    }
    m.points.volume.push_back(1e-9 * (i + 1));
    m.points.radius.push_back(1e-3 / (i + 1));
    m.points.body.push_back(i % 3);
    m.points.surface.push_back(i % 2);
  }
  pd::PackingInfo p;
  p.rotation = std::vector<double>(12, 0.5);
  p.translation = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  p.model = "pd";
  p.body_force = "isotropic";
  p.body_force_magnitude = 9.81;
  p.mould_diameter = 0.05;
  p.mould_floor_z = -0.001;
  p.friction = 0.45;
  p.rock_fraction = 0.53;
  p.coordination_number = 5.5;
  p.seed = 1234567890123ULL;
  p.contact_force = std::vector<double>(3 * N, 0.25);
  p.history = {0, 1e-3, 0.5, 10, 1e-6, 0.01};
  m.packing = p;
  pd::SampleInfo s;
  s.scheme = "clogs-defects";
  s.target_cement_fraction = 0.265;
  s.cement_fraction = 0.2649;
  s.rock_fraction = 0.5;
  s.void_fraction = 0.2351;
  s.axis = {0, 0, 1};
  s.center = {0.1, 0.2, 0.3};
  s.diameter = 0.05;
  s.height = 0.1;
  s.seed = 42;
  s.bondable_pairs = {0, 2, 1, 2};
  s.platen_mode = "rigid";
  s.platen_bottom = 0.25;
  s.platen_top = 0.35;
  s.platen_diameter = 0.06;
  m.sample = s;
  return m;
}

void expect_equal(const pd::Model& a, const pd::Model& b) {
  EXPECT_EQ(a.info.stage, b.info.stage);
  EXPECT_EQ(a.info.creator, b.info.creator);
  EXPECT_EQ(a.info.created, b.info.created);
  EXPECT_EQ(a.points.x, b.points.x);
  EXPECT_EQ(a.points.volume, b.points.volume);
  EXPECT_EQ(a.points.radius, b.points.radius);
  EXPECT_EQ(a.points.body, b.points.body);
  EXPECT_EQ(a.points.surface, b.points.surface);
  EXPECT_EQ(a.points.normal, b.points.normal);
  EXPECT_EQ(a.bodies.kind, b.bodies.kind);
  EXPECT_EQ(a.bodies.material, b.bodies.material);
  EXPECT_EQ(a.bodies.name, b.bodies.name);
  EXPECT_EQ(a.bodies.volume_correction, b.bodies.volume_correction);
  ASSERT_EQ(a.bodies.surface.size(), b.bodies.surface.size());
  for (std::size_t i = 0; i < a.bodies.surface.size(); ++i) {
    EXPECT_EQ(a.bodies.surface[i].V, b.bodies.surface[i].V);
    EXPECT_EQ(a.bodies.surface[i].F, b.bodies.surface[i].F);
  }
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (std::size_t i = 0; i < a.materials.size(); ++i) {
    EXPECT_EQ(a.materials[i].name, b.materials[i].name);
    EXPECT_EQ(a.materials[i].density, b.materials[i].density);
    EXPECT_EQ(a.materials[i].youngs_modulus, b.materials[i].youngs_modulus);
    EXPECT_EQ(a.materials[i].poisson_ratio, b.materials[i].poisson_ratio);
    EXPECT_EQ(a.materials[i].critical_stretch, b.materials[i].critical_stretch);
    EXPECT_EQ(a.materials[i].horizon, b.materials[i].horizon);
  }
  ASSERT_EQ(a.packing.has_value(), b.packing.has_value());
  if (a.packing) {
    const auto &p = *a.packing, &q = *b.packing;
    EXPECT_EQ(p.rotation, q.rotation);
    EXPECT_EQ(p.translation, q.translation);
    EXPECT_EQ(p.model, q.model);
    EXPECT_EQ(p.body_force, q.body_force);
    EXPECT_EQ(p.body_force_magnitude, q.body_force_magnitude);
    EXPECT_EQ(p.mould_diameter, q.mould_diameter);
    EXPECT_EQ(p.mould_floor_z, q.mould_floor_z);
    EXPECT_EQ(p.friction, q.friction);
    EXPECT_EQ(p.rock_fraction, q.rock_fraction);
    EXPECT_EQ(p.coordination_number, q.coordination_number);
    EXPECT_EQ(p.seed, q.seed);
    EXPECT_EQ(p.contact_force, q.contact_force);
    EXPECT_EQ(p.history, q.history);
  }
  ASSERT_EQ(a.sample.has_value(), b.sample.has_value());
  if (a.sample) {
    const auto &s = *a.sample, &t = *b.sample;
    EXPECT_EQ(s.scheme, t.scheme);
    EXPECT_EQ(s.target_cement_fraction, t.target_cement_fraction);
    EXPECT_EQ(s.cement_fraction, t.cement_fraction);
    EXPECT_EQ(s.rock_fraction, t.rock_fraction);
    EXPECT_EQ(s.void_fraction, t.void_fraction);
    EXPECT_EQ(s.axis, t.axis);
    EXPECT_EQ(s.center, t.center);
    EXPECT_EQ(s.diameter, t.diameter);
    EXPECT_EQ(s.height, t.height);
    EXPECT_EQ(s.seed, t.seed);
    EXPECT_EQ(s.bondable_pairs, t.bondable_pairs);
    EXPECT_EQ(s.platen_mode, t.platen_mode);
    EXPECT_EQ(s.platen_bottom, t.platen_bottom);
    EXPECT_EQ(s.platen_top, t.platen_top);
    EXPECT_EQ(s.platen_diameter, t.platen_diameter);
    EXPECT_EQ(s.platen_bodies, t.platen_bodies);
  }
}

/// Rewrites one root attribute of an existing file with raw HDF5 calls.
void set_root_attr(const std::string& path, const char* name, const char* s, long long i, bool is_str) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Adelete(f, name);
  hid_t space = H5Screate(H5S_SCALAR);
  if (is_str) {
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    hid_t a = H5Acreate2(f, name, t, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, t, &s);
    H5Aclose(a);
    H5Tclose(t);
  } else {
    hid_t a = H5Acreate2(f, name, H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_LLONG, &i);
    H5Aclose(a);
  }
  H5Sclose(space);
  H5Fclose(f);
}

}  // namespace

TEST(ModelIO, RoundTripOfEveryField) {
  auto dir = test::scratch_dir("model_io_roundtrip");
  auto m = full_model();
  std::string path = (dir / "m.h5").string();
  pd::write_model(path, m);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  auto r = pd::read_model(path);
  expect_equal(m, r);
  // Without optional groups too.
  m.packing.reset();
  m.sample.reset();
  m.info.stage = pd::Stage::particles;
  pd::write_model(path, m);
  expect_equal(m, pd::read_model(path));
}

// Files before 2026-12-24 give each material a contact_radius, which nothing reads now.
TEST(ModelIO, AnOldFilesMaterialContactRadiusIsIgnored) {
  auto dir = test::scratch_dir("model_io_contact_radius");
  const auto m = full_model();
  const std::string path = (dir / "old.h5").string();
  pd::write_model(path, m);
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const std::string group = "/materials/" + m.materials[0].name;
  hid_t g = H5Gopen2(f, group.c_str(), H5P_DEFAULT);
  ASSERT_GE(g, 0);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(g, "contact_radius", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  const double rc = 0.01;
  H5Awrite(a, H5T_NATIVE_DOUBLE, &rc);
  H5Aclose(a);
  H5Sclose(space);
  H5Gclose(g);
  H5Fclose(f);
  expect_equal(m, pd::read_model(path));
}

TEST(ModelIO, H5dumpReadsTheFile) {
  if (std::system("command -v h5dump > /dev/null 2>&1") != 0) GTEST_SKIP() << "h5dump absent";
  auto dir = test::scratch_dir("model_io_h5dump");
  std::string path = (dir / "m.h5").string();
  pd::write_model(path, full_model());
  std::string out = (dir / "dump.txt").string();
  ASSERT_EQ(std::system(("h5dump " + path + " > " + out + " 2>&1").c_str()), 0);
  std::ifstream in(out);
  std::string all((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(all.find("\"pdcgm\""), std::string::npos);
  EXPECT_NE(all.find("DATASET \"x\""), std::string::npos);
  EXPECT_NE(all.find("clogs-defects"), std::string::npos);
}

TEST(ModelIO, ReaderRefusesWrongSchemaAndNewerVersion) {
  auto dir = test::scratch_dir("model_io_schema");
  std::string path = (dir / "m.h5").string();
  pd::write_model(path, full_model());
  set_root_attr(path, "schema_version", nullptr, pd::kSchemaVersion + 1, false);
  std::string e = test::input_error_of([&] { pd::read_model(path); });
  EXPECT_NE(e.find("newer"), std::string::npos) << e;
  EXPECT_NE(e.find("update pdcgm"), std::string::npos) << e;

  pd::write_model(path, full_model());
  set_root_attr(path, "schema", "otherschema", 0, true);
  e = test::input_error_of([&] { pd::read_model(path); });
  EXPECT_NE(e.find("schema is 'otherschema'"), std::string::npos) << e;
}

TEST(ModelIO, ReaderNamesWrongStageMissingDatasetAndShape) {
  auto dir = test::scratch_dir("model_io_errors");
  std::string path = (dir / "m.h5").string();
  auto m = full_model();
  m.info.stage = pd::Stage::particles;
  m.sample.reset();
  pd::write_model(path, m);
  std::string e = test::input_error_of([&] { pd::read_model(path, {pd::Stage::sample}, "pdsolve"); });
  EXPECT_NE(e.find("stage is 'particles', pdsolve needs 'sample' — run cement first"),
            std::string::npos) << e;

  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(f, "/points/radius", H5P_DEFAULT);
  H5Fclose(f);
  e = test::input_error_of([&] { pd::read_model(path); });
  EXPECT_NE(e.find("missing dataset /points/radius"), std::string::npos) << e;

  pd::write_model(path, m);
  f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(f, "/points/normal", H5P_DEFAULT);
  hsize_t dims[2] = {7, 2};
  hid_t sp = H5Screate_simple(2, dims, nullptr);
  hid_t ds = H5Dcreate2(f, "/points/normal", H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dclose(ds);
  H5Sclose(sp);
  H5Fclose(f);
  e = test::input_error_of([&] { pd::read_model(path); });
  EXPECT_NE(e.find("/points/normal has shape [7,2], expected [7,3]"), std::string::npos) << e;
}

TEST(ModelIO, ReaderRefusesNonHdf5AndMissingFiles) {
  auto dir = test::scratch_dir("model_io_garbage");
  std::string path = (dir / "garbage.h5").string();
  std::ofstream(path) << "this is not HDF5";
  EXPECT_NE(test::input_error_of([&] { pd::read_model(path); }).find("not an HDF5 file"), std::string::npos);
  EXPECT_NE(test::input_error_of([&] { pd::read_model((dir / "nope.h5").string()); }).find("no such file"),
            std::string::npos);
}

TEST(ModelIO, FailedWriteLeavesNothingBehind) {
  auto dir = test::scratch_dir("model_io_atomic");
  std::string path = (dir / "m.h5").string();
  auto m = full_model();
  m.points.body[3] = 17;  // inconsistent: check() throws before anything is renamed
  EXPECT_THROW(pd::write_model(path, m), geom::InputError);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  EXPECT_THROW(pd::write_model((dir / "no/such/dir/m.h5").string(), full_model()), geom::InputError);
}

TEST(ModelIO, FlippedDataIsNamedACorruptedFile) {
  // Every dataset carries a Fletcher32 checksum (h5.cpp): a flipped byte in /points/x's chunk
  // is an error naming the file and the dataset, not a model with a moved point.
  auto dir = test::scratch_dir("model_io_corrupted");
  std::string path = (dir / "m.h5").string();
  auto m = full_model();
  m.info.creator = "cement 0: cement packing.h5 -o m.h5";
  pd::write_model(path, m);
  haddr_t addr = HADDR_UNDEF;
  hsize_t size = 0;
  {
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t ds = H5Dopen2(f, "/points/x", H5P_DEFAULT);
    const hsize_t first[2] = {0, 0};  // one chunk: the whole [7,3] dataset
    unsigned mask = 0;
    ASSERT_GE(H5Dget_chunk_info_by_coord(ds, first, &mask, &addr, &size), 0);
    H5Dclose(ds);
    H5Fclose(f);
  }
  ASSERT_NE(addr, HADDR_UNDEF);
  ASSERT_EQ(size, 7 * 3 * sizeof(double) + 4);  // the data and its 4-byte checksum
  {
    std::fstream io(path, std::ios::in | std::ios::out | std::ios::binary);
    io.seekg(static_cast<std::streamoff>(addr + 20));
    char c = 0;
    io.read(&c, 1);
    c = static_cast<char>(~c);
    io.seekp(static_cast<std::streamoff>(addr + 20));
    io.write(&c, 1);
  }
  std::string e = test::input_error_of([&] { pd::read_model(path); });
  EXPECT_NE(e.find("m.h5: dataset /points/x failed its checksum: the file is corrupted; "
                   "regenerate it with cement"),
            std::string::npos)
      << e;
}

TEST(ModelIO, VariableLengthNamesOfEarlierFilesRead) {
  // Files written before 2026-12-24 hold /bodies/name as variable-length strings (now
  // fixed-length, to carry the checksum); the reader takes both.
  auto dir = test::scratch_dir("model_io_vlen_names");
  std::string path = (dir / "m.h5").string();
  auto m = full_model();
  pd::write_model(path, m);
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(f, "/bodies/name", H5P_DEFAULT);
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  hsize_t n = m.bodies.name.size();
  hid_t sp = H5Screate_simple(1, &n, nullptr);
  hid_t ds = H5Dcreate2(f, "/bodies/name", t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  std::vector<const char*> p;
  for (const auto& s : m.bodies.name) p.push_back(s.c_str());
  H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data());
  H5Dclose(ds);
  H5Sclose(sp);
  H5Tclose(t);
  H5Fclose(f);
  EXPECT_EQ(pd::read_model(path).bodies.name, m.bodies.name);
}
