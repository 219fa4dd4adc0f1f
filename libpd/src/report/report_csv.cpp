#include "pd/report_csv.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "geom/error.hpp"
#include "pd/atomic_output.hpp"
#include "report_detail.hpp"

namespace pd {
namespace {

using detail::csv_field;
using detail::format_g10;

const std::vector<std::string> kSummaryColumns{"file",          "scheme",
                                               "cement_fraction", "ucs_pa",
                                               "youngs_modulus_pa", "strain_at_peak"};
// The test type's text column (ResultRow::test), written only when a row is not uniaxial.
const std::string kTestColumn = "test";

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string join(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) line += ',';
    line += csv_field(cells[i]);
  }
  return line + "\n";
}

/// Extra names in order of first appearance; checks them.
std::vector<std::string> checked_extra_names(const std::vector<ResultRow>& rows) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::set<std::string> in_row;
    for (const auto& [name, value] : rows[i].extra) {
      if (name.empty())
        throw geom::InputError("summary row " + std::to_string(i) + " (" + rows[i].file +
                               ") has an extra column without a name");
      if (std::find(kSummaryColumns.begin(), kSummaryColumns.end(), name) !=
          kSummaryColumns.end())
        throw geom::InputError("extra column '" + name + "' of " + rows[i].file +
                               " repeats a fixed summary column; rename it");
      if (!in_row.insert(name).second)
        throw geom::InputError("extra column '" + name + "' appears twice in the row of " +
                               rows[i].file);
      if (seen.insert(name).second) names.push_back(name);
    }
  }
  return names;
}

double extra_value(const ResultRow& r, const std::string& name) {
  for (const auto& [n, v] : r.extra)
    if (n == name) return v;
  return std::numeric_limits<double>::quiet_NaN();
}

/// A parsed CSV file with its header: column lookup by (lower-case) name.
struct Table {
  std::string path;
  std::vector<std::string> header;  // lower-case, trimmed (for lookup)
  std::vector<std::string> names;   // trimmed, as written
  std::vector<detail::CsvRecord> rows;

  int column(const std::vector<std::string>& names) const {
    for (const auto& n : names)
      for (std::size_t c = 0; c < header.size(); ++c)
        if (header[c] == n) return int(c);
    return -1;
  }

  int required(const std::vector<std::string>& names, const std::string& what) const {
    const int c = column(names);
    if (c >= 0) return c;
    std::string alts, have;
    for (const auto& n : names) {
      alts += alts.empty() ? "'" : "' or '";
      alts += n;
    }
    for (const auto& h : header) {
      if (!have.empty()) have += ", ";
      have += h;
    }
    throw geom::InputError(path + ": no column " + alts + "' (" + what +
                           ") in the header; the header has: " + have);
  }

  /// Cell as a number; empty cell → NaN.
  double number(const detail::CsvRecord& r, int c, bool allow_empty) const {
    const std::string cell = detail::trim(r.fields[std::size_t(c)]);
    if (cell.empty()) {
      if (allow_empty) return std::numeric_limits<double>::quiet_NaN();
      throw geom::InputError(path + ": line " + std::to_string(r.line) + ", column '" +
                             header[std::size_t(c)] + "' is empty; give a number");
    }
    double v = 0;
    if (!detail::parse_double(cell, v) || !std::isfinite(v))
      throw geom::InputError(path + ": line " + std::to_string(r.line) + ", column '" +
                             header[std::size_t(c)] + "': '" + cell +
                             "' is not a finite number; write e.g. 85e6");
    return v;
  }
};

Table read_table(const std::string& path, const std::string& what) {
  Table t;
  t.path = path;
  auto records = detail::parse_csv(detail::read_file(path, what), path);
  // Rows of blanks only (e.g. a trailing line of spaces) carry nothing.
  records.erase(std::remove_if(records.begin(), records.end(),
                               [](const detail::CsvRecord& r) {
                                 return std::all_of(r.fields.begin(), r.fields.end(),
                                                    [](const std::string& f) {
                                                      return detail::trim(f).empty();
                                                    });
                               }),
                records.end());
  if (records.empty())
    throw geom::InputError(path + ": no header row; the first line must name the columns");
  for (const auto& h : records.front().fields) {
    t.names.push_back(detail::trim(h));
    t.header.push_back(lower(t.names.back()));
  }
  t.rows.assign(records.begin() + 1, records.end());
  for (const auto& r : t.rows)
    if (r.fields.size() != t.header.size())
      throw geom::InputError(path + ": line " + std::to_string(r.line) + " has " +
                             std::to_string(r.fields.size()) + " cells but the header has " +
                             std::to_string(t.header.size()) + "; fix the commas on that line");
  return t;
}

}  // namespace

