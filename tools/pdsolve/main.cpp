// pdsolve: explicit LPS peridynamics with damage; uniaxial compression of a sample between
// platens (DESIGN.md §3, §6).
#include <signal.h>

#include <csignal>
#include <cmath>
#include <cstdio>

#include "cli.hpp"
#include "geom/error.hpp"
#include "option_cli.hpp"
#include "pd/compression_options_table.hpp"
#include "pd/compression_run.hpp"
#include "pd/mpi_session.hpp"

namespace {

// Exit status of a run stopped by SIGTERM or SIGINT after writing its checkpoint (docs/pdsolve.md):
// apart from 1 (failed) and from 128 + signal (killed before it could checkpoint).
constexpr int stopped_status = 3;

volatile std::sig_atomic_t stop_signal = 0;

// Only records the signal: the step loop checks it, finishes the step and checkpoints. Later
// signals change nothing: one stop often arrives twice (a signal to the process group that a
// parent, make or mpirun, also forwards), and the second must not kill the checkpoint.
extern "C" void on_stop_signal(int sig) {
  if (stop_signal == 0) stop_signal = sig;
}

void install_stop_handlers() {
  struct sigaction a {};
  a.sa_handler = on_stop_signal;
  sigemptyset(&a.sa_mask);
  // Restart interrupted system calls, so that a signal during HDF5 I/O does not fail it.
  a.sa_flags = SA_RESTART;
  sigaction(SIGTERM, &a, nullptr);
  sigaction(SIGINT, &a, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun every rank runs the same run on its share of the sample (docs/mpi.md).
  pd::MpiSession mpi(argc, argv);
  // After MPI_Init, so that these handlers are the ones in place.
  install_stop_handlers();
  cli::keep_freed_memory();
  CLI::App app{"pdsolve: uniaxial compression of a sample with state-based peridynamics", "pdsolve"};
  cli::Common common;
  std::string input, output, restart;
  pd::CompressionOptions opt;
  auto* in = app.add_option("sample", input, "sample.h5 written by cement");
  app.add_option("-o,--output", output, "result.h5 (with result.xmf for ParaView)")->required();
  auto* rs = app.add_option("--restart", restart,
                            "continue the run saved in this checkpoint (its physics options are "
                            "used; stopping rules and checkpoint options may change)");
  in->excludes(rs);
  bool continue_run = false;
  app.add_flag("--continue", continue_run,
               "when the run's checkpoint (--checkpoint, default OUTPUT.ckpt.h5) exists and is newer than the "
               "sample, continue from it (it must have this command line's physics options); else start. "
               "Also set by PDSOLVE_CONTINUE=1 (the Slurm sweep's jobs, docs/pipelines.md)")
      ->envname("PDSOLVE_CONTINUE");
  // The run's options: one entry each in pd/compression_options_table.hpp.
  cli::add_options(app, common, pd::compression_option_table(), opt);
  cli::add_common(app, common);
  bool interrupted = false;
  const int status = cli::run(app, common, argc, argv, [&] {
    if (mpi.size() > 1 && !pd::MpiSession::available())
      throw geom::InputError("launched as " + std::to_string(mpi.size()) +
                             " processes by mpirun, but this pdsolve was built without MPI: each would write "
                             "the same file; rebuild with libopenmpi-dev (docs/mpi.md) or run one process");
    // Only rank 0 reports.
    const bool quiet = common.quiet || mpi.rank() != 0;
    if (input.empty() && restart.empty())
      throw geom::InputError("give a sample.h5, or --restart CHECKPOINT");
    // ADR's fictitious density takes the static bound: measured only where asked for (it then
    // says why it cannot).
    if (opt.integrator == pd::Integrator::adr && !app.count("--contact-step-bound"))
      opt.contact.step_bound = pd::ContactStepBound::estimate;
    // Progress towards --max-strain (or --steps, whichever is nearer); the post-peak stop
    // usually comes first.
    cli::Progress bar("pdsolve", app.count("--steps") && opt.max_steps > 0 ? "% (of strain or steps)" : "strain %",
                      100.0, quiet, true);
    auto progress = [&](const pd::CompressionProgress& p) {
      char extra[160];
      std::snprintf(extra, sizeof extra, "step %llu, stress %.2f MPa (peak %.2f), %zu broken bonds",
                    static_cast<unsigned long long>(p.m.step), p.m.stress / 1e6, p.peak_stress / 1e6,
                    p.m.broken_bonds);
      bar.update(100.0 * p.done, extra);
    };
    auto stop_requested = [] { return stop_signal != 0; };
    pd::CompressionSummary s;
    if (restart.empty() && continue_run) {
      s = pd::continue_compression(input, output, opt, common.creator, progress, stop_requested);
    } else if (restart.empty()) {
      s = pd::run_compression(input, output, opt, common.creator, progress, stop_requested);
    } else {
      pd::ResumeOptions r;
      if (app.count("--max-strain")) r.max_strain = opt.max_strain;
      if (app.count("--steps")) r.max_steps = opt.max_steps;
      if (app.count("--stop-after-peak")) r.stop_after_peak = opt.stop_after_peak;
      r.checkpoint = opt.checkpoint;
      r.checkpoint_every = opt.checkpoint_every;
      r.checkpoint_minutes = opt.checkpoint_minutes;
      r.keep_checkpoint = opt.keep_checkpoint;
      s = pd::resume_compression(restart, output, r, common.creator, progress, stop_requested);
    }
    if (s.interrupted) {
      interrupted = true;
      // Even with --quiet: the run is not done, and this says how to finish it. The newline
      // ends a progress line a terminal shows.
      if (mpi.rank() == 0)
        std::fprintf(stderr,
                     "%spdsolve: stopped by %s after step %llu: checkpoint %s written, %s not; continue with\n"
                     "  pdsolve --restart %s -o %s\n"
                     "or the same command with --continue\n",
                     quiet ? "" : "\n", stop_signal == SIGINT ? "SIGINT" : "SIGTERM",
                     static_cast<unsigned long long>(s.steps),
                     s.checkpoint.c_str(), output.c_str(), s.checkpoint.c_str(), output.c_str());
      return;
    }
    if (!quiet && !s.resumed_from.empty())
      std::fprintf(stderr, "pdsolve: continued from the checkpoint %s\n", s.resumed_from.c_str());
    char line[400];
    std::snprintf(line, sizeof line,
                  "%s: %zu points, %zu bonds, %llu steps of %.3g s, UCS %.3f MPa at strain %.4g "
                  "(stop: %s), loop %.1f s = %.0f M bond updates/s, peak memory %.0f MB",
                  output.c_str(), s.points, s.bonds, static_cast<unsigned long long>(s.steps),
                  s.time_step, s.peak_stress / 1e6, s.peak_strain, pd::to_string(s.reason),
                  s.loop_wall_time, s.bond_updates_per_second / 1e6, s.peak_memory / 1e6);
    bar.finish(line);
    if (!quiet && s.time_step_changes > 0)
      std::fprintf(stderr,
                   "pdsolve: the engaged contacts lowered the step %llu times, from %.3g s to %.3g s (%.2fx)\n",
                   static_cast<unsigned long long>(s.time_step_changes), s.initial_time_step, s.time_step,
                   s.initial_time_step / s.time_step);
    if (!quiet && s.fast_factor != 1) {
      if (std::isfinite(s.slow_down_time))
        std::fprintf(stderr,
                     "pdsolve: rate schedule: %g x the strain rate up to strain %.4g (t = %.3g s), the strain rate "
                     "after (docs/solver.md §6)\n",
                     s.fast_factor, s.slow_down_strain, s.slow_down_time);
      else
        std::fprintf(stderr,
                     "pdsolve: warning: rate schedule: no bond broke, so the whole run loaded at %g x the strain "
                     "rate (docs/solver.md §6)\n",
                     s.fast_factor);
    }
    if (!quiet && s.mass_scaled_points > 0)
      std::fprintf(stderr,
                   "pdsolve: mass scaling made %zu points heavier, %.3g %% of the sample's mass added "
                   "(docs/solver.md §5)\n",
                   s.mass_scaled_points, 100.0 * s.added_mass_fraction);
    if (!quiet && s.mass_scaled_points == 0 && s.stable_time_step > 0 &&
        s.stable_time_step_bonds > 1.05 * s.stable_time_step)
      std::fprintf(stderr,
                   "pdsolve: the step is set by contact and platen stiffness: stable estimate %.3g s, %.1fx below "
                   "the bonds' own %.3g s (docs/profile.md: what the contact cap trades for it)\n",
                   s.stable_time_step, s.stable_time_step_bonds / s.stable_time_step, s.stable_time_step_bonds);
    if (mpi.rank() == 0 && s.stiff_points > 0 && !opt.solver.lps_step_limit)
      std::fprintf(stderr,
                   "pdsolve: warning: %llu points have a bonded family too small for the horizon: the step %.3g s "
                   "is above %.2g x their LPS stability limit %.3g s, and such points diverge once disturbed. "
                   "--lps-step-limit caps the step there; cement --min-cement-body drops cement bodies below the "
                   "resolution (docs/solver.md)\n",
                   static_cast<unsigned long long>(s.stiff_points), s.initial_time_step, opt.solver.safety_factor,
                   s.stable_time_step_lps);
    else if (s.stiff_points > 0 && !quiet)
      std::fprintf(stderr,
                   "pdsolve: %llu points of small families capped the step at %.2g x their LPS stability limit: "
                   "%.3g s (docs/solver.md)\n",
                   static_cast<unsigned long long>(s.stiff_points), opt.solver.safety_factor, s.initial_time_step);
    if (!quiet && s.parallel.ranks > 1)
      std::fprintf(stderr,
                   "pdsolve: MPI %d ranks: work (points x bonds) imbalance %.3f, loop compute-time imbalance %.3f, "
                   "communication %.1f %% of the loop (max rank %.1f %%), %.0f ghosts, %.1f messages and %.0f kB "
                   "of ghost updates per step\n",
                   s.parallel.ranks, s.parallel.work_imbalance, s.parallel.time_imbalance,
                   100.0 * s.parallel.communication_share, 100.0 * s.parallel.communication_share_max,
                   s.parallel.ghost_points, s.parallel.messages_per_step, s.parallel.ghost_bytes_per_step / 1e3);
    if (!quiet) {
      const pd::LoopTimes& t = s.loop_times;
      const double total = t.bonds + t.contact + t.platens + t.integration + t.energy + t.output + t.other;
      auto pc = [&](double v) { return total > 0 ? 100.0 * v / total : 0.0; };
      std::fprintf(stderr,
                   "pdsolve: loop time by phase: bonds %.1f s (%.0f %%), contact %.1f s (%.0f %%), platens %.1f s "
                   "(%.0f %%), integration %.1f s (%.0f %%), history energy %.1f s (%.0f %%), output %.1f s "
                   "(%.0f %%), other %.1f s (%.0f %%); setup %.1f s\n",
                   t.bonds, pc(t.bonds), t.contact, pc(t.contact), t.platens, pc(t.platens), t.integration,
                   pc(t.integration), t.energy, pc(t.energy), t.output, pc(t.output), t.other, pc(t.other),
                   s.setup_wall_time);
      if (opt.integrator == pd::Integrator::adr || s.relaxation.load_steps > 0)
        std::fprintf(stderr,
                     "pdsolve: adr: %llu load steps, %llu relaxations (%llu unconverged), %llu break cycles\n",
                     static_cast<unsigned long long>(s.relaxation.load_steps),
                     static_cast<unsigned long long>(s.relaxation.relaxations),
                     static_cast<unsigned long long>(s.relaxation.unconverged),
                     static_cast<unsigned long long>(s.relaxation.break_cycles));
    }
  });
  if (status == 0 && interrupted) {
    // Every rank stopped at the same step and checkpointed together: no abort is needed.
    mpi.finish(0);
    return stopped_status;
  }
  mpi.finish(status);
  return status;
}
