#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "geom/error.hpp"
#include "pd/result_file.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

pd::Model tiny_sample(int n) {
  pd::Model m;
  m.info.stage = pd::Stage::sample;
  m.materials = {pd::default_material("rock")};
  m.bodies.kind = {0};
  m.bodies.material = {0};
  m.bodies.name = {"cube"};
  m.bodies.surface.resize(1);
  m.bodies.volume_correction = {1.0};
  for (int i = 0; i < n; ++i) {
    m.points.x.insert(m.points.x.end(), {0.001 * i, 0.0, 0.0});
    m.points.normal.insert(m.points.normal.end(), {0.0, 0.0, 0.0});
    m.points.volume.push_back(1e-9);
    m.points.radius.push_back(5e-4);
    m.points.body.push_back(0);
    m.points.surface.push_back(0);
  }
  m.sample = pd::SampleInfo{};
  return m;
}

pd::Frame frame(int n, int step) {
  pd::Frame f;
  f.step = step;
  f.t = 1e-6 * step;
  for (int i = 0; i < n; ++i) {
    f.u.insert(f.u.end(), {1e-6 * i * step, 0.0, -1e-7 * step});
    f.v.insert(f.v.end(), {0.5 * step, 0.25, 0.0});
    f.damage.push_back(i == 0 ? 0.5 : 0.0);
    f.contact_force.insert(f.contact_force.end(), {0.0, 0.0, 1.0 * i});
  }
  return f;
}

}  // namespace

TEST(ResultFile, FramesHistorySummaryRoundTrip) {
  auto dir = test::scratch_dir("result_roundtrip");
  const std::string path = (dir / "r.h5").string();
  const int n = 5;
  pd::History h;
  pd::Summary s;
  s.numbers["points"] = n;
  s.texts["integrator"] = "verlet";
  {
    pd::ResultWriter w(path, tiny_sample(n), "pdsolve test");
    for (int k = 0; k < 3; ++k) {
      w.write_frame(frame(n, 10 * k));
      h.append({{"t", 1e-6 * k}, {"stress", -1e6 * k}});
    }
    EXPECT_FALSE(fs::exists(path));  // not before finish
    w.finish(h, s);
  }
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  EXPECT_TRUE(fs::exists(dir / "r.xmf"));  // the ParaView sidecar
  auto d = pd::read_result(path);
  EXPECT_EQ(d.model.info.stage, pd::Stage::result);
  EXPECT_EQ(d.model.info.creator, "pdsolve test");
  EXPECT_EQ(d.history.at("stress"), (std::vector<double>{0, -1e6, -2e6}));
  EXPECT_EQ(d.summary.numbers.at("points"), n);
  EXPECT_EQ(d.summary.texts.at("integrator"), "verlet");
  EXPECT_EQ(d.frame_steps, (std::vector<std::int64_t>{0, 10, 20}));
  auto f2 = pd::read_frame(path, 2);
  auto ref = frame(n, 20);
  EXPECT_EQ(f2.u, ref.u);
  EXPECT_EQ(f2.v, ref.v);
  EXPECT_EQ(f2.damage, ref.damage);
  EXPECT_EQ(f2.contact_force, ref.contact_force);
  EXPECT_FALSE(d.has_state);
  EXPECT_THROW(pd::read_state(path), geom::InputError);
}

