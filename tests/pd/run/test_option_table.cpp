// One description per options struct (issue #20 item 3): a dummy table's option reaches the
// checks, the recorded text and a checkpoint's decode; the command line's hooks are the
// table's (tests/tools/test_option_cli.cpp adds them to a CLI::App). And the run's own table
// records a default run exactly as pdsolve always has.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <sstream>
#include <string>

#include "dummy_options.hpp"
#include "pd/compression_options_table.hpp"
#include "pd/option_table.hpp"
#include "test_support.hpp"

namespace {

using test::dummy_table;
using test::Dummy;
using test::input_error_of;
using test::Shape;

TEST(OptionTable, EncodesEveryRecordedEntryInOrder) {
  Dummy d;
  d.gap = 0.1;
  d.shape = Shape::square;
  EXPECT_EQ(dummy_table().encode(d), "gap=0.10000000000000001\nshape=1\nsolid=1\nlayers=3\nseed=7\n");
}

TEST(OptionTable, DecodeRoundTrips) {
  const auto t = dummy_table();
  Dummy d;
  d.gap = 1.0 / 3;
  d.shape = Shape::square;
  d.solid = false;
  d.layers = 12345678901234ull;
  d.seed = 4000000000u;
  const Dummy back = t.decode(t.encode(d), "ck.h5");
  EXPECT_EQ(back.gap, d.gap);
  EXPECT_EQ(back.shape, d.shape);
  EXPECT_EQ(back.solid, d.solid);
  EXPECT_EQ(back.layers, d.layers);
  EXPECT_EQ(back.seed, d.seed);
}

TEST(OptionTable, AMissingKeyTakesItsFallbackOrIsRefused) {
  const auto t = dummy_table();
  // solid came later: a file without it ran hollow (its fallback), not the struct's default.
  EXPECT_FALSE(t.decode("gap=0.5\nshape=0\nlayers=3\nseed=7\n", "old.h5").solid);
  // gap has no fallback.
  const std::string e = input_error_of([&] { t.decode("shape=0\nsolid=1\nlayers=3\nseed=7\n", "old.h5"); });
  EXPECT_NE(e.find("old.h5"), std::string::npos) << e;
  EXPECT_NE(e.find("lack 'gap'"), std::string::npos) << e;
}

TEST(OptionTable, ARetiredKeyIsRefusedUnlessItHoldsTheAcceptedValue) {
  const auto t = dummy_table();
  const std::string text = t.encode(Dummy{});
  EXPECT_EQ(t.decode(text + "glue=0\n", "ck.h5").gap, 0.5);
  EXPECT_NE(input_error_of([&] { t.decode(text + "glue=1\n", "ck.h5"); }).find("glued"), std::string::npos);
}

TEST(OptionTable, CheckNamesTheFlagAndTheFix) {
  const auto t = dummy_table();
  EXPECT_EQ(input_error_of([&] { t.check(Dummy{}); }), "");
  Dummy d;
  d.gap = -2;
  EXPECT_EQ(input_error_of([&] { t.check(d); }), "--gap = -2 must be positive and finite (e.g. 0.5)");
  d.gap = std::numeric_limits<double>::infinity();
  EXPECT_NE(input_error_of([&] { t.check(d); }), "");
}

TEST(OptionTable, RangesDescribeTheirBounds) {
  EXPECT_EQ(input_error_of([] { pd::check_option_range({0, true, 1, false, "0 = never"}, 1, "--stop"); }),
            "--stop = 1 must be in [0, 1) (0 = never)");
  EXPECT_EQ(input_error_of([] { pd::check_option_range(pd::OptionRange::at_least(0, "x"), -0.5, "--f"); }),
            "--f = -0.5 must be ≥ 0 (x)");
  EXPECT_EQ(input_error_of([] { pd::check_option_range({0, false, 1, true, ""}, 1, "--s"); }), "");
}

// What the command line's adapter reads: flags, unit, help, the choice's names and the
// member's default, the first flag for messages.
TEST(OptionTable, EntriesCarryWhatTheCommandLineNeeds) {
  const auto t = dummy_table();
  const auto& e = t.entries();
  ASSERT_EQ(e.size(), 6u);
  EXPECT_EQ(e[0].flags, "--gap");
  EXPECT_EQ(e[0].unit, "m");
  EXPECT_EQ(e[0].help, "the gap [m]");
  using Choice = pd::OptionTable<Dummy>::Choice;
  const auto* c = std::get_if<Choice>(&e[1].member);
  ASSERT_NE(c, nullptr);
  ASSERT_EQ(c->names.size(), 2u);
  EXPECT_EQ(c->names[1].first, "square");
  Dummy d;
  c->set(d, c->names[1].second);
  EXPECT_EQ(d.shape, Shape::square);
  EXPECT_EQ(c->get(d), 1);
  EXPECT_TRUE(e[4].flags.empty());  // recorded, not on the command line
  EXPECT_TRUE(e[5].key.empty());    // on the command line, not recorded
  EXPECT_EQ(e[5].cli_default, "0");
}

// The recorded text of a default run, as pdsolve wrote it before the table (1356634): result
// files and checkpoints hold it, so it must not change, but for the keys added later at the
// end of their group (confining_pressure, confining_ramp_time: 2026-12-24; fast_factor,
// slow_at_broken, slow_down_time, bond_step_bound, min_body_points: 2026-12-25).
TEST(CompressionOptionTable, EncodesADefaultRunAsBefore) {
  const std::string before =
      "horizon=0\ninfluence=0\npartial_volumes=1\nsurface_correction=1\ndamage=1\ninterface_critical_stretch=-1\n"
      "safety_factor=0.69999999999999996\ntime_step=0\nlps_step_limit=0\nprecision=0\nreorder_points=1\n"
      "vectorize=1\nbond_step_bound=0\nmin_body_points=0\nstrain_rate=0.01\nfriction=0.5\nramp_time=-1\nmax_strain=0.01\nmax_steps=0\n"
      "stop_after_peak=0.69999999999999996\nhistory_every=0\noutput_every=0\nbond_filter=1\nuse_contact=1\n"
      "confining_pressure=0\nconfining_ramp_time=-1\n"
      "fast_factor=1\nslow_at_broken=1.0000000000000001e-05\nslow_down_time=-1\n"
      "contact_stiffness=550000000\ncontact_friction=0.5\ncontact_damping=0.050000000000000003\n"
      "contact_radius=0\ncontact_radius_factor=1.5\ncontact_skin=0\ncontact_repulsion=1\n"
      "contact_touch_free_reference=1\ncontact_direction=0\ncontact_stiffness_cap=0\ncontact_step_bound=0\n"
      "mass_scaling=0\nmass_scaling_time_step=0\nmass_scaling_max_added=0.29999999999999999\n"
      "mass_scaling_safety=0.5\nintegrator=0\nadr_strain_increment=5.0000000000000002e-05\n"
      "adr_tolerance=0.0001\nadr_max_iterations=5000\nadr_max_break_cycles=100\n"
      "adr_safety_factor=0.69999999999999996\nadr_break_in_iterations=0\n";
  EXPECT_EQ(pd::compression_option_table().encode(pd::CompressionOptions{}), before);
}

// A checkpoint from before the later keys: it ran without the LPS limit, with its initial
// overlaps, the surface-normal direction, no cap, the estimated step bounds (contact and
// bonds), no mass scaling, explicit dynamics and no confining pressure.
TEST(CompressionOptionTable, AnOldCheckpointDecodesWithTheFallbacks) {
  const auto& t = pd::compression_option_table();
  pd::CompressionOptions o;
  o.solver.lps_step_limit = true;
  o.contact.step_bound = pd::ContactStepBound::measured;
  o.contact.stiffness_cap = 2;
  o.solver.mass_scaling.enabled = true;
  o.integrator = pd::Integrator::adr;
  o.confining_pressure = 2e6;
  o.confining_ramp_time = 1e-3;
  o.solver.bond_step_bound = pd::BondStepBound::measured;
  std::string text, line;
  for (std::istringstream in(t.encode(o)); std::getline(in, line);) {
    const std::string key = line.substr(0, line.find('='));
    if (key == "lps_step_limit" || key.rfind("contact_touch", 0) == 0 || key == "contact_direction" ||
        key == "contact_stiffness_cap" || key == "contact_step_bound" || key.rfind("mass_scaling", 0) == 0 ||
        key == "integrator" || key.rfind("adr_", 0) == 0 || key.rfind("confining_", 0) == 0 ||
        key == "bond_step_bound")
      continue;
    text += line + "\n";
  }
  const pd::CompressionOptions d = t.decode(text, "old.ckpt.h5");
  EXPECT_FALSE(d.solver.lps_step_limit);
  EXPECT_EQ(d.confining_pressure, 0);  // uniaxial
  EXPECT_EQ(d.confining_ramp_time, -1);
  EXPECT_FALSE(d.contact.touch_free_reference);
  EXPECT_EQ(d.contact.direction, pd::ContactDirection::surface_normal);
  EXPECT_EQ(d.contact.stiffness_cap, 0);
  EXPECT_EQ(d.contact.step_bound, pd::ContactStepBound::estimate);
  EXPECT_FALSE(d.solver.mass_scaling.enabled);
  EXPECT_EQ(d.solver.mass_scaling.max_added_mass, pd::MassScaling{}.max_added_mass);
  EXPECT_EQ(d.integrator, pd::Integrator::verlet);
  EXPECT_EQ(d.solver.bond_step_bound, pd::BondStepBound::estimate);
  EXPECT_EQ(d.relaxation.max_iterations, pd::RelaxationOptions{}.max_iterations);
  EXPECT_NE(input_error_of([&] { t.decode(text + "contact_distribution=1\n", "old.ckpt.h5"); }).find("indirect"),
            std::string::npos);
}

TEST(CompressionOptionTable, ChecksNameTheFlag) {
  const auto& t = pd::compression_option_table();
  pd::CompressionOptions o;
  o.friction = -1;
  EXPECT_EQ(input_error_of([&] { t.check(o); }), "--platen-friction = -1 must be ≥ 0 (the paper: 0.5)");
  o = {};
  o.relaxation.tolerance = 0;
  EXPECT_EQ(input_error_of([&] { t.check(o); }), "");  // verlet: the adr options are not used
  o.integrator = pd::Integrator::adr;
  EXPECT_EQ(input_error_of([&] { t.check(o); }), "--adr-tolerance = 0 must be positive and finite (default 1e-4)");
}

}  // namespace
