// pdsolve: explicit LPS peridynamics with damage; uniaxial compression of a sample between
// platens (DESIGN.md §3, §6).
#include <signal.h>

#include <csignal>
#include <cstdio>
#include <map>

#include "cli.hpp"
#include "geom/error.hpp"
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
  CLI::App app{"pdsolve: uniaxial compression of a sample with state-based peridynamics", "pdsolve"};
  cli::Common common;
  std::string input, output, restart, influence = "unit", precision = "single", contact_direction = "centre-line",
              integrator = "verlet", step_bound = "measured", mass_scaling = "off";
  pd::CompressionOptions opt;
  std::string correction = opt.solver.surface_correction == pd::SurfaceCorrection::affine ? "affine" : "none";
  bool no_damage = false, no_partial = false, no_filter = false, no_contact = false, keep_overlap = false;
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
  app.add_option("--strain-rate", opt.strain_rate,
                 "loading strain rate [1/s]; the default is the paper's 0.01/s, the pipelines use 1/s "
                 "(within 0.5 % of the UCS of 0.5/s, docs/pipelines.md)")
      ->capture_default_str();
  app.add_option("--integrator", integrator,
                 "verlet: explicit dynamics at the strain rate; adr: quasi-static load steps relaxed by "
                 "adaptive dynamic relaxation (Kilic & Madenci 2010; docs/solver.md)")
      ->check(CLI::IsMember({"verlet", "adr"}))
      ->capture_default_str();
  app.add_option("--adr-strain-increment", opt.relaxation.strain_increment, "adr: strain per load step [-]")
      ->capture_default_str();
  app.add_option("--adr-tolerance", opt.relaxation.tolerance,
                 "adr: converged when |residual force| <= this x |internal force| [-]")
      ->capture_default_str();
  app.add_option("--adr-max-iterations", opt.relaxation.max_iterations, "adr: iterations per relaxation at most")
      ->capture_default_str();
  app.add_flag("--adr-break-in-iterations", opt.relaxation.break_in_iterations,
               "adr: also break bonds inside the relaxation iterations (Kilic & Madenci's scheme)");
  app.add_option("--adr-max-break-cycles", opt.relaxation.max_break_cycles,
                 "adr: relax-break cycles per load step at most")
      ->capture_default_str();
  app.add_option("--max-strain", opt.max_strain, "stop at this axial strain [-]")->capture_default_str();
  app.add_option("--steps", opt.max_steps, "stop after this many steps (0 = no limit)")->capture_default_str();
  app.add_option("--stop-after-peak", opt.stop_after_peak,
                 "stop after the peak when the stress falls below this fraction of it (0 = never)")
      ->capture_default_str();
  app.add_flag("--no-damage", no_damage, "bonds never break (elastic run)");
  // --platen-friction says which friction it is (pack's --friction is between particles, as
  // --contact-friction here); --friction stays for the scripts that use it.
  app.add_option("--platen-friction,--friction", opt.friction, "platen-sample Coulomb friction coefficient")
      ->capture_default_str();
  app.add_option("--contact-stiffness", opt.contact.stiffness,
                 "touch-aware contact stiffness s [N/m] (c = 18 s/(pi delta^4))")
      ->capture_default_str();
  app.add_option("--contact-friction", opt.contact.friction, "Coulomb friction coefficient between bodies")
      ->capture_default_str();
  app.add_option("--contact-damping", opt.contact.damping_ratio, "contact damping ratio [-]")->capture_default_str();
  cli::length(common,
              app.add_option("--contact-radius", opt.contact.contact_radius,
                             "contact neighbourhood radius r_c [m] (0: 1.5 x point spacing; the paper: the "
                             "horizon, much stiffer and slower, docs/contact.md)")
                  ->capture_default_str(),
              opt.contact.contact_radius, true);
  app.add_option("--contact-direction", contact_direction,
                 "direction of a contact's normal force: centre-line (between the touching points; "
                 "conservative) or surface-normal (the paper's eq. 12; can pump energy, docs/contact.md)")
      ->check(CLI::IsMember({"centre-line", "surface-normal"}))
      ->capture_default_str();
  app.add_flag("--keep-initial-overlap", keep_overlap,
               "points of different bodies closer than touching at the start keep their radii (default: "
               "the radii shrink so the sample starts free of contact, docs/contact.md)");
  app.add_option("--contact-stiffness-cap", opt.contact.stiffness_cap,
                 "cap each contact's stiffness at this multiple of the points' PD bond stiffness, so that "
                 "stiff contacts of a small horizon do not cut the time step (0 = no cap; docs/profile.md)")
      ->capture_default_str();
  app.add_option("--contact-step-bound", step_bound,
                 "what bounds the time step for the contact: measured (the contacts engaged at each step; the "
                 "step starts at the bonds' and is lowered as contacts form) or estimate (fixed, every surface "
                 "point pressed flat; 1.4-2x smaller). adr always uses the estimate (docs/profile.md)")
      ->check(CLI::IsMember({"estimate", "measured"}))
      ->capture_default_str();
  app.add_flag("--no-contact", no_contact,
               "no contact between bodies nor repulsion across broken bonds (rigid platens only)");
  app.add_option("--ramp-time", opt.ramp_time,
                 "length of the smooth start of the platen speed [s] (< 0: 10 wave transit times)")
      ->capture_default_str();
  app.add_option("--history-every", opt.history_every, "steps per /history row (0: about 2000 rows)")
      ->capture_default_str();
  app.add_option("--output-every", opt.output_every,
                 "steps per output frame (0: 17-32 frames at equal steps over the steps the run reaches, "
                 "the interval doubling from the history's; docs/pdsolve.md). Either way also a frame at "
                 "the peak row and at the last step")
      ->capture_default_str();
  app.add_option("--checkpoint", opt.checkpoint, "checkpoint file (default: OUTPUT.ckpt.h5)");
  app.add_option("--checkpoint-every", opt.checkpoint_every, "steps between checkpoints (0: by time)")
      ->capture_default_str();
  app.add_option("--checkpoint-minutes", opt.checkpoint_minutes,
                 "wall minutes between checkpoints (0: by steps only)")
      ->capture_default_str();
  app.add_flag("--keep-checkpoint", opt.keep_checkpoint, "keep the checkpoint after a finished run");
  cli::length(common,
              app.add_option("--horizon", opt.solver.horizon, "PD horizon [m] (0: the materials')")
                  ->capture_default_str(),
              opt.solver.horizon, true);
  app.add_option("--influence", influence, "influence function: unit (omega = 1) or inverse (delta/|xi|)")
      ->check(CLI::IsMember({"unit", "inverse"}))
      ->capture_default_str();
  app.add_flag("--no-partial-volumes", no_partial, "count neighbours cut by the horizon in full");
  app.add_option("--surface-correction", correction,
                 "affine (exact for homogeneous deformation at every point: a cylinder's E within 0.3 % of "
                 "the material's) or none (plain LPS, 8 % stiff at the surface, 1.6x faster; docs/solver.md)")
      ->check(CLI::IsMember({"none", "affine"}))
      ->capture_default_str();
  app.add_option("--interface-critical-stretch", opt.solver.interface_critical_stretch,
                 "s_c of rock-cement bonds (< 0: the sample's /sample@interface_critical_stretch, set by cement "
                 "--interface-factor; samples without it: the smaller of the two materials')")
      ->capture_default_str();
  app.add_flag("--lps-step-limit", opt.solver.lps_step_limit,
               "cap the time step also at factor x the LPS stiffness limit of the points of small families "
               "(bodies below the resolution, which the stable estimate misses and which then diverge); slower "
               "where it binds (docs/solver.md)");
  app.add_option("--safety-factor", opt.solver.safety_factor, "time step = factor x stable estimate")
      ->capture_default_str();
  app.add_option("--time-step", opt.solver.time_step, "explicit time step [s] (0: from the safety factor)")
      ->capture_default_str();
  app.add_option("--mass-scaling", mass_scaling,
                 "selective mass scaling: off, bonds (the points whose contact and platen springs would cut "
                 "the step below the bonds' get the inertia to step at it) or a target step in s; "
                 "docs/solver.md")
      ->capture_default_str();
  app.add_option("--max-added-mass", opt.solver.mass_scaling.max_added_mass,
                 "mass scaling: most mass added, as a share of the sample's (beyond it the step is lowered)")
      ->capture_default_str();
  app.add_option("--mass-scaling-safety", opt.solver.mass_scaling.safety_factor,
                 "mass scaling: a heavier point steps at this share of its own stable step")
      ->capture_default_str();
  app.add_option("--precision", precision, "bond-loop records: single (double accumulation) or double")
      ->check(CLI::IsMember({"single", "double"}))
      ->capture_default_str();
  app.add_flag("--no-bond-filter", no_filter,
               "allow bonds whose segment crosses void (skips the Embree segment test)");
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
    opt.integrator = integrator == "adr" ? pd::Integrator::adr : pd::Integrator::verlet;
    opt.solver.damage = !no_damage;
    opt.solver.partial_volumes = !no_partial;
    opt.bond_filter = !no_filter;
    opt.use_contact = !no_contact;
    opt.contact.touch_free_reference = !keep_overlap;
    // ADR's fictitious density takes the static bound: measured only where asked for (it then
    // says why it cannot).
    const bool measured =
        step_bound == "measured" && (opt.integrator != pd::Integrator::adr || app.count("--contact-step-bound"));
    opt.contact.step_bound = measured ? pd::ContactStepBound::measured : pd::ContactStepBound::estimate;
    opt.contact.direction =
        contact_direction == "centre-line" ? pd::ContactDirection::centre_line : pd::ContactDirection::surface_normal;
    opt.solver.influence = influence == "unit" ? pd::Influence::unit : pd::Influence::inverse_length;
    opt.solver.surface_correction =
        correction == "affine" ? pd::SurfaceCorrection::affine : pd::SurfaceCorrection::none;
    opt.solver.precision =
        precision == "double" ? pd::Precision::double_precision : pd::Precision::single_precision;
    opt.solver.mass_scaling.enabled = mass_scaling != "off";
    if (mass_scaling != "off" && mass_scaling != "bonds") {
      std::size_t used = 0;
      double target = 0;
      try {
        target = std::stod(mass_scaling, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != mass_scaling.size() || !(target > 0))
        throw geom::InputError("--mass-scaling " + mass_scaling +
                               ": give off, bonds, or a target time step in seconds (e.g. 1e-7)");
      opt.solver.mass_scaling.time_step = target;
    }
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
