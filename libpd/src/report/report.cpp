#include "pd/report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "geom/error.hpp"
#include "report_detail.hpp"

namespace pd {
namespace {

/// Extra column names in order of first appearance over all rows.
std::vector<std::string> extra_names(const std::vector<ResultRow>& rows) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const auto& r : rows)
    for (const auto& [name, value] : r.extra)
      if (seen.insert(name).second) names.push_back(name);
  return names;
}

/// Value of a row's extra column, NaN when the row lacks it.
double extra_value(const ResultRow& r, const std::string& name) {
  for (const auto& [n, v] : r.extra)
    if (n == name) return v;
  return std::numeric_limits<double>::quiet_NaN();
}

/// The key cell of one row, as summary.csv writes it.
std::string key_value(const ResultRow& r, const std::string& key) {
  if (key == "file") return r.file;
  if (key == "scheme") return r.scheme;
  if (key == "cement_fraction") return detail::format_g10(r.cement_fraction);
  return detail::format_g10(extra_value(r, key));
}

/// Numbers before text, numbers by value, text lexicographically (so 0.05 < 0.1 < 0.15).
bool key_less(const std::string& a, const std::string& b) {
  double x = 0, y = 0;
  // Only finite numbers compare by value: "nan" or "inf" as text keep the order strict.
  const bool na = detail::parse_double(a, x) && std::isfinite(x);
  const bool nb = detail::parse_double(b, y) && std::isfinite(y);
  if (na && nb) return x < y || (x == y && a < b);
  if (na != nb) return na;
  return a < b;
}

/// Mean and sample standard deviation (n − 1) of the non-NaN values, summed in row order.
Statistic statistic(const std::vector<double>& values) {
  Statistic s;
  double sum = 0;
  for (double v : values)
    if (!std::isnan(v)) {
      sum += v;
      ++s.n;
    }
  if (s.n == 0) return s;
  s.mean = sum / double(s.n);
  if (s.n < 2) return s;
  double ss = 0;
  for (double v : values)
    if (!std::isnan(v)) ss += (v - s.mean) * (v - s.mean);
  s.stddev = std::sqrt(ss / double(s.n - 1));
  return s;
}

}  // namespace

const std::vector<std::string>& result_key_names() {
  static const std::vector<std::string> names{"file", "scheme", "cement_fraction"};
  return names;
}

std::vector<GroupRow> group_results(const std::vector<ResultRow>& rows,
                                    const std::vector<std::string>& keys) {
  const std::vector<std::string> extras = extra_names(rows);
  if (keys.empty())
    throw geom::InputError("--group-by needs at least one key, e.g. scheme,cement_fraction");
  std::set<std::string> seen;
  for (const auto& k : keys) {
    const auto& fixed = result_key_names();
    const bool known = std::find(fixed.begin(), fixed.end(), k) != fixed.end() ||
                       std::find(extras.begin(), extras.end(), k) != extras.end();
    if (!known) {
      std::string list;
      for (const auto& n : fixed) {
        if (!list.empty()) list += ", ";
        list += n;
      }
      for (const auto& n : extras) {
        list += ", ";
        list += n;
      }
      throw geom::InputError("unknown --group-by key '" + k + "'; known keys: " + list);
    }
    if (!seen.insert(k).second)
      throw geom::InputError("--group-by key '" + k + "' is given twice; give each key once");
  }

  // Group by the formatted key values; std::map keeps the groups in key order.
  auto less = [](const std::vector<std::string>& a, const std::vector<std::string>& b) {
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), key_less);
  };
  std::map<std::vector<std::string>, std::vector<std::size_t>, decltype(less)> groups(less);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::vector<std::string> kv;
    for (const auto& k : keys) kv.push_back(key_value(rows[i], k));
    groups[kv].push_back(i);
  }

  std::vector<GroupRow> out;
  for (auto& [kv, members] : groups) {
    GroupRow g;
    g.key = kv;
    g.members = members;
    std::vector<double> ucs, e, eps;
    for (std::size_t i : members) {
      ucs.push_back(rows[i].ucs);
      e.push_back(rows[i].youngs_modulus);
      eps.push_back(rows[i].strain_at_peak);
    }
    g.ucs = statistic(ucs);
    g.youngs_modulus = statistic(e);
    g.strain_at_peak = statistic(eps);
    for (const auto& name : extras) {
      std::vector<double> v;
      for (std::size_t i : members) v.push_back(extra_value(rows[i], name));
      g.extra.emplace_back(name, statistic(v));
    }
    out.push_back(std::move(g));
  }
  return out;
}

std::vector<CampaignRow> campaign_table(const std::vector<ResultRow>& rows) {
  std::vector<CampaignRow> out;
  for (const GroupRow& g : group_results(rows, {"scheme", "cement_fraction"})) {
    CampaignRow c;
    c.scheme = g.key[0];
    c.cement_fraction = rows[g.members.front()].cement_fraction;
    c.n = g.members.size();
    c.ucs = g.ucs;
    c.youngs_modulus = g.youngs_modulus;
    for (const auto& [name, s] : g.extra) {
      if (name == "youngs_modulus_extensometer_pa") c.youngs_modulus_extensometer = s;
      if (name == "youngs_modulus_tangent50_pa") c.youngs_modulus_tangent50 = s;
      if (name == "youngs_modulus_tangent50_extensometer_pa") c.youngs_modulus_tangent50_extensometer = s;
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace pd
