// The command line from an options table (tools/common/option_cli.hpp): each entry with flags
// becomes a CLI11 option with its default shown; a choice, a flag that clears its member and a
// parsed entry are set after parsing, as cli::run() does before a tool's body.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../../tools/common/option_cli.hpp"
#include "geom/error.hpp"
#include "dummy_options.hpp"
#include "pd/compression_options_table.hpp"

namespace {

using test::dummy_table;
using test::Dummy;
using test::Shape;

// Parses `args` into an app made from `table`, then applies the entries set after parsing.
template <class O>
void parse(const pd::OptionTable<O>& table, O& opt, std::vector<std::string> args, cli::Common& common) {
  CLI::App app{"test", "test"};
  cli::add_options(app, common, table, opt);
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  app.parse(args);
  for (const auto& apply : common.after_parse) apply();
}

TEST(OptionCli, EveryEntryWithFlagsReachesTheCommandLine) {
  Dummy d;
  cli::Common common;
  parse(dummy_table(), d, {"--gap", "0.25", "--shape", "square", "--hollow", "--plies", "9", "--depth-mm", "4"},
        common);
  EXPECT_EQ(d.gap, 0.25);
  EXPECT_EQ(d.shape, Shape::square);
  EXPECT_FALSE(d.solid);
  EXPECT_EQ(d.layers, 9u);
  EXPECT_DOUBLE_EQ(d.depth, 0.004);
  // The length in metres is marked for cli::run's check (0 = automatic).
  ASSERT_EQ(common.lengths.size(), 1u);
  EXPECT_EQ(common.lengths[0].value, &d.gap);
  EXPECT_TRUE(common.lengths[0].zero_means_auto);
}

TEST(OptionCli, WhatIsNotGivenKeepsTheStructsDefaults) {
  Dummy d;
  cli::Common common;
  parse(dummy_table(), d, {}, common);
  EXPECT_EQ(d.gap, 0.5);
  EXPECT_EQ(d.shape, Shape::round);
  EXPECT_TRUE(d.solid);
  EXPECT_EQ(d.depth, 0);
}

TEST(OptionCli, HelpShowsTheDefaultsAndChoices) {
  Dummy d;
  cli::Common common;
  CLI::App app{"test", "test"};
  cli::add_options(app, common, dummy_table(), d);
  const std::string help = app.help();
  EXPECT_NE(help.find("--gap FLOAT=0.5"), std::string::npos) << help;
  EXPECT_NE(help.find("--shape TEXT:{round,square}=round"), std::string::npos) << help;
  EXPECT_EQ(help.find("seed"), std::string::npos) << help;
}

TEST(OptionCli, BadValuesAreUsageOrInputErrors) {
  Dummy d;
  cli::Common common;
  // Not a number, not a choice: CLI11's usage errors (status 2 in cli::run).
  EXPECT_THROW(parse(dummy_table(), d, {"--gap", "wide"}, common), CLI::ParseError);
  cli::Common again;
  EXPECT_THROW(parse(dummy_table(), d, {"--shape", "oval"}, again), CLI::ParseError);
  // A parsed entry's own refusal comes after parsing: bad input (status 1).
  cli::Common third;
  EXPECT_THROW(parse(dummy_table(), d, {"--depth-mm", "bad"}, third), geom::InputError);
}

// pdsolve's table: the inverse flags, the old alias and --mass-scaling's two members.
TEST(OptionCli, PdsolveFlagsSetTheRunsOptions) {
  pd::CompressionOptions o;
  cli::Common common;
  parse(pd::compression_option_table(), o,
        {"--no-damage", "--keep-initial-overlap", "--friction", "0.3", "--contact-direction", "surface-normal",
         "--mass-scaling", "2e-7", "--steps", "40", "--integrator", "adr"},
        common);
  EXPECT_FALSE(o.solver.damage);
  EXPECT_FALSE(o.contact.touch_free_reference);
  EXPECT_TRUE(o.use_contact);
  EXPECT_EQ(o.friction, 0.3);
  EXPECT_EQ(o.contact.direction, pd::ContactDirection::surface_normal);
  EXPECT_TRUE(o.solver.mass_scaling.enabled);
  EXPECT_EQ(o.solver.mass_scaling.time_step, 2e-7);
  EXPECT_EQ(o.max_steps, 40u);
  EXPECT_EQ(o.integrator, pd::Integrator::adr);
  // pdsolve's own default of the step bound (the struct's is the estimate).
  EXPECT_EQ(o.contact.step_bound, pd::ContactStepBound::measured);
  ASSERT_EQ(common.lengths.size(), 2u);  // --horizon, --contact-radius
}

}  // namespace