TEST(ResultFile, AbandonedRunLeavesNoResult) {
  auto dir = test::scratch_dir("result_abandoned");
  const std::string path = (dir / "r.h5").string();
  {
    pd::ResultWriter w(path, tiny_sample(3), "x");
    w.write_frame(frame(3, 1));
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(ResultFile, CheckpointAndResumeKeepEarlierFrames) {
  auto dir = test::scratch_dir("result_resume");
  const std::string path = (dir / "r.h5").string();
  const std::string ckpt = (dir / "r.ckpt.h5").string();
  const int n = 4;
  pd::History h;
  pd::CheckpointState st;
  st.f8["u"] = {1, 2, 3};
  st.u1["intact"] = {1, 0, 1, 1};
  st.u8["step"] = {77};
  {
    pd::ResultWriter w(path, tiny_sample(n), "first");
    w.write_frame(frame(n, 0));
    h.append({{"t", 0.0}});
    w.write_checkpoint(ckpt, h, {}, st);
    w.write_frame(frame(n, 5));  // after the checkpoint: lost with the "crash"
  }
  ASSERT_TRUE(fs::exists(ckpt));
  auto c = pd::read_result(ckpt);
  EXPECT_TRUE(c.has_state);
  EXPECT_EQ(c.frame_steps.size(), 1u);
  auto s = pd::read_state(ckpt);
  EXPECT_EQ(s.f8.at("u"), st.f8.at("u"));
  EXPECT_EQ(s.u1.at("intact"), st.u1.at("intact"));
  EXPECT_EQ(s.u8.at("step"), st.u8.at("step"));

  auto w = pd::ResultWriter::resume(path, ckpt, "second");
  EXPECT_EQ(w->frames(), 1u);
  w->write_frame(frame(n, 5));
  h.append({{"t", 5.0}});
  w->finish(h, {});
  auto d = pd::read_result(path);
  EXPECT_FALSE(d.has_state);
  EXPECT_EQ(d.frame_steps, (std::vector<std::int64_t>{0, 5}));
  EXPECT_EQ(d.history.at("t"), (std::vector<double>{0.0, 5.0}));
  EXPECT_EQ(d.model.info.creator, "second");
  EXPECT_THROW(pd::ResultWriter::resume((dir / "x.h5").string(), path, "third"), geom::InputError);
}

// insert_frame (pdsolve's frame at the peak, known only at the end): the frame lands in time
// order, the later ones renumbered with their data, and a frame of a time already written is
// not written twice.
TEST(ResultFile, InsertedFrameTakesItsPlaceInTimeOrder) {
  auto dir = test::scratch_dir("result_insert");
  const std::string path = (dir / "r.h5").string();
  const int n = 3;
  {
    pd::ResultWriter w(path, tiny_sample(n), "test");
    w.write_frame(frame(n, 0));
    w.write_frame(frame(n, 10));
    w.write_frame(frame(n, 20));
    w.insert_frame(frame(n, 7));
    w.insert_frame(frame(n, 10));  // that time exists: nothing written
    w.insert_frame(frame(n, 30));  // after the last: appended
    EXPECT_EQ(w.frames(), 5u);
    pd::History h;
    h.append({{"t", 0.0}});
    w.finish(h, {});
  }
  const auto d = pd::read_result(path);
  EXPECT_EQ(d.frame_steps, (std::vector<std::int64_t>{0, 7, 10, 20, 30}));
  for (std::size_t k = 0; k < d.frame_steps.size(); ++k)
    EXPECT_EQ(pd::read_frame(path, k).u, frame(n, static_cast<int>(d.frame_steps[k])).u) << k;
}

namespace {

// A frame of n points whose fields are pseudo-random (a fixed LCG): they do not deflate, so
// that a frame's bytes, not the file's metadata, set the file's size.
pd::Frame noisy_frame(int n, int step) {
  pd::Frame f = frame(n, step);
  std::uint64_t x = 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(step + 1);
  auto next = [&] {
    x = 6364136223846793005ull * x + 1442695040888963407ull;
    return static_cast<double>(x >> 11) * 0x1.0p-53;
  };
  for (auto* a : {&f.u, &f.v, &f.damage, &f.contact_force})
    for (double& value : *a) value = next();
  return f;
}

// A sample with two materials whose creation order ("rock", "cement") is not their name order:
// the material index of /bodies/material refers to it.
pd::Model two_material_sample(int n) {
  pd::Model m = tiny_sample(n);
  m.materials.push_back(pd::default_material("cement"));
  return m;
}

}  // namespace

// drop_frames (pdsolve's adaptive frames, pd/frame_schedule.hpp): the kept frames are
// renumbered in order with their data, the sidecar lists only them, and the file holds no
// space of the dropped ones: it is the size of a file written with the kept frames alone.
TEST(ResultFile, DroppedFramesLeaveNeitherTraceNorSpace) {
  auto dir = test::scratch_dir("result_drop");
  const std::string thinned = (dir / "thinned.h5").string(), direct = (dir / "direct.h5").string();
  const int n = 4000;  // 10 numbers a point: 320 kB a frame
  pd::History h;
  h.append({{"t", 0.0}});
  {
    pd::ResultWriter w(thinned, two_material_sample(n), "pdsolve test");
    for (int k = 0; k < 9; ++k) w.write_frame(noisy_frame(n, 10 * k));
    w.drop_frames({1, 3, 5, 7});
    EXPECT_EQ(w.frames(), 5u);
    w.write_frame(noisy_frame(n, 90));
    w.drop_frames({1});  // a second thinning, after frames were written into the copy
    EXPECT_THROW(w.drop_frames({2, 1}), geom::InputError);
    EXPECT_THROW(w.drop_frames({5}), geom::InputError);
    w.finish(h, {});
  }
  {
    pd::ResultWriter w(direct, two_material_sample(n), "pdsolve test");
    for (int step : {0, 40, 60, 80, 90}) w.write_frame(noisy_frame(n, step));
    w.finish(h, {});
  }
  const pd::ResultData d = pd::read_result(thinned);
  EXPECT_EQ(d.frame_steps, (std::vector<std::int64_t>{0, 40, 60, 80, 90}));
  for (std::size_t k = 0; k < d.frame_steps.size(); ++k) {
    const pd::Frame got = pd::read_frame(thinned, k), want = noisy_frame(n, static_cast<int>(d.frame_steps[k]));
    EXPECT_EQ(got.u, want.u) << k;
    EXPECT_EQ(got.contact_force, want.contact_force) << k;
  }
  ASSERT_EQ(d.model.materials.size(), 2u);  // the copy keeps the creation order
  EXPECT_EQ(d.model.materials[0].name, "rock");
  EXPECT_EQ(d.model.materials[1].name, "cement");
  EXPECT_EQ(d.model.info.creator, "pdsolve test");  // the root's attributes came along
  EXPECT_EQ(d.model.points.x, tiny_sample(n).points.x);
  // The dropped frames (5 × 320 kB) would stay as free space, less what the one frame written
  // after the first thinning reused; the copy packs the metadata tighter than writing frame
  // by frame, so it may be a little smaller.
  const double a = static_cast<double>(fs::file_size(thinned)), b = static_cast<double>(fs::file_size(direct));
  EXPECT_LE(a, 1.01 * b) << "thinned " << a << " B, direct " << b << " B";
  EXPECT_GE(a, 0.9 * b) << "thinned " << a << " B, direct " << b << " B";
  std::ifstream xmf(dir / "thinned.xmf");
  const std::string text((std::istreambuf_iterator<char>(xmf)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("/frames/4/damage"), std::string::npos);
  EXPECT_EQ(text.find("/frames/5/"), std::string::npos) << "the sidecar lists a dropped frame";
}
