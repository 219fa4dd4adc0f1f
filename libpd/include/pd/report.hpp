#pragma once
/// @file report.hpp
/// Rows of results (one per result file) and their grouping into sweep points (mean ± sample
/// standard deviation per scheme and cement fraction), as `postproc` writes them to
/// summary.csv and groups.csv (DESIGN.md §6). CSV I/O is in report_csv.hpp.
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace pd {

/// One analysed result: a row of summary.csv.
struct ResultRow {
  std::string file;    ///< result file, as the user named it
  std::string scheme;  ///< none | bonds | clogs | clogs-defects (/sample/scheme)
  /// Cement volume fraction [-] the row is grouped by. Use the nominal (target) fraction of
  /// the sweep so that the samples of one sweep point share a group; the achieved fraction
  /// can go in an extra column.
  double cement_fraction = std::numeric_limits<double>::quiet_NaN();
  double ucs = std::numeric_limits<double>::quiet_NaN();             ///< σ_c [Pa]
  double youngs_modulus = std::numeric_limits<double>::quiet_NaN();  ///< Ē [Pa]
  double strain_at_peak = std::numeric_limits<double>::quiet_NaN();  ///< [-]
  /// uniaxial | brazilian (/sample@test). summary.csv has a `test` column, after the extra
  /// ones, only when a row is not uniaxial (a uniaxial table is as it was before the test).
  std::string test = "uniaxial";
  /// Free-form numeric columns (name, value), written after the fixed ones in the order in
  /// which the names first appear over all rows; NaN (or a name missing from a row) is an
  /// empty cell. E.g. {"achieved_cement_fraction", 0.1497}, {"r_squared", 0.9993}.
  std::vector<std::pair<std::string, double>> extra;
};

/// Mean, sample standard deviation and count of one quantity over a group.
struct Statistic {
  double mean = std::numeric_limits<double>::quiet_NaN();
  /// Sample standard deviation (divisor n − 1); NaN when n < 2.
  double stddev = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;  ///< values that entered (NaN values are left out)
};

/// One group of rows sharing the values of the group keys: a row of groups.csv.
struct GroupRow {
  /// #keys values of the keys, formatted as in summary.csv (numbers `%.10g`: rows whose
  /// values agree to 10 significant digits share a group).
  std::vector<std::string> key;
  std::vector<std::size_t> members;  ///< indices of the group's rows, ascending
  Statistic ucs;                     ///< σ_c [Pa]
  Statistic youngs_modulus;          ///< Ē [Pa]
  Statistic strain_at_peak;          ///< [-]
  /// One statistic per extra column of the rows, in summary.csv's order (n = 0 where no
  /// member has a value).
  std::vector<std::pair<std::string, Statistic>> extra;
};

/// The fixed key names group_results accepts besides the extra columns.
/// file, scheme, cement_fraction.
const std::vector<std::string>& result_key_names();

/// Groups rows by the values of `keys` (`postproc --group-by scheme,cement_fraction`).
///
/// @param[in] rows  #R analysed results
/// @param[in] keys  #K column names: file, scheme, cement_fraction or an extra column
/// @return the groups ordered by their key values (numbers numerically, text
///   lexicographically, first key first); members keep the order of `rows`
/// @throws geom::InputError for an empty, repeated or unknown key (the message lists the
///   known ones)
std::vector<GroupRow> group_results(const std::vector<ResultRow>& rows,
                                    const std::vector<std::string>& keys = {"scheme",
                                                                            "cement_fraction"});

/// One sweep point of the campaign: a row of campaign.csv, the paper-facing table
/// (docs/postproc.md). Always grouped by scheme and cement fraction, whatever `--group-by`
/// says; UCS and Young's modulus both ways from both strains, nothing else.
struct CampaignRow {
  std::string scheme;  ///< none | bonds | clogs | clogs-defects
  double cement_fraction = std::numeric_limits<double>::quiet_NaN();  ///< target fraction [-]
  std::size_t n = 0;   ///< results of the sweep point (seeds)
  Statistic ucs;                             ///< σ_c [Pa]
  Statistic youngs_modulus;                  ///< Ē, 0.4–0.6 σ_c band fit, platen strain [Pa]
  Statistic youngs_modulus_extensometer;     ///< Ē, band fit, extensometer strain [Pa]
  Statistic youngs_modulus_tangent50;        ///< tangent at 0.5 σ_c, platen strain [Pa]
  Statistic youngs_modulus_tangent50_extensometer;  ///< tangent at 0.5 σ_c, extensometer [Pa]
};

/// The campaign table: the rows grouped by (scheme, cement fraction), ordered as
/// group_results orders them (scheme, then fraction numerically). The moduli come from the
/// rows' extra columns `youngs_modulus_extensometer_pa`, `youngs_modulus_tangent50_pa` and
/// `youngs_modulus_tangent50_extensometer_pa` (make_report's names); a row without one, or
/// with NaN, is left out of that statistic (its n is smaller than the group's).
/// @param[in] rows  #R analysed results
/// @return #G sweep points
std::vector<CampaignRow> campaign_table(const std::vector<ResultRow>& rows);

}  // namespace pd
