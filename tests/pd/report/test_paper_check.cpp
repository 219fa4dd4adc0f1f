#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pd/paper_check.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

/// A sweep point: UCS mean ± sd [MPa], n seeds; E = UCS/2 [GPa] with sd/2.
pd::CampaignRow point(const std::string& scheme, double phi, double ucs, double sd, std::size_t n = 3) {
  pd::CampaignRow c;
  c.scheme = scheme;
  c.cement_fraction = phi;
  c.n = n;
  c.ucs = {ucs * 1e6, n > 1 ? sd * 1e6 : std::nan(""), n};
  c.youngs_modulus = {0.5 * ucs * 1e9, n > 1 ? 0.5 * sd * 1e9 : std::nan(""), n};
  return c;
}

/// A campaign at the paper's fractions (§5) shaped as its Figs. 21–22 say, with a spread sd
/// [MPa] at every point: scheme 1 far above the others; scheme 2 rising steepest in
/// 11.5–26.5 % (0.3, 0.4, 0.2 MPa/% there, 0.1 and 0.05 outside) and above scheme 3; scheme 3
/// rising slowly (0.2, 0.2, 0.1 MPa/%) up to 36.5 %, then at 0.6 MPa/%. With sd 0.1 MPa and 3
/// seeds the smallest difference a claim rests on (scheme 2's steepest 0.4 MPa/% against the
/// 0.1 below 11.5 %: 0.3 MPa/%, 2 SE 0.046) is many standard errors.
std::vector<pd::CampaignRow> paper_like(double sd = 0.1, std::size_t n = 3) {
  std::vector<pd::CampaignRow> c;
  const double s1[][2] = {{0.02, 1}, {0.05, 3}, {0.10, 6}, {0.15, 9}, {0.30, 15}, {0.50, 25}};
  const double s2[][2] = {{0.065, 1}, {0.115, 1.5}, {0.165, 3}, {0.215, 5}, {0.265, 6}, {0.365, 6.5}};
  const double s3[][2] = {{0.165, 2}, {0.215, 3}, {0.265, 4}, {0.365, 5}, {0.415, 8}};
  for (const auto& p : s1) c.push_back(point("bonds", p[0], p[1], sd, n));
  for (const auto& p : s2) c.push_back(point("clogs", p[0], p[1], sd, n));
  for (const auto& p : s3) c.push_back(point("clogs-defects", p[0], p[1], sd, n));
  // The cylinders are in a campaign too; the check leaves them out.
  c.push_back(point("none", 1.0, 85, 0.5, 1));
  return c;
}

/// The check whose claim starts with `start` and mentions `also` (e.g. the quantity).
const pd::ClaimCheck& find(const std::vector<pd::ClaimCheck>& checks, const std::string& start,
                           const std::string& also = "") {
  for (const auto& c : checks)
    if (c.claim.rfind(start, 0) == 0 && c.claim.find(also) != std::string::npos) return c;
  static const pd::ClaimCheck none{"(missing)", pd::Verdict::cannot_tell, ""};
  ADD_FAILURE() << "no check '" << start << "…" << also << "'";
  return none;
}

pd::CampaignRow& at(std::vector<pd::CampaignRow>& c, const std::string& scheme, double phi) {
  for (auto& r : c)
    if (r.scheme == scheme && std::abs(r.cement_fraction - phi) < 1e-12) return r;
  throw std::runtime_error("no sweep point " + scheme);
}

}  // namespace

TEST(ReportPaperCheck, EveryClaimHoldsOnACampaignShapedAsThePaperSays) {
  const auto checks = pd::paper_check(paper_like());
  ASSERT_EQ(checks.size(), 13u);
  for (const auto& c : checks) EXPECT_EQ(c.verdict, pd::Verdict::holds) << c.line();
  // Each line names the claim, the verdict and the numbers it rests on.
  const pd::ClaimCheck& stage = find(checks, "scheme 2's steepest rise", "UCS");
  EXPECT_NE(stage.line().find(": HOLDS — "), std::string::npos) << stage.line();
  EXPECT_NE(stage.numbers.find("6.5–11.5 % 0.1"), std::string::npos) << stage.numbers;
  EXPECT_NE(stage.numbers.find("steepest inside: 16.5–21.5 %"), std::string::npos) << stage.numbers;
  const pd::ClaimCheck& strongest = find(checks, "scheme 1 (bonds) is the strongest");
  // Scheme 1 has no 6.5 %: its value there is interpolated between 5 and 10 % (3 and 6 MPa).
  EXPECT_NE(strongest.numbers.find("6.5 % ~3.9 vs 1"), std::string::npos) << strongest.numbers;
  const pd::ClaimCheck& jump = find(checks, "scheme 3's slope jumps", "E");
  EXPECT_NE(jump.numbers.find("26.5–36.5 % 0.05, 36.5–41.5 % 0.3 GPa/%"), std::string::npos) << jump.numbers;
}

