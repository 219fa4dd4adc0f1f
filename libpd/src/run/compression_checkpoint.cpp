// The checkpoint state of a compression run (compression_run_detail.hpp): what a restart needs
// to continue bit for bit, and its check against the model and options it resumes.
#include <string>

#include "compression_run_detail.hpp"
#include "geom/error.hpp"
#include "geom/wall_timer.hpp"

namespace pd::detail {

using geom::InputError;

CheckpointState to_state(const Run& r, double loop_time) {
  // Under MPI the serial run's snapshot, on rank 0.
  const SolverSnapshot s = r.dist ? r.dist->global_snapshot(*r.sim) : r.sim->snapshot();
  CheckpointState st;
  st.f8["u"] = s.state.u;
  st.f8["v"] = s.state.v;
  st.f8["a"] = s.state.a;
  st.f8["time"] = {s.state.time};
  st.f8["time_step"] = {s.time_step};
  st.f8["time_base"] = {s.time_base};
  st.u8["step_base"] = {s.step_base};
  if (!s.inertia.empty()) {
    st.f8["inertia"] = s.inertia;
    st.f8["added_mass"] = {s.added_mass};
  }
  for (std::size_t k = 0; k < s.force_history.size(); ++k)
    st.f8["force_history_" + std::to_string(k)] = s.force_history[k];
  const UniaxialState& u = r.test->state();
  st.f8["peak"] = {u.peak_stress, u.peak_strain};
  st.f8["slowed_at"] = {u.slowed_at};
  st.f8["loop_wall_time"] = {loop_time};
  st.u8["step"] = {s.state.step};
  st.u8["topology_hash"] = {s.topology_hash};
  st.u8["peak_step"] = {u.peak_step};
  st.u8["force_histories"] = {s.force_history.size()};
  st.u1["intact"] = s.intact;
  // The cached peak frame: a restarted run writes the same one.
  st.f8["peak_row_stress"] = {r.peak_row_stress};
  if (r.peak_frame) {
    const Frame& f = *r.peak_frame;
    st.f8["peak_frame_u"] = f.u;
    st.f8["peak_frame_v"] = f.v;
    st.f8["peak_frame_damage"] = f.damage;
    st.f8["peak_frame_contact_force"] = f.contact_force;
    st.f8["peak_frame_time"] = {f.t};
    st.u8["peak_frame_step"] = {static_cast<std::uint64_t>(f.step)};
  }
  // The adaptive frame schedule: its interval and the clocks of the frames the checkpoint
  // holds, so that a restart drops and writes the frames the uninterrupted run does.
  if (r.frames.adaptive()) {
    st.u8["frame_interval"] = {r.frames.interval()};
    st.u8["frame_clocks"] = r.frames.clocks();
  }
  return st;
}

double restore_state(Run& r, const CheckpointState& st, const std::string& file) {
  auto f8 = [&](const std::string& k) -> const std::vector<double>& {
    auto it = st.f8.find(k);
    if (it == st.f8.end()) throw InputError(file + ": checkpoint lacks /state/f8/" + k);
    return it->second;
  };
  auto u8 = [&](const std::string& k) {
    auto it = st.u8.find(k);
    if (it == st.u8.end() || it->second.empty()) throw InputError(file + ": checkpoint lacks /state/u8/" + k);
    return it->second[0];
  };
  SolverSnapshot s;
  s.state.u = f8("u");
  s.state.v = f8("v");
  s.state.a = f8("a");
  s.state.time = f8("time").at(0);
  s.state.step = u8("step");
  s.time_step = f8("time_step").at(0);
  // Added later: a checkpoint without them kept its first Δt.
  if (st.f8.count("time_base")) s.time_base = f8("time_base").at(0);
  if (st.u8.count("step_base")) s.step_base = u8("step_base");
  if (st.f8.count("inertia")) {
    s.inertia = f8("inertia");
    s.added_mass = f8("added_mass").at(0);
  }
  s.topology_hash = u8("topology_hash");
  const std::uint64_t nf = u8("force_histories");
  for (std::uint64_t k = 0; k < nf; ++k) s.force_history.push_back(f8("force_history_" + std::to_string(k)));
  auto it = st.u1.find("intact");
  if (it == st.u1.end()) throw InputError(file + ": checkpoint lacks /state/u1/intact");
  s.intact = it->second;
  if (r.dist)
    r.sim->restore(r.dist->local_snapshot(s, *r.sim));
  else
    r.sim->restore(s);
  UniaxialState u;
  u.peak_stress = f8("peak").at(0);
  u.peak_strain = f8("peak").at(1);
  u.peak_step = u8("peak_step");
  // Added later: a checkpoint without it ran without a rate schedule.
  if (st.f8.count("slowed_at")) u.slowed_at = f8("slowed_at").at(0);
  r.test->restore(u);
  // Added later: a checkpoint without them has no peak frame cached.
  if (st.f8.count("peak_row_stress")) r.peak_row_stress = f8("peak_row_stress").at(0);
  if (st.u8.count("peak_frame_step")) {
    Frame f;
    f.u = f8("peak_frame_u");
    f.v = f8("peak_frame_v");
    f.damage = f8("peak_frame_damage");
    f.contact_force = f8("peak_frame_contact_force");
    f.t = f8("peak_frame_time").at(0);
    f.step = static_cast<std::int64_t>(u8("peak_frame_step"));
    r.peak_frame = std::move(f);
  }
  // A checkpoint of an adaptive schedule; one without it (before 2026-12-24) stored its
  // resolved interval in the run options, and continues with it fixed.
  if (st.u8.count("frame_interval")) {
    const auto clocks = st.u8.find("frame_clocks");
    r.frames.restore(u8("frame_interval"), clocks == st.u8.end() ? std::vector<std::uint64_t>{} : clocks->second,
                     file);
  } else if (r.frames.adaptive()) {
    throw InputError(file + ": checkpoint of adaptive frames lacks /state/u8/frame_interval");
  }
  return f8("loop_wall_time").at(0);
}

}  // namespace pd::detail
