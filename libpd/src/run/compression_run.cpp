// The compression run (pd/compression_run.hpp): the history rows, frames, summary and the drive loop;
// its build (compression_build.cpp) and checkpoint state (compression_checkpoint.cpp) share the Run
// record of compression_run_detail.hpp.
#include "pd/compression_run.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>

#include "compression_run_detail.hpp"
#include "distributed_run.hpp"
#include "geom/error.hpp"
#include "pd/compression_options_table.hpp"
#include "pd/frame_schedule.hpp"
#include "pd/membrane.hpp"
#include "pd/platens.hpp"
#include "pd/read_model.hpp"
#include "pd/result_file.hpp"
#include "geom/wall_timer.hpp"

namespace pd {

namespace {

using geom::InputError;

double peak_memory_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return 1024.0 * static_cast<double>(u.ru_maxrss);  // Linux: kilobytes
}

// The run's options as text, stored in the checkpoint and the result (/history@run_options):
// compression_option_table() records, reads back and checks them.

std::string encode(const CompressionOptions& o) { return compression_option_table().encode(o); }

CompressionOptions decode(const std::string& text, const std::string& file) {
  return compression_option_table().decode(text, file);
}

void check_options(const CompressionOptions& o) { compression_option_table().check(o); }

using detail::Run;
using detail::build;
using detail::restore_state;
using detail::to_state;

void append_row(History& h, const Run& r, const Measurement& m) {
  std::vector<std::pair<std::string, double>> row = {
      {"step", static_cast<double>(m.step)},
      {"t", m.time},
      {"strain", m.strain},
      {"strain_extensometer", m.strain_extensometer},
      {"stress", m.stress},
      {"force_top", m.top_force},
      {"force_bottom", m.bottom_force},
      {"kinetic_energy", m.kinetic_energy},
      {"elastic_energy", m.elastic_energy},
      {"broken_bonds", static_cast<double>(m.broken_bonds)},
      {"contacting_points", static_cast<double>(m.contacts)}};
  if (r.membrane) {
    const double p = r.platens->confining_pressure(m.time);
    const double lateral = r.membrane->lateral_strain(*r.sim);
    row.insert(row.end(), {{"confining_pressure", p},
                           {"deviatoric_stress", m.stress - p},
                           {"strain_lateral", lateral},
                           {"strain_volumetric", 1.0 - (1.0 - m.strain) * (1.0 - lateral) * (1.0 - lateral)}});
  }
  h.append(row);
}

// The frame of a state given in the simulation's order; under MPI gathered on rank 0 (the
// other ranks get the step and time only).
Frame frame_of(const Simulation& sim, detail::DistributedRun* dist, std::int64_t step, double t,
               std::span<const double> u, std::span<const double> v, std::span<const double> damage,
               std::span<const double> external) {
  Frame f;
  f.step = step;
  f.t = t;
  auto to_input = [&](std::span<const double> a, int c) {
    return dist ? dist->to_model_order(a, c) : sim.to_input_order(a, c);
  };
  f.u = to_input(u, 3);
  f.v = to_input(v, 3);
  f.damage = to_input(damage, 1);
  // Contact force per point: the external force density times the volume. The only external
  // forces of a run are the contact and the rigid platens, so this is the contact force.
  const auto& V = sim.points().volume;
  std::vector<double> fc(external.size());
  for (std::size_t i = 0; i < V.size(); ++i)
    for (int k = 0; k < 3; ++k) fc[3 * i + k] = external[3 * i + k] * V[i];
  f.contact_force = to_input(fc, 3);
  return f;
}

// The frame at the current state.
Frame make_frame(const Simulation& sim, detail::DistributedRun* dist) {
  const SolverState& s = sim.state();
  return frame_of(sim, dist, static_cast<std::int64_t>(s.step), s.time, s.u, s.v, sim.damage(),
                  sim.external_force_density());
}

// Holds the current state as the newest peak (Run::PeakState).
void take_peak_state(Run& r) {
  const Simulation& sim = *r.sim;
  const SolverState& s = sim.state();
  Run::PeakState& p = r.peak_state ? *r.peak_state : r.peak_state.emplace();
  p.step = static_cast<std::int64_t>(s.step);
  p.t = s.time;
  p.u.assign(s.u.begin(), s.u.end());
  p.v.assign(s.v.begin(), s.v.end());
  const std::vector<double>& phi = sim.damage();
  p.damage.assign(phi.begin(), phi.end());
  const auto fe = sim.external_force_density();
  p.external.assign(fe.begin(), fe.end());
}

// Makes r.peak_state (if any) r.peak_frame. Collective under MPI: every rank calls it at the
// same point (a checkpoint, the end), since it gathers.
void settle_peak_frame(Run& r) {
  if (!r.peak_state) return;
  const Run::PeakState& p = *r.peak_state;
  r.peak_frame = frame_of(*r.sim, r.dist.get(), p.step, p.t, p.u, p.v, p.damage, p.external);
  r.peak_state.reset();
}

// The frame the schedule wants after the step of `clock`, on every rank (make_frame gathers
// under MPI); where the adaptive interval doubles, the frames between its new multiples go.
void write_scheduled_frame(Run& r, ResultWriter* writer, std::uint64_t clock) {
  const Frame f = make_frame(*r.sim, r.dist.get());
  if (writer) writer->write_frame(f);
  const std::vector<std::size_t> drop = r.frames.add(clock);
  if (writer) writer->drop_frames(drop);
}

// The loop's wall time by phase since `before`.
LoopTimes loop_times(const Run& r, const PhaseTimes& before, double loop, double output_time) {
  const PhaseTimes& t = r.sim->phase_times();
  LoopTimes l;
  l.bonds = t.bond_pass1 + t.bond_pass2 - before.bond_pass1 - before.bond_pass2;
  l.energy = t.energy - before.energy;
  l.integration = t.integration - before.integration;
  // The external forces: the platens are the last one (UniaxialTest adds them); with rigid
  // platens the contact, if any, comes before them; body platens carry the contact.
  for (std::size_t k = 0; k < t.external.size(); ++k) {
    const double dt = t.external[k] - before.external[k];
    const bool last = k + 1 == t.external.size();
    const bool rigid = dynamic_cast<const RigidPlatens*>(r.platens.get()) != nullptr;
    (last && rigid ? l.platens : l.contact) += dt;
  }
  l.output = output_time;
  l.other = loop - l.bonds - l.energy - l.integration - l.contact - l.platens - l.output;
  return l;
}

// The run's numbers at its end that the simulation and the test hold (collective under MPI:
// every rank calls it at the same point).
void read_run(const Run& r, CompressionSummary& out) {
  Simulation& sim = *r.sim;
  out.points = r.model.points.size();
  out.steps = sim.state().step;
  out.time_step = sim.time_step();
  out.initial_time_step = sim.initial_time_step();
  out.time_step_changes = sim.time_step_changes();
  out.added_mass_fraction = sim.added_mass() / sim.model_mass();
  out.mass_scaled_points = sim.mass_scaled_points();
  out.stable_time_step = sim.stable_time_step();
  out.stable_time_step_bonds = sim.bonds_only_time_step();
  out.stable_time_step_lps = sim.lps_step_limit();
  out.stiff_points = sim.stiff_points();
  out.setup_wall_time = r.setup_time;
  out.peak_memory = r.dist ? r.dist->max(peak_memory_bytes()) : peak_memory_bytes();
  out.peak_stress = r.test->state().peak_stress;
  out.peak_strain = r.test->state().peak_strain;
  out.fast_factor = r.opt.rate_schedule.fast_factor;
  out.slow_down_time = r.test->state().slowed_at;
  if (std::isfinite(out.slow_down_time))
    out.slow_down_strain = r.platens->approach(out.slow_down_time) / r.platens->initial_height();
}

// The result's /history attributes: the run's summary numbers, stop reason and options.
Summary summary_attributes(const CompressionSummary& out, const CompressionOptions& o, bool adr, bool dist) {
  Summary s;
  s.numbers = {{"points", static_cast<double>(out.points)},
               {"bonds", static_cast<double>(out.bonds)},
               {"steps", static_cast<double>(out.steps)},
               {"time_step", out.time_step},
               {"stable_time_step", out.stable_time_step},
               {"stable_time_step_bonds", out.stable_time_step_bonds},
               {"stable_time_step_lps", out.stable_time_step_lps},
               {"stiff_points", static_cast<double>(out.stiff_points)},
               {"initial_time_step", out.initial_time_step},
               {"time_step_changes", static_cast<double>(out.time_step_changes)},
               {"added_mass_fraction", out.added_mass_fraction},
               {"mass_scaled_points", static_cast<double>(out.mass_scaled_points)},
               {"loop_wall_time", out.loop_wall_time},
               {"bond_updates_per_second", out.bond_updates_per_second},
               {"setup_wall_time", out.setup_wall_time},
               {"peak_memory", out.peak_memory},
               {"peak_stress", out.peak_stress},
               {"peak_strain", out.peak_strain},
               {"loop_time_bonds", out.loop_times.bonds},
               {"loop_time_contact", out.loop_times.contact},
               {"loop_time_platens", out.loop_times.platens},
               {"loop_time_integration", out.loop_times.integration},
               {"loop_time_energy", out.loop_times.energy},
               {"loop_time_output", out.loop_times.output},
               {"loop_time_other", out.loop_times.other}};
  if (o.rate_schedule.fast_factor != 1) {
    s.numbers["slow_down_time"] = out.slow_down_time;
    s.numbers["slow_down_strain"] = out.slow_down_strain;
  }
  if (adr) {
    s.numbers["adr_load_steps"] = static_cast<double>(out.relaxation.load_steps);
    s.numbers["adr_relaxations"] = static_cast<double>(out.relaxation.relaxations);
    s.numbers["adr_unconverged"] = static_cast<double>(out.relaxation.unconverged);
    s.numbers["adr_break_cycles"] = static_cast<double>(out.relaxation.break_cycles);
  }
  if (dist) {
    const ParallelSummary& p = out.parallel;
    s.numbers["mpi_ranks"] = p.ranks;
    s.numbers["mpi_work_imbalance"] = p.work_imbalance;
    s.numbers["mpi_time_imbalance"] = p.time_imbalance;
    s.numbers["mpi_communication_share"] = p.communication_share;
    s.numbers["mpi_communication_share_max"] = p.communication_share_max;
    s.numbers["mpi_ghost_points"] = p.ghost_points;
    s.numbers["mpi_messages_per_step"] = p.messages_per_step;
    s.numbers["mpi_ghost_bytes_per_step"] = p.ghost_bytes_per_step;
  }
  s.texts = {{"stop_reason", to_string(out.reason)}, {"run_options", encode(o)}};
  return s;
}

/// Steps the run to its end, writing rows, frames and checkpoints; then finishes the file.
/// @param last_frame step of the last frame already written, or -1 for a new run
/// @param writer  the result file; null on the ranks other than 0 under MPI
CompressionSummary drive(Run& r, ResultWriter* writer, History& history, std::int64_t last_frame,
                         double loop_time_before, const std::string& checkpoint,
                         const std::function<void(const CompressionProgress&)>& progress,
                         const StopRequest& stop_requested) {
  Simulation& sim = *r.sim;
  const CompressionOptions& o = r.opt;
  detail::DistributedRun* dist = r.dist.get();
  auto write_frame = [&] {
    const Frame f = make_frame(sim, dist);
    if (writer) writer->write_frame(f);
  };
  if (last_frame < 0) {
    append_row(history, r, r.test->measure(true));
    write_scheduled_frame(r, writer, 0);
    last_frame = 0;
  }
  if (dist) dist->mark_loop_start();
  const std::uint64_t first_step = sim.state().step;
  geom::WallTimer since_checkpoint;
  const PhaseTimes times_before = sim.phase_times();
  double output_time = 0;
  const geom::WallTimer loop_timer;
  // Bond updates done: intact directed bonds × steps, sampled at each history row.
  double updates = 0;
  std::uint64_t last_step = sim.state().step;
  const double directed = static_cast<double>(dist ? dist->global_bonds(sim) : sim.bonds().size());
  const bool adr = o.integrator == Integrator::adr;
  bool interrupted = false;
  auto write_checkpoint = [&] {
    Summary s;
    s.texts["run_options"] = encode(o);
    settle_peak_frame(r);
    const CheckpointState state = to_state(r, loop_time_before + loop_timer.seconds());
    if (writer) writer->write_checkpoint(checkpoint, history, s, state);
    since_checkpoint.restart();
  };
  // Wall-clock checkpoints are decided at the history rows, where the ranks meet anyway.
  bool checkpoint_by_time = false;
  auto observer = [&](const Measurement& m) {
    updates += (directed - 2.0 * static_cast<double>(m.broken_bonds)) * static_cast<double>(m.step - last_step);
    last_step = m.step;
    append_row(history, r, m);
    // A frame at the history row of the peak stress (the report's peak), whatever the frame
    // interval: kept until the run ends, since only then is the peak known. Each rank copies
    // its points' state (Run::PeakState); the frame is made, and gathered, when written.
    if (m.stress > r.peak_row_stress) {
      r.peak_row_stress = m.stress;
      take_peak_state(r);
    }
    checkpoint_by_time =
        o.checkpoint_minutes > 0 && since_checkpoint.seconds() >= 60.0 * o.checkpoint_minutes;
    // Rank 0's clock decides for all, so that every rank joins the checkpoint's gathers.
    if (dist) checkpoint_by_time = dist->decide(checkpoint_by_time);
    if (progress) {
      CompressionProgress p;
      p.m = m;
      p.peak_stress = r.test->state().peak_stress;
      p.done = std::min(1.0, m.strain / o.max_strain);
      if (o.max_steps > 0) p.done = std::max(p.done, static_cast<double>(m.step) / o.max_steps);
      progress(p);
    }
    return true;
  };
  // Frames and checkpoints count steps (adr: load steps) on their own, not only at history
  // rows: an interval that is not a multiple of the history's would otherwise never fire.
  auto after_step = [&](std::uint64_t clock) {
    const geom::WallTimer output_timer;
    if (r.frames.due(clock)) {
      write_scheduled_frame(r, writer, clock);
      last_frame = static_cast<std::int64_t>(sim.state().step);
    }
    bool stop = stop_requested && stop_requested();
    // Under MPI a signal may reach some ranks only, or at different steps: the ranks agree at
    // the history rows (one reduction per row).
    if (dist) stop = clock % o.history_every == 0 && dist->max(stop ? 1.0 : 0.0) > 0;
    const bool by_steps = o.checkpoint_every > 0 && clock % o.checkpoint_every == 0;
    if (by_steps || checkpoint_by_time || stop) write_checkpoint();
    checkpoint_by_time = false;
    output_time += output_timer.seconds();
    interrupted = stop;
    return !stop;
  };
  CompressionSummary out;
  out.reason = adr ? r.test->run_relaxation(o.relaxation, observer, after_step)
                   : r.test->run(observer, after_step);
  out.interrupted = interrupted;
  out.relaxation = r.test->relaxation_totals();
  const double loop = loop_timer.seconds();
  out.loop_times = loop_times(r, times_before, loop, output_time);
  if (!interrupted && last_frame != static_cast<std::int64_t>(sim.state().step)) write_frame();
  if (!interrupted) settle_peak_frame(r);
  if (!interrupted && writer && r.peak_frame) writer->insert_frame(*r.peak_frame);

  read_run(r, out);
  out.bonds = static_cast<std::size_t>(directed);
  out.loop_wall_time = loop_time_before + loop;
  out.bond_updates_per_second = loop > 0 ? updates / loop : 0;
  out.frames = writer ? writer->frames() : 0;
  if (dist) {
    const detail::RankBalance b = dist->balance(sim, loop, sim.state().step - first_step);
    ParallelSummary& p = out.parallel;
    p.ranks = b.ranks;
    p.work_imbalance = b.work_imbalance;
    p.time_imbalance = b.time_imbalance;
    p.communication_share = b.communication_share;
    p.communication_share_max = b.communication_share_max;
    p.ghost_points = b.ghost_points;
    p.messages_per_step = b.messages_per_step;
    p.ghost_bytes_per_step = b.ghost_bytes_per_step;
  }
  out.checkpoint = checkpoint;

  const Summary s = summary_attributes(out, o, adr, dist != nullptr);
  // Interrupted: the checkpoint is the run's only record; the caller drops the writer, which
  // removes the temporary output.
  if (writer && !interrupted) {
    writer->finish(history, s);
    if (!o.keep_checkpoint) std::filesystem::remove(checkpoint);
  }
  return out;
}

std::string checkpoint_path(const CompressionOptions& o, const std::string& output) {
  return o.checkpoint.empty() ? output + ".ckpt.h5" : o.checkpoint;
}

CompressionOptions checkpoint_options(const ResultData& d, const std::string& checkpoint) {
  if (!d.has_state)
    throw InputError(checkpoint + ": holds no /state — a finished result, not a checkpoint");
  auto it = d.summary.texts.find("run_options");
  if (it == d.summary.texts.end())
    throw InputError(checkpoint + ": has no run options (not written by pdsolve?)");
  return decode(it->second, checkpoint);
}

// The first line of `a` that `b` lacks, as "key=a's value, checkpoint: b's value"; "" if equal.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  for (std::string la, lb; std::getline(sa, la);) {
    if (!std::getline(sb, lb)) lb.clear();
    if (la != lb) return la + ", checkpoint: " + lb;
  }
  return "";
}

}  // namespace