// Each claim refuted by one resolved difference against it, the others untouched.
TEST(ReportPaperCheck, AResolvedDifferenceAgainstAClaimIsReportedAsNotHolding) {
  {
    auto c = paper_like();
    at(c, "bonds", 0.30).ucs.mean = 7e6;  // falls from 9 MPa at 15 %
    const auto checks = pd::paper_check(c);
    const auto& rise = find(checks, "UCS rises with φ in scheme 1");
    EXPECT_EQ(rise.verdict, pd::Verdict::does_not_hold) << rise.line();
    EXPECT_NE(rise.numbers.find("15–30 % -2 MPa (2 SE"), std::string::npos) << rise.numbers;
    EXPECT_EQ(find(checks, "E rises with φ in scheme 1").verdict, pd::Verdict::holds);
  }
  {
    auto c = paper_like();
    at(c, "clogs-defects", 0.265).ucs.mean = 7e6;  // above scheme 2's 6 MPa
    const auto checks = pd::paper_check(c);
    EXPECT_EQ(find(checks, "scheme 2 (clogs) lies above", "UCS").verdict, pd::Verdict::does_not_hold);
    EXPECT_EQ(find(checks, "scheme 2 (clogs) lies above", "E").verdict, pd::Verdict::holds);
  }
  {
    auto c = paper_like();
    at(c, "clogs", 0.065).ucs.mean = -1e6;  // 6.5–11.5 %: 0.5 MPa/%, steeper than the 0.4 inside
    const auto checks = pd::paper_check(c);
    EXPECT_EQ(find(checks, "scheme 2's steepest rise", "UCS").verdict, pd::Verdict::does_not_hold);
  }
  {
    auto c = paper_like();
    at(c, "clogs-defects", 0.415).youngs_modulus.mean = 2.5e9;  // 36.5–41.5 %: flat after 0.05 GPa/%
    const auto checks = pd::paper_check(c);
    EXPECT_EQ(find(checks, "scheme 3's slope jumps", "E").verdict, pd::Verdict::does_not_hold);
    EXPECT_EQ(find(checks, "scheme 3's slope jumps", "UCS").verdict, pd::Verdict::holds);
  }
  {
    auto c = paper_like();
    at(c, "clogs", 0.265).ucs.mean = 20e6;  // above scheme 1's 9 + 6 × 11.5/15 = 13.6 MPa at 26.5 %
    const auto checks = pd::paper_check(c);
    EXPECT_EQ(find(checks, "scheme 1 (bonds) is the strongest").verdict, pd::Verdict::does_not_hold);
  }
}

// The same shapes with a spread of 5 MPa a point: every difference the claims rest on lies
// inside two standard errors, so none can be told; with one seed a point there is no spread
// at all; a missing fraction or scheme leaves its claims open too.
TEST(ReportPaperCheck, DifferencesInsideTheSpreadOrWithoutOneCannotBeTold) {
  for (const auto& c : pd::paper_check(paper_like(5.0))) {
    if (c.claim.rfind("scheme 1 (bonds) is the strongest", 0) == 0) continue;  // 2–24 MPa apart
    if (c.claim.find("rises with φ in scheme 1") != std::string::npos) continue;  // 1 → 25 MPa
    EXPECT_EQ(c.verdict, pd::Verdict::cannot_tell) << c.line();
    EXPECT_NE(c.numbers.find("inside 2 SE"), std::string::npos) << c.line();
  }
  for (const auto& c : pd::paper_check(paper_like(0.1, 1))) {
    EXPECT_EQ(c.verdict, pd::Verdict::cannot_tell) << c.line();
    EXPECT_NE(c.numbers.find("no spread: n < 2"), std::string::npos) << c.line();
  }
  auto c = paper_like();
  c.erase(std::remove_if(c.begin(), c.end(),
                         [](const pd::CampaignRow& r) { return r.scheme == "clogs-defects" && r.cement_fraction == 0.365; }),
          c.end());
  auto checks = pd::paper_check(c);
  const auto& jump = find(checks, "scheme 3's slope jumps", "UCS");
  EXPECT_EQ(jump.verdict, pd::Verdict::cannot_tell) << jump.line();
  EXPECT_NE(jump.numbers.find("needs fractions below, at and above 36.5 %"), std::string::npos) << jump.line();
  c.erase(std::remove_if(c.begin(), c.end(), [](const pd::CampaignRow& r) { return r.scheme == "clogs-defects"; }),
          c.end());
  checks = pd::paper_check(c);
  const auto& strongest = find(checks, "scheme 1 (bonds) is the strongest");
  // Scheme 1 beats scheme 2 everywhere, but without scheme 3 "the strongest" is open.
  EXPECT_EQ(strongest.verdict, pd::Verdict::cannot_tell) << strongest.line();
  EXPECT_NE(strongest.numbers.find("no scheme 3 (clogs-defects) results"), std::string::npos) << strongest.line();
  EXPECT_EQ(find(checks, "UCS rises with φ in scheme 3").verdict, pd::Verdict::cannot_tell);
}

TEST(ReportPaperCheck, WritesAFileOfOneLinePerClaimBelowItsRule) {
  const auto checks = pd::paper_check(paper_like());
  const auto dir = test::scratch_dir("paper_check");
  pd::write_paper_check((dir / "paper_check.txt").string(), checks);
  std::ifstream in(dir / "paper_check.txt");
  std::vector<std::string> claims;
  bool rule = false;
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("#", 0) == 0) rule = rule || l.find("2 standard errors") != std::string::npos;
    else claims.push_back(l);
  }
  EXPECT_TRUE(rule);
  ASSERT_EQ(claims.size(), checks.size());
  for (std::size_t k = 0; k < claims.size(); ++k) EXPECT_EQ(claims[k], checks[k].line());
}
