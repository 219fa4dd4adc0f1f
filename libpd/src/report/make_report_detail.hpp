#pragma once
/// @file make_report_detail.hpp (private)
/// The steps of make_report (make_report*.cpp) and what they share: a result's history and
/// frames, the state a snapshot or picture shows, and the report's pictures.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "pd/make_report.hpp"
#include "pd/plot.hpp"
#include "pd/result_file.hpp"

namespace pd::detail {

inline std::string format(const char* fmt, double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

inline std::string percent(double fraction) { return format("%.4g %%", 100.0 * fraction); }

/// One state of a run as a snapshot shows it.
struct State {
  std::string step;  ///< "step 1234", or "row R" for a history without steps
  double t = 0;      ///< [s]
  double strain = 0; ///< platen strain [-]
  double stress = 0; ///< [Pa]

  std::string text() const {
    return step + ", ε = " + percent(strain) + ", σ = " + format("%.4g MPa", 1e-6 * stress);
  }
  void describe(std::vector<std::pair<std::string, std::string>>& info, const std::string& prefix) const {
    info.insert(info.end(), {{prefix + "step", step},
                             {prefix + "time_s", format("%.10g", t)},
                             {prefix + "strain", format("%.10g", strain)},
                             {prefix + "stress_pa", format("%.10g", stress)}});
  }
};

/// What the snapshots of one result need: its history and frame list, not its model.
struct Frames {
  std::size_t points = 0;                 ///< N
  History history;
  std::vector<std::int64_t> frame_steps;  ///< #F
  std::vector<double> frame_times;        ///< #F [s]
};

/// The peak row of the history.
State peak_state(const History& h, std::size_t row);

/// Frame k of a result.
State frame_state(const Frames& d, std::size_t k);

/// The frame at the peak row's time, else the nearest one.
std::size_t peak_frame(const std::vector<double>& times, double t_peak);

/// Writes <name>_peak.xmf (the frame at the peak row; where the result has none there, the
/// nearest frame, titled as such) and <name>_end.xmf (the last frame) into `dir`; adds them
/// to rep.files and, for a peak without its frame, a warning to rep.warnings.
void write_snapshots(const Frames& d, std::size_t peak_row, const std::string& file,
                     const std::string& h5_rel, const std::string& name, const std::filesystem::path& dir,
                     Report& rep);

/// stress_strain_<scheme>.png per cemented scheme (paper Figs. 16, 19): a colour per
/// fraction, each curve labelled by its fraction and, where the sweep point has several
/// results, its seed (its name where seeds repeat), a dash pattern per seed.
void plot_scheme_curves(const std::vector<CurveSeries>& curves, const std::vector<SampleInfo>& samples,
                        const std::filesystem::path& out, const PlotOptions& opt, Report& rep);

/// damage_<scheme>.png per cemented scheme (paper Fig. 20): a column per cement fraction,
/// the uniaxial result of its smallest seed among those with frames (the first given where
/// seeds tie).
void plot_damage_sheets(const std::vector<std::string>& results, const std::vector<SampleInfo>& samples,
                        const std::vector<Frames>& frames, const std::vector<CurveAnalysis>& analyses,
                        const std::filesystem::path& out, const PlotOptions& opt, Report& rep);

/// The Brazilian discs' pictures: load_displacement.png (P against the platens' approach,
/// ASTM D3967 §9) and damage_brazilian.png (the failure pattern: a column per disc with
/// frames, seen along the disc's axis, the section its mid-plane).
void plot_brazilian(const std::vector<std::string>& results, const std::vector<SampleInfo>& samples,
                    const std::vector<Frames>& frames, const std::vector<CurveAnalysis>& analyses,
                    const std::filesystem::path& out, const PlotOptions& opt, Report& rep);

}  // namespace pd::detail
