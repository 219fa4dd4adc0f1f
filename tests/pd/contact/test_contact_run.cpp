// pdsolve's run with deformable PD platens (issue "contact" items 3–4): two blocks stacked
// between platen bodies written by cement's wrap_sample, compressed by run_compression; the
// frames' contact force is the contact force (the platens' sums are their readings, all sums
// vanish), and a restart from a checkpoint continues the run bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "../physics/contact_fixtures.hpp"
#include "../physics/pd_fixtures.hpp"
#include "pd/compression_run.hpp"
#include "pd/result_file.hpp"
#include "pd/wrap_sample.hpp"
#include "pd/write_model.hpp"
#include "test_support.hpp"

namespace {

using test::kH;

// Two 6 × 6 × 3 cement blocks (h = 1 mm) on top of each other, touching; two bodies.
std::string stacked_sample(const std::filesystem::path& dir) {
  test::ModelBuilder mb;
  const pd::Material m = test::cement(3 * kH, 1e-4);
  mb.add(test::lattice_block(6, 6, 3, kH, {0, 0, 0}), m, pd::BodyKind::rock);
  mb.add(test::lattice_block(6, 6, 3, kH, {0, 0, 3 * kH}), m, pd::BodyKind::rock);
  mb.m.info.stage = pd::Stage::particles;
  pd::WrapOptions wo;
  wo.platen_thickness = 2 * kH;
  pd::Model s = pd::wrap_sample(mb.m, wo);
  s.info.creator = "test";
  const std::string path = (dir / "sample.h5").string();
  pd::write_model(path, s);
  return path;
}

// Plain LPS: in blocks three layers thick every point is a surface point, where the affine
// correction stiffens the bonds most; there, at the measured bound's Δt, the response still moves
// by 1.4 % between safety factors 0.7 and 0.175 (plain LPS: 0.25 %; measured 2026-12-24), which is
// the explicit step's error and not what these tests check.
pd::CompressionOptions fast_run() {
  pd::CompressionOptions o;
  o.solver.surface_correction = pd::SurfaceCorrection::none;
  o.strain_rate = 20;
  o.ramp_time = 2e-6;
  o.max_strain = 6e-4;
  o.stop_after_peak = 0;
  o.history_every = 20;
  o.output_every = 100;
  o.bond_filter = false;
  o.checkpoint_minutes = 0;
  return o;
}

TEST(ContactRun, FramesHoldTheContactForceOfBodyPlatens) {
  test::ScopedThreads one(1);
  const auto dir = test::scratch_dir("contact_run_frames");
  const std::string sample = stacked_sample(dir), out = (dir / "r.h5").string();
  const pd::CompressionSummary sum = pd::run_compression(sample, out, fast_run(), "test");
  EXPECT_EQ(sum.reason, pd::StopReason::max_strain);
  const pd::ResultData d = pd::read_result(out);
  const pd::Frame f = pd::read_frame(out, d.frame_steps.size() - 1);
  ASSERT_EQ(f.contact_force.size(), 3 * d.model.points.size());
  const auto& body = d.model.points.body;
  const auto pb = d.model.sample->platen_bodies;
  double top = 0, bottom = 0, total = 0, largest = 0;
  for (std::size_t i = 0; i < body.size(); ++i) {
    const double fz = f.contact_force[3 * i + 2];
    if (body[i] == pb[1]) top += fz;
    if (body[i] == pb[0]) bottom += fz;
    total += fz;
    largest = std::max(largest, std::abs(fz));
  }
  const auto& force_top = d.history.at("force_top");
  const auto& force_bottom = d.history.at("force_bottom");
  ASSERT_GT(force_top.back(), 0.0);
  // The frame's contact force (density × volume) summed over a platen is its reading.
  EXPECT_NEAR(top, force_top.back(), 1e-9 * force_top.back());
  EXPECT_NEAR(-bottom, force_bottom.back(), 1e-9 * force_bottom.back());
  // Every term is an equal and opposite pair.
  EXPECT_LT(std::abs(total), 1e-9 * largest);
  // The blocks touch each other too (rock–rock), so the upper block's points carry forces.
  double upper_abs = 0;
  for (std::size_t i = 0; i < body.size(); ++i)
    if (body[i] == 1) upper_abs += std::abs(f.contact_force[3 * i + 2]);
  EXPECT_GT(upper_abs, 1.5 * force_top.back());
}

TEST(ContactRun, MeasuredStepBoundFollowsTheEngagedContacts) {
  test::ScopedThreads one(1);
  const auto dir = test::scratch_dir("contact_run_measured");
  const std::string sample = stacked_sample(dir);
  pd::CompressionOptions o = fast_run();
  const pd::CompressionSummary est = pd::run_compression(sample, (dir / "estimate.h5").string(), o, "test");
  o.contact.step_bound = pd::ContactStepBound::measured;
  const pd::CompressionSummary mea = pd::run_compression(sample, (dir / "measured.h5").string(), o, "test");
  // The estimate fixes Δt below the bonds' step, for every surface point pressed flat.
  EXPECT_EQ(est.time_step_changes, 0u);
  EXPECT_EQ(est.initial_time_step, est.time_step);
  EXPECT_LT(est.stable_time_step, est.stable_time_step_bonds);
  // Measured: Δt starts at the bonds' step (nothing touches at the start) and is lowered as
  // the blocks and platens press together, but stays above the estimate's.
  EXPECT_EQ(mea.stable_time_step, mea.stable_time_step_bonds);
  EXPECT_DOUBLE_EQ(mea.initial_time_step, o.solver.safety_factor * mea.stable_time_step_bonds);
  EXPECT_GT(mea.time_step_changes, 0u);
  EXPECT_LT(mea.time_step, mea.initial_time_step);
  EXPECT_GT(mea.time_step, 1.3 * est.time_step);
  EXPECT_LT(mea.steps, est.steps);
  // The same response: a smaller Δt changes the explicit solution by O(Δt²) only.
  const pd::ResultData a = pd::read_result((dir / "estimate.h5").string());
  const pd::ResultData b = pd::read_result((dir / "measured.h5").string());
  const double sa = a.history.at("stress").back(), sb = b.history.at("stress").back();
  ASSERT_GT(sa, 0.0);
  EXPECT_NEAR(sb, sa, 0.01 * sa);
  EXPECT_NEAR(b.history.at("strain").back(), a.history.at("strain").back(), 1e-3 * o.max_strain);
}

// Mass scaling (docs/solver.md §5) holds Δt at its target where the measured bound lowers it:
// the points the contacts engage get heavier instead, and the answer stays. These blocks are
// three layers thick, so nearly every point is near a contact face and the scaling is far from
// selective (40 % of the mass added for a step 1.5× the measured run's last); the response still
// holds.
TEST(ContactRun, MassScalingHoldsItsStepAndTheResponse) {
  test::ScopedThreads one(1);
  const auto dir = test::scratch_dir("contact_run_mass_scaling");
  const std::string sample = stacked_sample(dir);
  pd::CompressionOptions o = fast_run();
  o.contact.step_bound = pd::ContactStepBound::measured;
  const pd::CompressionSummary mea = pd::run_compression(sample, (dir / "measured.h5").string(), o, "test");
  o.solver.mass_scaling.enabled = true;
  o.solver.mass_scaling.time_step = 1.5 * mea.time_step;
  o.solver.mass_scaling.max_added_mass = 1;
  const pd::CompressionSummary ms = pd::run_compression(sample, (dir / "scaled.h5").string(), o, "test");
  ASSERT_GT(mea.time_step_changes, 0u);
  EXPECT_EQ(ms.time_step_changes, 0u);
  EXPECT_EQ(ms.time_step, o.solver.mass_scaling.time_step);
  EXPECT_GT(ms.mass_scaled_points, 0u);
  EXPECT_GT(ms.added_mass_fraction, 0.0);
  EXPECT_LT(ms.steps, mea.steps);
  // The stress at the end of the ramp and load (20/s) within 2 % of the unscaled run's
  // (measured −1.4 %): the heavier points sit at the contact faces, and their contact modes
  // stay far faster than the loading.
  const pd::ResultData a = pd::read_result((dir / "measured.h5").string());
  const pd::ResultData b = pd::read_result((dir / "scaled.h5").string());
  const double sa = a.history.at("stress").back(), sb = b.history.at("stress").back();
  ASSERT_GT(sa, 0.0);
  EXPECT_NEAR(sb, sa, 0.02 * sa);
  RecordProperty("stress_ratio", std::to_string(sb / sa));
  RecordProperty("added_mass_fraction", std::to_string(ms.added_mass_fraction));
  RecordProperty("steps_ratio", std::to_string(static_cast<double>(ms.steps) / mea.steps));

  // A cap below what the contacts need: the rest is bought by lowering Δt, as without scaling.
  o.solver.mass_scaling.max_added_mass = 0.25 * ms.added_mass_fraction;
  const pd::CompressionSummary capped = pd::run_compression(sample, (dir / "capped.h5").string(), o, "test");
  EXPECT_GT(capped.time_step_changes, 0u);
  EXPECT_LE(capped.added_mass_fraction, o.solver.mass_scaling.max_added_mass);
  EXPECT_GT(capped.added_mass_fraction, 0.0);
}

// The cases of the restart test: a step bound, with or without mass scaling, a contact direction.
struct RestartCase {
  pd::ContactStepBound bound;
  bool mass_scaling;
  pd::ContactDirection direction = pd::ContactDirection::centre_line;
  double skin = 0;  ///< the contact's Verlet skin [m]; 0: its default
};

class ContactRunRestart : public ::testing::TestWithParam<RestartCase> {};

TEST_P(ContactRunRestart, WithBodyPlatensIsBitIdentical) {
  test::ScopedThreads one(1);
  // A folder of its own per case: ctest runs the cases side by side.
  const auto dir = test::scratch_dir("contact_run_restart_" + std::to_string(static_cast<int>(GetParam().bound)) +
                                     (GetParam().mass_scaling ? "_ms" : "") +
                                     "_" + std::to_string(static_cast<int>(GetParam().direction)));
  const std::string sample = stacked_sample(dir);
  pd::CompressionOptions o = fast_run();
  o.contact.step_bound = GetParam().bound;
  o.solver.mass_scaling.enabled = GetParam().mass_scaling;
  o.solver.mass_scaling.max_added_mass = 0.2;
  o.contact.direction = GetParam().direction;
  o.contact.skin = GetParam().skin;
  o.checkpoint = (dir / "ck.h5").string();
  o.checkpoint_every = 200;
  o.keep_checkpoint = true;
  pd::run_compression(sample, (dir / "full.h5").string(), o, "test");
  pd::ResumeOptions ro;
  ro.checkpoint = (dir / "ck2.h5").string();
  ro.checkpoint_minutes = 0;
  pd::resume_compression(o.checkpoint, (dir / "resumed.h5").string(), ro, "test");
  const pd::ResultData a = pd::read_result((dir / "full.h5").string());
  const pd::ResultData b = pd::read_result((dir / "resumed.h5").string());
  ASSERT_EQ(a.frame_steps, b.frame_steps);
  const pd::Frame fa = pd::read_frame((dir / "full.h5").string(), a.frame_steps.size() - 1);
  const pd::Frame fb = pd::read_frame((dir / "resumed.h5").string(), b.frame_steps.size() - 1);
  auto same = [](const std::vector<double>& x, const std::vector<double>& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0;
  };
  EXPECT_TRUE(same(fa.u, fb.u));
  EXPECT_TRUE(same(fa.v, fb.v));
  EXPECT_TRUE(same(fa.contact_force, fb.contact_force));
  EXPECT_TRUE(same(a.history.at("stress"), b.history.at("stress")));
}

// The measured bound lowers Δt between the checkpoints: the checkpoint holds Δt and the step
// and time it last changed at. Mass scaling raises the inertia of points between them: the
// checkpoint holds ρ' and the mass added so far (the cap's budget). The surface-normal
// direction sums each contact point's normal over its family within 2 r_c: over the list's
// members within 2 r_c + 2 skin of the last search it depended on when that search ran, and a
// restart (which searches at once) went another way (before 2026-12-25).
INSTANTIATE_TEST_SUITE_P(StepBound, ContactRunRestart,
                         ::testing::Values(RestartCase{pd::ContactStepBound::estimate, false},
                                           RestartCase{pd::ContactStepBound::measured, false},
                                           RestartCase{pd::ContactStepBound::measured, true},
                                           RestartCase{pd::ContactStepBound::measured, false, pd::ContactDirection::surface_normal}),
                         [](const auto& info) {
                           if (info.param.direction == pd::ContactDirection::surface_normal)
                             return std::string("MeasuredSurfaceNormal");
                           if (info.param.mass_scaling) return std::string("MeasuredMassScaled");
                           return std::string(info.param.bound == pd::ContactStepBound::estimate ? "Estimate"
                                                                                                 : "Measured");
                         });

}  // namespace
