#include "pd/paper_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "pd/atomic_output.hpp"
#include "report_detail.hpp"

namespace pd {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPhiTolerance = 1e-9;  // fractions that agree to this are one fraction

/// The quantity a claim is about, with its display unit.
struct Quantity {
  const char* name;  ///< "UCS" or "E"
  double scale;      ///< Pa → display unit
  const char* unit;  ///< "MPa" or "GPa"
  const Statistic CampaignRow::*statistic;
};
const Quantity kUcs{"UCS", 1e-6, "MPa", &CampaignRow::ucs};
const Quantity kModulus{"E", 1e-9, "GPa", &CampaignRow::youngs_modulus};

/// One sweep point of one quantity.
struct Point {
  double phi = 0;    ///< cement fraction [-]
  double mean = 0;   ///< [Pa]
  double sd = kNaN;  ///< sample standard deviation [Pa]; NaN for n < 2
  std::size_t n = 0;
  double se() const { return n >= 2 ? sd / std::sqrt(double(n)) : kNaN; }
};

/// The sweep points of one scheme and quantity, by increasing φ.
struct Series {
  std::string title;  ///< "scheme 1 (bonds)"
  std::vector<Point> points;
};

Series series_of(const std::vector<CampaignRow>& campaign, const std::string& scheme,
                 const std::string& title, const Quantity& q) {
  Series s{title, {}};
  for (const CampaignRow& c : campaign) {
    const Statistic& st = c.*q.statistic;
    if (c.scheme == scheme && st.n > 0 && std::isfinite(c.cement_fraction))
      s.points.push_back({c.cement_fraction, st.mean, st.stddev, st.n});
  }
  std::sort(s.points.begin(), s.points.end(), [](const Point& a, const Point& b) { return a.phi < b.phi; });
  return s;
}

/// A value with its standard error; se NaN: no spread known.
struct Estimate {
  double value = kNaN;
  double se = kNaN;
};

/// A linear combination Σ cᵢ meanᵢ of one series' points. Its standard error treats the
/// points as independent (different seeds' samples), so combinations that share points
/// (neighbouring slopes) are subtracted as combinations, not as estimates.
struct Combination {
  std::vector<double> c;  ///< #points of the series
  bool interpolated = false;

  Estimate of(const Series& s) const {
    Estimate e{0, 0};
    double var = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (c[i] == 0) continue;
      e.value += c[i] * s.points[i].mean;
      var += c[i] * c[i] * s.points[i].se() * s.points[i].se();
    }
    e.se = std::sqrt(var);  // NaN when a point used has no spread
    return e;
  }
};

Combination minus(Combination a, const Combination& b) {
  for (std::size_t i = 0; i < a.c.size(); ++i) a.c[i] -= b.c[i];
  return a;
}

/// The series' mean at φ: the point's own where it has one, else linear between its
/// neighbours; false outside its fractions (no extrapolation).
bool value_at(const Series& s, double phi, Combination& out) {
  const auto& p = s.points;
  out = {std::vector<double>(p.size(), 0.0), false};
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::abs(p[i].phi - phi) <= kPhiTolerance) {
      out.c[i] = 1;
      return true;
    }
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    if (p[i].phi < phi && phi < p[i + 1].phi) {
      const double w = (phi - p[i].phi) / (p[i + 1].phi - p[i].phi);
      out.c[i] = 1 - w;
      out.c[i + 1] = w;
      out.interpolated = true;
      return true;
    }
  return false;
}

/// The slope of segment k (points k and k + 1) [Pa per unit fraction].
Combination slope(const Series& s, std::size_t k) {
  Combination out{std::vector<double>(s.points.size(), 0.0), false};
  const double dphi = s.points[k + 1].phi - s.points[k].phi;
  out.c[k] = -1 / dphi;
  out.c[k + 1] = 1 / dphi;
  return out;
}

/// Where a difference lies against the spread.
enum class Sign { above, below, inside, no_spread };

Sign sign_of(const Estimate& d) {
  if (std::isnan(d.se)) return Sign::no_spread;
  if (d.value > kResolvedStandardErrors * d.se) return Sign::above;
  if (d.value < -kResolvedStandardErrors * d.se) return Sign::below;
  return Sign::inside;
}

/// A claim made of comparisons that should each come out `above`: any resolved `below`
/// refutes it, all `above` (and at least one) confirm it, anything else leaves it open.
Verdict verdict_of(const std::vector<Sign>& signs) {
  if (std::find(signs.begin(), signs.end(), Sign::below) != signs.end()) return Verdict::does_not_hold;
  if (!signs.empty() && std::all_of(signs.begin(), signs.end(), [](Sign s) { return s == Sign::above; }))
    return Verdict::holds;
  return Verdict::cannot_tell;
}

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string percent(double phi) { return format("%.4g %%", 100 * phi); }

