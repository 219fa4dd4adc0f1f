#pragma once
/// @file paper_check.hpp
/// The claims Mohajerani & Wang (2022) make about UCS and Young's modulus against the cement
/// fraction φ (§5, Figs. 21–22), checked on a campaign's sweep points (campaign_table):
/// `postproc --paper-check` prints one line per claim and writes paper_check.txt
/// (docs/postproc.md, "Paper check"). The rules are fixed in advance and never fitted to the
/// numbers: a claim that does not hold is reported as not holding.
///
/// A difference d of means (two sweep points, two interpolated values, two slopes) is
/// *resolved* when |d| > kResolvedStandardErrors · SE(d), SE the standard error of d from the
/// points' sample standard deviations s and counts n (SE² = Σ cᵢ² sᵢ²/nᵢ over the sweep
/// points d combines with weights cᵢ, the seeds of different points being independent).
/// A point with n < 2 has no spread: a difference involving it is never resolved.
#include <string>
#include <vector>

#include "pd/report.hpp"

namespace pd {

/// How a claim fares on the campaign.
enum class Verdict {
  holds,          ///< every comparison the claim makes is resolved in its favour
  does_not_hold,  ///< some comparison is resolved against it
  cannot_tell     ///< neither: a difference inside the spread, no spread, a fraction or scheme missing
};

/// "HOLDS", "DOES NOT HOLD", "CANNOT TELL".
const char* to_string(Verdict v);

/// A difference is resolved beyond this many standard errors: ≈ 95 % confidence for many
/// seeds, less for few (two points of 3 seeds: |t| > 2 by chance 12 % of the time, Student's
/// t with 4 degrees of freedom); fixed, never chosen to make a claim hold.
inline constexpr double kResolvedStandardErrors = 2.0;

/// One claim of the paper and what the campaign says about it.
struct ClaimCheck {
  std::string claim;    ///< e.g. "UCS rises with φ in scheme 1 (bonds)"
  Verdict verdict = Verdict::cannot_tell;
  std::string numbers;  ///< the measured values and differences the verdict rests on

  /// "claim: VERDICT — numbers", the line printed and written to paper_check.txt.
  std::string line() const;
};

/// Checks the paper's claims on the sweep points of the schemes bonds (scheme 1), clogs
/// (scheme 2) and clogs-defects (scheme 3); other rows (scheme none: the cylinders) are not
/// used. UCS is σ_c; E is Ē from the platen strain (CampaignRow::youngs_modulus, the modulus
/// of modulus_vs_cement.png). The claims, in this order:
///  1. UCS and E rise with φ in every scheme (one line per scheme and quantity): no step
///     between neighbouring fractions falls resolved, and the last fraction is resolved above
///     the first. A resolved fall: DOES NOT HOLD.
///  2. Scheme 1 is the strongest (UCS) at equal φ beyond 2 %: at every fraction > 2 % of
///     scheme 1 and of the scheme compared with it, where both are defined (a scheme's mean
///     linearly interpolated between its neighbouring fractions, never extrapolated past its
///     smallest or largest), scheme 1 lies resolved above schemes 2 and 3.
///  3. Scheme 2 lies above scheme 3 in 16.5–36.5 % (UCS, E): the same comparison at the
///     fractions of either scheme in [16.5 %, 36.5 %].
///  4. Scheme 2's steepest rise is in 11.5–26.5 % (its stage DE; UCS, E): the steepest of
///     the segments between neighbouring fractions that lie inside [11.5 %, 26.5 %] is
///     resolved steeper than every segment that lies outside it (segments across an edge
///     count as neither).
///  5. Scheme 3's slope jumps beyond 36.5 % (its stage FC; UCS, E): the segment from 36.5 %
///     to the next fraction is resolved steeper than the segment ending at 36.5 % (needs a
///     sweep point at 36.5 %).
/// @param[in] campaign  #G sweep points (campaign_table); fractions matched to 1e-9
/// @return 13 checks: claim 1 for three schemes × two quantities, claim 2, claims 3–5 × two
///   quantities
std::vector<ClaimCheck> paper_check(const std::vector<CampaignRow>& campaign);

/// Writes paper_check.txt: a header of '#' lines (what was checked, the rule) and one line
/// per check.
/// @param[in] path    output file, e.g. "report/paper_check.txt"
/// @param[in] checks  paper_check's result
/// @throws geom::InputError when the file cannot be written
void write_paper_check(const std::string& path, const std::vector<ClaimCheck>& checks);

}  // namespace pd
