#pragma once
/// @file make_report.hpp
#include <string>
#include <vector>

#include "pd/curve_analysis.hpp"
#include "pd/paper_check.hpp"
#include "pd/plot.hpp"
#include "pd/report.hpp"

namespace pd {

/// What `postproc` does with a set of result files.
struct ReportOptions {
  std::vector<std::string> group_by{"scheme", "cement_fraction"};  ///< groups.csv keys
  std::string measured;  ///< CSV of measured points to add to the plots ("" = none)
  CurveOptions curve;    ///< UCS / modulus window (DESIGN §3.6)
  PlotOptions plot;      ///< look of the PNGs
  bool plots = true;     ///< draw the PNGs (needs gnuplot)
  /// Check the paper's claims on campaign.csv (paper_check) and write paper_check.txt.
  bool paper_check = false;
};

/// What make_report found and wrote.
struct Report {
  std::vector<ResultRow> rows;      ///< one per result, in the order given; file relative to the report folder
  /// By ReportOptions::group_by; the extra statistics only those groups.csv reports
  /// (achieved cement fraction, extensometer Ē), not the runs' cost or the fits' bookkeeping.
  std::vector<GroupRow> groups;
  std::vector<std::string> names;   ///< one per result: the stem of its .xmf files (result_names)
  std::vector<std::string> files;   ///< everything written, relative to the report folder
  /// What a reader should know that did not stop the report, e.g. a result without a frame at
  /// its peak, whose _peak.xmf shows the nearest frame.
  std::vector<std::string> warnings;
  std::vector<CampaignRow> campaign;  ///< campaign.csv: per scheme and cement fraction
  std::vector<ClaimCheck> claims;     ///< with ReportOptions::paper_check: paper_check.txt
};

/// Analyses result files and writes the report folder (DESIGN §6, docs/postproc.md):
/// summary.csv (file relative to the report folder, scheme, cement fraction, UCS, E, strain
/// at peak, …; cement fraction the target one, for an uncemented body its material's cement
/// share), groups.csv (n and mean, std of the physics per group), campaign.csv (per scheme
/// and cement fraction: n, UCS and the four moduli), stress_strain.png, ucs_vs_cement.png,
/// modulus_vs_cement.png, per cemented scheme stress_strain_<scheme>.png (each curve by
/// fraction and seed) and damage_<scheme>.png (the damage at the peak and end frames of the
/// first seed of each fraction, seen through and in a section through the axis; results with
/// frames only), all with their .dat (.raw)/.gp; with ReportOptions::paper_check
/// paper_check.txt; and per result <name>_peak.xmf /
/// <name>_end.xmf, <name> from result_names (distinct: no result's files overwrite
/// another's): the damage and displacement fields of the frame at the peak row of /history
/// (where the result has no frame there, the nearest one, titled as such, and a warning) and
/// of the last frame, for ParaView; each titled with its step, strain and stress, the grid's
/// time the frame's.
/// @param[in] results #R result.h5 files (pdsolve output)
/// @param[in] dir     report folder, created if absent
/// @param[in] opt     options
/// @throws geom::InputError naming the file for a result that is unreadable, has no peak,
///         holds NaNs, or too few rows in the modulus window
Report make_report(const std::vector<std::string>& results, const std::string& dir,
                   const ReportOptions& opt);

}  // namespace pd