/// "2.91 ± 0.4 MPa (n 3)"; the ± part only where n ≥ 2.
std::string point_text(const Point& p, const Quantity& q) {
  std::string s = format("%.3g", q.scale * p.mean);
  if (p.n >= 2) s += " ± " + format("%.2g", q.scale * p.sd);
  return s + " " + q.unit + " (n " + std::to_string(p.n) + ")";
}

std::string points_text(const Series& s, const Quantity& q) {
  std::string out;
  for (const Point& p : s.points) out += (out.empty() ? "" : ", ") + percent(p.phi) + ": " + point_text(p, q);
  return out.empty() ? "no sweep points" : out;
}

/// "+1.2 MPa (2 SE 0.4)" with what the spread says where the difference is not resolved.
std::string difference_text(const Estimate& d, double scale, const std::string& unit) {
  // Rounding's residue of a difference that is zero (equal means) reads as 0.
  const bool zero = std::abs(d.value) < 1e-9 * std::max(std::abs(d.se), 1e-300);
  std::string s = (zero ? std::string("+0") : format("%+.3g", scale * d.value)) + " " + unit;
  switch (sign_of(d)) {
    case Sign::no_spread: return s + " (no spread: n < 2)";
    case Sign::inside: return s + " (inside 2 SE " + format("%.2g", scale * kResolvedStandardErrors * d.se) + ")";
    default: return s + " (2 SE " + format("%.2g", scale * kResolvedStandardErrors * d.se) + ")";
  }
}

/// Slopes are shown per percentage point of φ.
std::string slope_unit(const Quantity& q) { return std::string(q.unit) + "/%"; }
std::string segment_name(const Series& s, std::size_t k) {
  return format("%.4g", 100 * s.points[k].phi) + "–" + percent(s.points[k + 1].phi);
}

/// Claim 1: the quantity rises with φ in one scheme.
ClaimCheck rises(const Series& s, const Quantity& q) {
  ClaimCheck c{std::string(q.name) + " rises with φ in " + s.title, Verdict::cannot_tell, points_text(s, q)};
  if (s.points.size() < 2) {
    c.numbers += "; fewer than two fractions";
    return c;
  }
  std::vector<Sign> signs;
  std::string falls;
  for (std::size_t k = 0; k + 1 < s.points.size(); ++k) {
    Combination step{std::vector<double>(s.points.size(), 0.0), false};
    step.c[k] = -1;
    step.c[k + 1] = 1;
    const Estimate d = step.of(s);
    const Sign sign = sign_of(d);
    // A step that rises, or falls inside the spread, does not refute the rise; a resolved
    // fall does.
    if (sign == Sign::below) signs.push_back(sign);
    if (d.value < 0) falls += (falls.empty() ? "" : ", ") + segment_name(s, k) + " " + difference_text(d, q.scale, q.unit);
  }
  Combination overall{std::vector<double>(s.points.size(), 0.0), false};
  overall.c.front() = -1;
  overall.c.back() = 1;
  const Estimate d = overall.of(s);
  signs.push_back(sign_of(d));
  c.verdict = verdict_of(signs);
  c.numbers += "; first to last fraction " + difference_text(d, q.scale, q.unit) +
               "; steps that fall: " + (falls.empty() ? "none" : falls);
  return c;
}

/// The comparisons of `a` above `b` at the fractions of either in [lo, hi] where both are
/// defined; `lo_open` leaves lo itself out.
struct Comparisons {
  std::vector<Sign> signs;
  std::string text;
  bool interpolated = false;  ///< some value was interpolated (marked ~ in the text)
};

Comparisons compare(const Series& a, const Series& b, const Quantity& q, double lo, double hi, bool lo_open) {
  std::vector<double> phis;
  for (const Series* s : {&a, &b})
    for (const Point& p : s->points) {
      const bool in = (lo_open ? p.phi > lo + kPhiTolerance : p.phi >= lo - kPhiTolerance) && p.phi <= hi + kPhiTolerance;
      const bool seen = std::any_of(phis.begin(), phis.end(), [&](double f) { return std::abs(f - p.phi) <= kPhiTolerance; });
      if (in && !seen) phis.push_back(p.phi);
    }
  std::sort(phis.begin(), phis.end());
  Comparisons out;
  for (double phi : phis) {
    Combination ca, cb;
    if (!value_at(a, phi, ca) || !value_at(b, phi, cb)) continue;
    const Estimate ea = ca.of(a), eb = cb.of(b);
    const Estimate d{ea.value - eb.value, std::sqrt(ea.se * ea.se + eb.se * eb.se)};
    out.signs.push_back(sign_of(d));
    out.interpolated = out.interpolated || ca.interpolated || cb.interpolated;
    out.text += (out.text.empty() ? "" : ", ") + percent(phi) + " " + (ca.interpolated ? "~" : "") +
                format("%.3g", q.scale * ea.value) + " vs " + (cb.interpolated ? "~" : "") +
                format("%.3g", q.scale * eb.value) + ": " + difference_text(d, q.scale, q.unit);
  }
  if (out.signs.empty()) out.text = "no fraction where both are defined";
  return out;
}

