#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "geom/error.hpp"
#include "pd/report_names.hpp"

namespace {

pd::SampleInfo sample(const std::string& scheme, double fraction, std::uint64_t seed) {
  pd::SampleInfo s;
  s.scheme = scheme;
  s.target_cement_fraction = fraction;
  s.seed = seed;
  return s;
}

using Names = std::vector<std::string>;

}  // namespace

TEST(ResultNames, UniqueStemsAreKept) {
  EXPECT_EQ(pd::result_names({"cyl/pure-cement.h5", "cyl/granite.h5"},
                             {sample("none", 0, 0), sample("none", 0, 0)}),
            (Names{"pure-cement", "granite"}));
}

// The pipelines' layout: every sample's result is result.h5; the cylinder keeps its stem.
TEST(ResultNames, RepeatedStemsOfSamplesAreNamedFromTheSample) {
  EXPECT_EQ(pd::result_names({"s/bonds/0.15/seed1/result.h5", "s/bonds/0.15/seed2/result.h5",
                              "s/clogs/0.2/seed1/result.h5", "cyl/pure-cement.h5"},
                             {sample("bonds", 0.15, 1), sample("bonds", 0.15, 2),
                              sample("clogs", 0.2, 1), sample("none", 0, 0)}),
            (Names{"bonds-0.15-seed1", "bonds-0.15-seed2", "clogs-0.2-seed1", "pure-cement"}));
}

// `make triaxial`: one sample at several pressures beside the pure cement's runs.
TEST(ResultNames, OneSamplesRunsOfDifferentStemsAreNamedFromTheSampleAndTheStem) {
  EXPECT_EQ(pd::result_names({"t/clogs/0.2/seed1/p0.h5", "t/pure-cement/p0.h5", "t/clogs/0.2/seed1/p1e6.h5",
                              "t/pure-cement/p1e6.h5"},
                             {sample("clogs", 0.2, 1), sample("none", 0, 0), sample("clogs", 0.2, 1),
                              sample("none", 0, 0)}),
            (Names{"clogs-0.2-seed1-p0", "pure-cement-p0", "clogs-0.2-seed1-p1e6", "pure-cement-p1e6"}));
}

// A run whose stem no other result has is named as its sample's other runs all the same
// (`make triaxial` over two packings, packing 1 also at 1 MPa, the pure cement also at 4 MPa:
// "p1e6" and "p4e6" were left bare beside "clogs-0.265-seed2-p0"); a sample's result.h5 and an
// uncemented body with no sample's run beside it keep the rules above.
TEST(ResultNames, OneSamplesRunWithAUniqueStemIsNamedFromTheSampleAndTheStem) {
  EXPECT_EQ(pd::result_names({"t/clogs/0.265/seed1/p0.h5", "t/clogs/0.265/seed1/p1e6.h5", "t/clogs/0.265/seed2/p0.h5",
                              "t/pure-cement/p0.h5", "t/pure-cement/p4e6.h5"},
                             {sample("clogs", 0.265, 1), sample("clogs", 0.265, 1), sample("clogs", 0.265, 2),
                              sample("none", 0, 0), sample("none", 0, 0)}),
            (Names{"clogs-0.265-seed1-p0", "clogs-0.265-seed1-p1e6", "clogs-0.265-seed2-p0", "pure-cement-p0",
                   "pure-cement-p4e6"}));
  // One run alone in its sample's folder.
  EXPECT_EQ(pd::result_names({"t/clogs/0.265/seed1/p1e6.h5"}, {sample("clogs", 0.265, 1)}),
            (Names{"clogs-0.265-seed1-p1e6"}));
  // Outside a folder of its sample (not seed<k> of its seed, or another scheme's) the stem stays.
  EXPECT_EQ(pd::result_names({"runs/p1e6.h5", "t/bonds/0.265/seed1/p2e6.h5"},
                             {sample("clogs", 0.265, 1), sample("clogs", 0.265, 1)}),
            (Names{"p1e6", "p2e6"}));
  // A uniaxial result.h5 alone keeps its stem, and the cylinders theirs beside it.
  EXPECT_EQ(pd::result_names({"s/clogs/0.265/seed1/result.h5", "cyl/pure-cement.h5"},
                             {sample("clogs", 0.265, 1), sample("none", 0, 0)}),
            (Names{"result", "pure-cement"}));
}

// One sample run twice (e.g. at two strain rates): the folder where the paths part.
TEST(ResultNames, NamesThatStillRepeatGetTheFolderWhereThePathsDiffer) {
  EXPECT_EQ(pd::result_names({"/x/rate1/result.h5", "/x/rate2/result.h5"},
                             {sample("bonds", 0.15, 1), sample("bonds", 0.15, 1)}),
            (Names{"rate1-bonds-0.15-seed1", "rate2-bonds-0.15-seed1"}));
  // Uncemented bodies keep their stems until then.
  EXPECT_EQ(pd::result_names({"/x/a/cyl.h5", "/x/b/cyl.h5"}, {sample("none", 0, 0), sample("none", 0, 0)}),
            (Names{"a-cyl", "b-cyl"}));
}

// The same file twice: numbered, never onto another result's name.
TEST(ResultNames, TheSameFileTwiceIsNumbered) {
  EXPECT_EQ(pd::result_names({"/x/r.h5", "/x/r.h5", "/x/r-2.h5"},
                             {sample("none", 0, 0), sample("none", 0, 0), sample("none", 0, 0)}),
            (Names{"r", "r-3", "r-2"}));
}

TEST(ResultNames, ListsOfDifferentLengthsAreAnError) {
  EXPECT_THROW(pd::result_names({"a.h5"}, {}), geom::InputError);
}
