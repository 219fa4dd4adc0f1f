// make_report's snapshots (docs/postproc.md): the states of a run at its peak and its end,
// and the XDMF files that show those frames.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "make_report_detail.hpp"
#include "pd/xdmf.hpp"

namespace pd::detail {

namespace fs = std::filesystem;

namespace {

/// A history column at time `time`: linear in t between the rows around it, exact at a row
/// (pdsolve writes its frames at history rows), the end rows' values outside them.
double history_at(const History& h, const std::string& column, double time) {
  const std::vector<double>& t = h.at("t");
  const std::vector<double>& v = h.at(column);
  const auto hi = std::lower_bound(t.begin(), t.end(), time);
  if (hi == t.begin()) return v.front();
  if (hi == t.end()) return v.back();
  const std::size_t k = static_cast<std::size_t>(hi - t.begin());
  if (t[k] == time) return v[k];
  const double w = (time - t[k - 1]) / (t[k] - t[k - 1]);
  return v[k - 1] + w * (v[k] - v[k - 1]);
}

void write_snapshot(const std::string& xmf, const std::string& h5_rel, std::size_t n, std::size_t k,
                    const State& shown, const std::string& title,
                    std::vector<std::pair<std::string, std::string>> info) {
  XdmfDescription d;
  d.h5_file = h5_rel;
  d.num_points = n;
  d.connectivity = "/points/index";
  d.name = title;
  d.time = shown.t;
  info.insert(info.begin(), {{"result", h5_rel}, {"frame", std::to_string(k)}});
  shown.describe(info, "");
  d.information = std::move(info);
  const std::string g = "/frames/" + std::to_string(k);
  d.static_attributes = {{"damage", g + "/damage", 1, XdmfNumber::f8},
                         {"u", g + "/u", 3, XdmfNumber::f8},
                         {"body", "/points/body", 1, XdmfNumber::i4}};
  write_xdmf(xmf, d);
}

}  // namespace

State peak_state(const History& h, std::size_t row) {
  const bool steps = std::find(h.columns.begin(), h.columns.end(), "step") != h.columns.end();
  State s;
  s.step = steps ? format("step %.0f", h.at("step")[row]) : "row " + std::to_string(row);
  s.t = h.at("t")[row];
  s.strain = h.at("strain")[row];
  s.stress = h.at("stress")[row];
  return s;
}

State frame_state(const Frames& d, std::size_t k) {
  State s;
  s.step = "step " + std::to_string(d.frame_steps[k]);
  s.t = d.frame_times[k];
  s.strain = history_at(d.history, "strain", s.t);
  s.stress = history_at(d.history, "stress", s.t);
  return s;
}

std::size_t peak_frame(const std::vector<double>& times, double t_peak) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < times.size(); ++k)
    if (std::abs(times[k] - t_peak) < std::abs(times[best] - t_peak)) best = k;
  return best;
}

void write_snapshots(const Frames& d, std::size_t peak_row, const std::string& file,
                     const std::string& h5_rel, const std::string& name, const fs::path& dir,
                     Report& rep) {
  const std::size_t n = d.points;
  const State peak = peak_state(d.history, peak_row);
  const std::size_t kp = peak_frame(d.frame_times, peak.t);
  const State at_kp = frame_state(d, kp);
  const bool exact = d.frame_times[kp] == peak.t;
  std::vector<std::pair<std::string, std::string>> info{{"shows", exact ? "peak" : "frame nearest the peak"}};
  std::string title = name + " at the peak: " + peak.text();
  if (!exact) {
    peak.describe(info, "peak_");
    title = name + ", frame nearest the peak: " + at_kp.text() + " (peak: " + peak.text() + ")";
    rep.warnings.push_back(file + ": no frame at the peak (" + peak.text() + "); " + name +
                           "_peak.xmf shows the nearest, " + at_kp.text() +
                           " (for a frame at every /history row, rerun pdsolve with --output-every "
                           "equal to its --history-every)");
  }
  write_snapshot((dir / (name + "_peak.xmf")).string(), h5_rel, n, kp, at_kp, title, info);

  const std::size_t ke = d.frame_times.size() - 1;
  const State end = frame_state(d, ke);
  info = {{"shows", "end"}};
  peak.describe(info, "peak_");
  write_snapshot((dir / (name + "_end.xmf")).string(), h5_rel, n, ke, end,
                 name + " at the end: " + end.text() + " (" + format("%.3g", end.stress / peak.stress) +
                     " σ_c)",
                 info);
  rep.files.push_back(name + "_peak.xmf");
  rep.files.push_back(name + "_end.xmf");
}

}  // namespace pd::detail