/// The note on `~` where a comparison used an interpolated value.
std::string interpolation_note(bool used) { return used ? " (~: interpolated between neighbouring fractions)" : ""; }

/// Claim 2: scheme 1 above schemes 2 and 3 at φ > 2 % (UCS).
ClaimCheck strongest(const Series& s1, const std::vector<const Series*>& others) {
  ClaimCheck c{"scheme 1 (bonds) is the strongest at equal φ beyond 2 %", Verdict::cannot_tell, ""};
  if (s1.points.empty()) {
    c.numbers = "no scheme 1 (bonds) results";
    return c;
  }
  std::vector<Verdict> verdicts;
  bool interpolated = false;
  for (const Series* o : others) {
    if (o->points.empty()) {
      verdicts.push_back(Verdict::cannot_tell);
      c.numbers += (c.numbers.empty() ? "" : "; ") + std::string("no ") + o->title + " results";
      continue;
    }
    const Comparisons k = compare(s1, *o, kUcs, 0.02, INFINITY, true);
    verdicts.push_back(verdict_of(k.signs));
    interpolated = interpolated || k.interpolated;
    c.numbers += (c.numbers.empty() ? "" : "; ") + std::string("UCS against ") + o->title + " at " + k.text;
  }
  if (std::find(verdicts.begin(), verdicts.end(), Verdict::does_not_hold) != verdicts.end())
    c.verdict = Verdict::does_not_hold;
  else if (std::all_of(verdicts.begin(), verdicts.end(), [](Verdict v) { return v == Verdict::holds; }))
    c.verdict = Verdict::holds;
  c.numbers += interpolation_note(interpolated);
  return c;
}

/// Claim 3: scheme 2 above scheme 3 in 16.5–36.5 %.
ClaimCheck above(const Series& s2, const Series& s3, const Quantity& q) {
  ClaimCheck c{"scheme 2 (clogs) lies above scheme 3 (clogs-defects) in 16.5–36.5 %, " + std::string(q.name),
               Verdict::cannot_tell, ""};
  if (s2.points.empty() || s3.points.empty()) {
    c.numbers = std::string("no ") + (s2.points.empty() ? s2.title : s3.title) + " results";
    return c;
  }
  const Comparisons k = compare(s2, s3, q, 0.165, 0.365, false);
  c.verdict = verdict_of(k.signs);
  c.numbers = "scheme 2 vs scheme 3 at " + k.text + interpolation_note(k.interpolated);
  return c;
}

/// Claim 4: the steepest segment inside [lo, hi] is steeper than every segment outside it.
ClaimCheck steepest_inside(const Series& s, const Quantity& q, double lo, double hi, const std::string& claim) {
  ClaimCheck c{claim + ", " + q.name, Verdict::cannot_tell, ""};
  std::vector<std::size_t> inside, outside;
  std::string slopes;
  const double to_display = q.scale / 100;  // per unit fraction → per percentage point
  for (std::size_t k = 0; k + 1 < s.points.size(); ++k) {
    const double a = s.points[k].phi, b = s.points[k + 1].phi;
    if (a >= lo - kPhiTolerance && b <= hi + kPhiTolerance) inside.push_back(k);
    else if (b <= lo + kPhiTolerance || a >= hi - kPhiTolerance) outside.push_back(k);
    slopes += (slopes.empty() ? "" : ", ") + segment_name(s, k) + " " +
              format("%.3g", to_display * slope(s, k).of(s).value);
  }
  c.numbers = "slopes [" + slope_unit(q) + "]: " + (slopes.empty() ? "none (fewer than two fractions)" : slopes);
  if (inside.empty() || outside.empty()) {
    c.numbers += std::string("; no segment ") + (inside.empty() ? "inside" : "outside") + " " + percent(lo) + "–" + percent(hi);
    return c;
  }
  const std::size_t top = *std::max_element(inside.begin(), inside.end(), [&](std::size_t x, std::size_t y) {
    return slope(s, x).of(s).value < slope(s, y).of(s).value;
  });
  std::vector<Sign> signs;
  c.numbers += "; steepest inside: " + segment_name(s, top) + ", steeper than";
  for (std::size_t k : outside) {
    const Estimate d = minus(slope(s, top), slope(s, k)).of(s);
    signs.push_back(sign_of(d));
    c.numbers += " " + segment_name(s, k) + " by " + difference_text(d, to_display, slope_unit(q)) + ";";
  }
  c.numbers.pop_back();
  c.verdict = verdict_of(signs);
  return c;
}

