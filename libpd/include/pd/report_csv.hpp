#pragma once
/// @file report_csv.hpp
/// The CSV files of `postproc` (DESIGN.md §6): summary.csv (one row per result), groups.csv
/// (mean, std, n per group) and the user's measured points for the plots. Every file has a
/// header row, fixed column order, numbers as `%.10g`, empty cells for missing values, and is
/// written to a temporary file and renamed.
#include <limits>
#include <string>
#include <vector>

#include "pd/report.hpp"

namespace pd {

/// Writes summary.csv: `file,scheme,cement_fraction,ucs_pa,youngs_modulus_pa,strain_at_peak`
/// then the extra columns (ResultRow::extra).
/// @param[in] path  output file, e.g. "report/summary.csv"
/// @param[in] rows  #R results
/// @throws geom::InputError for an empty extra name, one that repeats a fixed column or
///   appears twice in a row, or a file that cannot be written
void write_summary_csv(const std::string& path, const std::vector<ResultRow>& rows);

/// Reads a summary.csv written by write_summary_csv (columns found by name; others are
/// extra columns).
/// @param[in] path  the file
/// @return #R rows; empty cells are NaN, extras keep the file's column order
/// @throws geom::InputError naming the file, line and column for a missing fixed column, a
///   row with the wrong number of cells or a malformed number
std::vector<ResultRow> read_summary_csv(const std::string& path);

/// Writes groups.csv: the key columns, `n`, then `ucs_mean_pa,ucs_std_pa,
/// youngs_modulus_mean_pa,youngs_modulus_std_pa,strain_at_peak_mean,strain_at_peak_std`, then
/// `<extra>_mean,<extra>_std` for each extra column. n is the number of rows in the group; a
/// std of a group of one is an empty cell.
/// @param[in] path    output file, e.g. "report/groups.csv"
/// @param[in] keys    #K key names given to group_results
/// @param[in] groups  its result
/// @throws geom::InputError when a group's key count differs from #K or the file cannot be
///   written
void write_groups_csv(const std::string& path, const std::vector<std::string>& keys,
                      const std::vector<GroupRow>& groups);

/// Writes campaign.csv, the paper-facing table of the sweep points: `scheme,
/// cement_fraction,n,ucs_mean_pa,ucs_std_pa,youngs_modulus_mean_pa,youngs_modulus_std_pa`, then
/// for each of `youngs_modulus_extensometer`, `youngs_modulus_tangent50` and
/// `youngs_modulus_tangent50_extensometer` its `_mean_pa`, `_std_pa` and `_n` (the results
/// that have the value; less than n for results without an extensometer strain or tangent).
/// Std cells are empty where fewer than two values entered.
/// @param[in] path      output file, e.g. "report/campaign.csv"
/// @param[in] campaign  #G sweep points (campaign_table)
/// @throws geom::InputError when the file cannot be written
void write_campaign_csv(const std::string& path, const std::vector<CampaignRow>& campaign);

/// A measured point (an experiment) to plot next to the simulations.
struct MeasuredPoint {
  double cement_fraction = 0;  ///< cement volume fraction [-], in [0, 1]
  double ucs = std::numeric_limits<double>::quiet_NaN();             ///< σ_c [Pa]; NaN: not given
  double youngs_modulus = std::numeric_limits<double>::quiet_NaN();  ///< Ē [Pa]; NaN: not given
  double ucs_std = std::numeric_limits<double>::quiet_NaN();             ///< [Pa]; NaN: none
  double youngs_modulus_std = std::numeric_limits<double>::quiet_NaN();  ///< [Pa]; NaN: none
};

/// Reads measured points from CSV. Header names (case-insensitive): `cement_fraction`
/// (required, a fraction in [0, 1], not percent), `ucs_pa` or `ucs` [Pa] and
/// `youngs_modulus_pa` or `modulus` [Pa] (both columns required; a cell may be empty when that
/// value was not measured), optional `ucs_std_pa`/`ucs_std` and
/// `youngs_modulus_std_pa`/`modulus_std` [Pa]. Other columns are ignored; lines starting
/// with '#' are comments.
/// @param[in] path  the file, e.g. data/experiments/paper_measured.csv
/// @return #P points in file order
/// @throws geom::InputError naming the file, line and column for a missing column, a
///   malformed or out-of-range number (fraction outside [0, 1], UCS or modulus ≤ 0, std < 0),
///   a row with neither UCS nor modulus, or a file without data rows
std::vector<MeasuredPoint> read_measured_csv(const std::string& path);

}  // namespace pd