void write_summary_csv(const std::string& path, const std::vector<ResultRow>& rows) {
  const auto extras = checked_extra_names(rows);
  std::vector<std::string> header = kSummaryColumns;
  header.insert(header.end(), extras.begin(), extras.end());
  const bool tests = std::any_of(rows.begin(), rows.end(), [](const ResultRow& r) { return r.test != "uniaxial"; });
  if (tests) header.push_back(kTestColumn);
  std::string out = join(header);
  for (const auto& r : rows) {
    std::vector<std::string> cells{r.file,           r.scheme,
                                   format_g10(r.cement_fraction), format_g10(r.ucs),
                                   format_g10(r.youngs_modulus),  format_g10(r.strain_at_peak)};
    for (const auto& name : extras) cells.push_back(format_g10(extra_value(r, name)));
    if (tests) cells.push_back(r.test);
    out += join(cells);
  }
  write_file_atomic(path, out);
}

std::vector<ResultRow> read_summary_csv(const std::string& path) {
  const Table t = read_table(path, "the summary table");
  std::vector<int> fixed;
  for (const auto& name : kSummaryColumns) fixed.push_back(t.required({name}, "summary.csv"));
  std::vector<int> extra_cols;
  int test_col = -1;
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    if (std::find(fixed.begin(), fixed.end(), int(c)) != fixed.end()) continue;
    if (t.names[c] == kTestColumn) test_col = int(c);
    else extra_cols.push_back(int(c));
  }
  std::vector<ResultRow> rows;
  for (const auto& rec : t.rows) {
    ResultRow r;
    r.file = rec.fields[std::size_t(fixed[0])];
    r.scheme = rec.fields[std::size_t(fixed[1])];
    r.cement_fraction = t.number(rec, fixed[2], true);
    r.ucs = t.number(rec, fixed[3], true);
    r.youngs_modulus = t.number(rec, fixed[4], true);
    r.strain_at_peak = t.number(rec, fixed[5], true);
    if (test_col >= 0 && !rec.fields[std::size_t(test_col)].empty()) r.test = rec.fields[std::size_t(test_col)];
    for (int c : extra_cols) {
      const double v = t.number(rec, c, true);
      if (!std::isnan(v)) r.extra.emplace_back(t.names[std::size_t(c)], v);
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

void write_groups_csv(const std::string& path, const std::vector<std::string>& keys,
                      const std::vector<GroupRow>& groups) {
  std::vector<std::string> header = keys;
  for (const char* h : {"n", "ucs_mean_pa", "ucs_std_pa", "youngs_modulus_mean_pa",
                        "youngs_modulus_std_pa", "strain_at_peak_mean", "strain_at_peak_std"})
    header.emplace_back(h);
  // Every group of one group_results call has the same extra columns in the same order.
  if (!groups.empty())
    for (const auto& [name, s] : groups.front().extra) {
      header.push_back(name + "_mean");
      header.push_back(name + "_std");
    }
  std::string out = join(header);
  for (const auto& g : groups) {
    if (g.key.size() != keys.size())
      throw geom::InputError("groups.csv: a group has " + std::to_string(g.key.size()) +
                             " key values but " + std::to_string(keys.size()) +
                             " keys were given; pass the keys used for group_results");
    if (g.extra.size() != groups.front().extra.size())
      throw geom::InputError("groups.csv: groups differ in their extra columns; write the "
                             "groups of one group_results call");
    std::vector<std::string> cells = g.key;
    cells.push_back(std::to_string(g.members.size()));
    for (const Statistic* s : {&g.ucs, &g.youngs_modulus, &g.strain_at_peak}) {
      cells.push_back(format_g10(s->mean));
      cells.push_back(format_g10(s->stddev));
    }
    for (const auto& [name, s] : g.extra) {
      cells.push_back(format_g10(s.mean));
      cells.push_back(format_g10(s.stddev));
    }
    out += join(cells);
  }
  write_file_atomic(path, out);
}

void write_campaign_csv(const std::string& path, const std::vector<CampaignRow>& campaign) {
  std::string out = join({"scheme", "cement_fraction", "n", "ucs_mean_pa", "ucs_std_pa",
                          "youngs_modulus_mean_pa", "youngs_modulus_std_pa",
                          "youngs_modulus_extensometer_mean_pa", "youngs_modulus_extensometer_std_pa",
                          "youngs_modulus_extensometer_n", "youngs_modulus_tangent50_mean_pa",
                          "youngs_modulus_tangent50_std_pa", "youngs_modulus_tangent50_n",
                          "youngs_modulus_tangent50_extensometer_mean_pa",
                          "youngs_modulus_tangent50_extensometer_std_pa",
                          "youngs_modulus_tangent50_extensometer_n"});
  for (const CampaignRow& c : campaign) {
    std::vector<std::string> cells{c.scheme, format_g10(c.cement_fraction), std::to_string(c.n)};
    for (const Statistic* s : {&c.ucs, &c.youngs_modulus}) {
      cells.push_back(format_g10(s->mean));
      cells.push_back(format_g10(s->stddev));
    }
    // The moduli a result may lack (no extensometer strain, no tangent) say their own n.
    for (const Statistic* s : {&c.youngs_modulus_extensometer, &c.youngs_modulus_tangent50,
                               &c.youngs_modulus_tangent50_extensometer}) {
      cells.push_back(format_g10(s->mean));
      cells.push_back(format_g10(s->stddev));
      cells.push_back(std::to_string(s->n));
    }
    out += join(cells);
  }
  write_file_atomic(path, out);
}

std::vector<MeasuredPoint> read_measured_csv(const std::string& path) {
  const Table t = read_table(path, "the measured points");
  const int c_phi = t.required({"cement_fraction"}, "cement volume fraction in [0, 1]");
  const int c_ucs = t.required({"ucs_pa", "ucs"}, "UCS [Pa]");
  const int c_e = t.required({"youngs_modulus_pa", "modulus"}, "Young's modulus [Pa]");
  const int c_ucs_sd = t.column({"ucs_std_pa", "ucs_std"});
  const int c_e_sd = t.column({"youngs_modulus_std_pa", "modulus_std"});
  std::vector<MeasuredPoint> out;
  for (const auto& rec : t.rows) {
    const std::string at = path + ": line " + std::to_string(rec.line) + ": ";
    MeasuredPoint p;
    p.cement_fraction = t.number(rec, c_phi, false);
    if (p.cement_fraction < 0 || p.cement_fraction > 1)
      throw geom::InputError(at + "cement_fraction " + format_g10(p.cement_fraction) +
                             " is outside [0, 1]; give a fraction, not percent (15 % = 0.15)");
    p.ucs = t.number(rec, c_ucs, true);
    p.youngs_modulus = t.number(rec, c_e, true);
    if (c_ucs_sd >= 0) p.ucs_std = t.number(rec, c_ucs_sd, true);
    if (c_e_sd >= 0) p.youngs_modulus_std = t.number(rec, c_e_sd, true);
    if (std::isnan(p.ucs) && std::isnan(p.youngs_modulus))
      throw geom::InputError(at + "neither UCS nor modulus is given; fill one or drop the line");
    if (p.ucs <= 0 || p.youngs_modulus <= 0)
      throw geom::InputError(at + "UCS and modulus must be > 0 Pa (got " + format_g10(p.ucs) +
                             ", " + format_g10(p.youngs_modulus) + ")");
    if (p.ucs_std < 0 || p.youngs_modulus_std < 0)
      throw geom::InputError(at + "a standard deviation is negative; give it as ≥ 0 Pa");
    out.push_back(p);
  }
  if (out.empty())
    throw geom::InputError(path + ": the header has no data rows below it; add measured points");
  return out;
}

}  // namespace pd