CompressionSummary run_compression(const std::string& sample_path, const std::string& output,
                                   const CompressionOptions& opt, const std::string& creator,
                                   const std::function<void(const CompressionProgress&)>& progress,
                                   const StopRequest& stop_requested) {
  check_options(opt);
  Run r;
  r.model = read_model(sample_path, {Stage::sample}, "pdsolve");
  r.opt = opt;
  build(r);
  std::unique_ptr<ResultWriter> writer;
  if (r.root()) writer = std::make_unique<ResultWriter>(output, r.model, creator);
  History history;
  return drive(r, writer.get(), history, -1, 0.0, checkpoint_path(opt, output), progress, stop_requested);
}

CompressionSummary resume_compression(const std::string& checkpoint, const std::string& output,
                                      const ResumeOptions& resume, const std::string& creator,
                                      const std::function<void(const CompressionProgress&)>& progress,
                                      const StopRequest& stop_requested) {
  ResultData d = read_result(checkpoint);
  Run r;
  r.opt = checkpoint_options(d, checkpoint);
  r.model = std::move(d.model);
  if (resume.max_strain) r.opt.max_strain = *resume.max_strain;
  if (resume.max_steps) r.opt.max_steps = *resume.max_steps;
  if (resume.stop_after_peak) r.opt.stop_after_peak = *resume.stop_after_peak;
  r.opt.checkpoint = resume.checkpoint;
  r.opt.checkpoint_every = resume.checkpoint_every;
  r.opt.checkpoint_minutes = resume.checkpoint_minutes;
  r.opt.keep_checkpoint = resume.keep_checkpoint;
  check_options(r.opt);
  build(r);
  const double loop_before = restore_state(r, read_state(checkpoint), checkpoint);
  if (r.frames.adaptive() && r.frames.clocks().size() != d.frame_steps.size())
    throw InputError(checkpoint + ": its frame schedule lists " + std::to_string(r.frames.clocks().size()) +
                     " frames, the file holds " + std::to_string(d.frame_steps.size()) + " (damaged?)");
  std::unique_ptr<ResultWriter> writer;
  if (r.root()) writer = ResultWriter::resume(output, checkpoint, creator);
  History history = d.history;
  // A checkpoint written before the extensometer existed: its rows have no value (NaN).
  const auto& names = history.columns;
  if (history.rows() > 0 && std::find(names.begin(), names.end(), "strain_extensometer") == names.end()) {
    const std::size_t c = history.column("strain_extensometer");
    history.values[c].assign(history.rows(), std::numeric_limits<double>::quiet_NaN());
  }
  const std::int64_t last_frame = d.frame_steps.empty() ? -1 : d.frame_steps.back();
  return drive(r, writer.get(), history, last_frame, loop_before, checkpoint_path(r.opt, output),
               progress, stop_requested);
}