/// Claim 5: the segment beyond φ_b is steeper than the one ending there.
ClaimCheck slope_jumps(const Series& s, const Quantity& q, double phi_b, const std::string& claim) {
  ClaimCheck c{claim + ", " + q.name, Verdict::cannot_tell, points_text(s, q)};
  std::size_t b = s.points.size();
  for (std::size_t i = 0; i < s.points.size(); ++i)
    if (std::abs(s.points[i].phi - phi_b) <= kPhiTolerance) b = i;
  if (b == s.points.size() || b == 0 || b + 1 == s.points.size()) {
    c.numbers += "; needs fractions below, at and above " + percent(phi_b);
    return c;
  }
  const double to_display = q.scale / 100;
  const Estimate before = slope(s, b - 1).of(s), after = slope(s, b).of(s);
  const Estimate d = minus(slope(s, b), slope(s, b - 1)).of(s);
  c.verdict = verdict_of({sign_of(d)});
  c.numbers += "; slope " + segment_name(s, b - 1) + " " + format("%.3g", to_display * before.value) + ", " +
               segment_name(s, b) + " " + format("%.3g", to_display * after.value) + " " + slope_unit(q) +
               ", change " + difference_text(d, to_display, slope_unit(q));
  return c;
}

}  // namespace

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::holds: return "HOLDS";
    case Verdict::does_not_hold: return "DOES NOT HOLD";
    default: return "CANNOT TELL";
  }
}

std::string ClaimCheck::line() const { return claim + ": " + to_string(verdict) + " — " + numbers; }

std::vector<ClaimCheck> paper_check(const std::vector<CampaignRow>& campaign) {
  struct Scheme {
    const char* name;
    const char* title;
  };
  const Scheme schemes[] = {{"bonds", "scheme 1 (bonds)"},
                            {"clogs", "scheme 2 (clogs)"},
                            {"clogs-defects", "scheme 3 (clogs-defects)"}};
  std::vector<ClaimCheck> out;
  for (const Quantity* q : {&kUcs, &kModulus})
    for (const Scheme& s : schemes) out.push_back(rises(series_of(campaign, s.name, s.title, *q), *q));
  const Series u1 = series_of(campaign, "bonds", schemes[0].title, kUcs);
  const Series u2 = series_of(campaign, "clogs", schemes[1].title, kUcs);
  const Series u3 = series_of(campaign, "clogs-defects", schemes[2].title, kUcs);
  out.push_back(strongest(u1, {&u2, &u3}));
  for (const Quantity* q : {&kUcs, &kModulus})
    out.push_back(above(series_of(campaign, "clogs", schemes[1].title, *q),
                        series_of(campaign, "clogs-defects", schemes[2].title, *q), *q));
  for (const Quantity* q : {&kUcs, &kModulus})
    out.push_back(steepest_inside(series_of(campaign, "clogs", schemes[1].title, *q), *q, 0.115, 0.265,
                                  "scheme 2's steepest rise is in 11.5–26.5 % (stage DE)"));
  for (const Quantity* q : {&kUcs, &kModulus})
    out.push_back(slope_jumps(series_of(campaign, "clogs-defects", schemes[2].title, *q), *q, 0.365,
                              "scheme 3's slope jumps beyond 36.5 % (stage FC)"));
  return out;
}

void write_paper_check(const std::string& path, const std::vector<ClaimCheck>& checks) {
  std::string out =
      "# The claims of Mohajerani & Wang (2022) about UCS and E against the cement fraction φ,\n"
      "# checked on campaign.csv (postproc --paper-check; docs/postproc.md, \"Paper check\").\n"
      "# E: Ē from the platen strain (youngs_modulus_mean_pa). Values: mean ± sample std (n).\n"
      "# A difference is resolved when it exceeds 2 standard errors (2 SE), SE from the std and n\n"
      "# of the sweep points it combines; one inside 2 SE, or of a point with n < 2, is not.\n"
      "# HOLDS: every comparison resolved in the claim's favour; DOES NOT HOLD: one resolved\n"
      "# against it; CANNOT TELL: neither.\n";
  for (const ClaimCheck& c : checks) out += c.line() + "\n";
  write_file_atomic(path, out);
}

}  // namespace pd