CompressionSummary continue_compression(const std::string& sample_path, const std::string& output,
                                        const CompressionOptions& opt, const std::string& creator,
                                        const std::function<void(const CompressionProgress&)>& progress,
                                        const StopRequest& stop_requested) {
  const std::string checkpoint = checkpoint_path(opt, output);
  std::error_code ec;
  const auto checkpoint_time = std::filesystem::last_write_time(checkpoint, ec);
  // A sample rebuilt after the checkpoint is another run, whatever the options say.
  if (ec || std::filesystem::last_write_time(sample_path) > checkpoint_time)
    return run_compression(sample_path, output, opt, creator, progress, stop_requested);
  check_options(opt);
  const CompressionOptions stored = checkpoint_options(read_result(checkpoint), checkpoint);
  // The physics must be this command line's; the stopping rules and outputs may differ (the
  // history and frame intervals only where the command line leaves them to the run).
  CompressionOptions wanted = opt;
  wanted.max_strain = stored.max_strain;
  wanted.max_steps = stored.max_steps;
  wanted.stop_after_peak = stored.stop_after_peak;
  if (opt.history_every == 0) wanted.history_every = stored.history_every;
  if (opt.output_every == 0) wanted.output_every = stored.output_every;
  const std::string differs = first_difference(encode(wanted), encode(stored));
  if (!differs.empty())
    throw InputError(checkpoint + ": written by a run with other options (" + differs +
                     "): remove it to start over, or drop --continue");
  ResumeOptions r;
  r.max_strain = opt.max_strain;
  r.max_steps = opt.max_steps;
  r.stop_after_peak = opt.stop_after_peak;
  r.checkpoint = opt.checkpoint;
  r.checkpoint_every = opt.checkpoint_every;
  r.checkpoint_minutes = opt.checkpoint_minutes;
  r.keep_checkpoint = opt.keep_checkpoint;
  CompressionSummary s = resume_compression(checkpoint, output, r, creator, progress, stop_requested);
  s.resumed_from = checkpoint;
  return s;
}

}  // namespace pd
