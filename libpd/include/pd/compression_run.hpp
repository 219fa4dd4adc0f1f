#pragma once
/// @file compression_run.hpp
/// A whole `pdsolve` run: sample.h5 → uniaxial compression → result.h5 with history, frames,
/// summary and XDMF sidecar; checkpoints on the way and restart from them (DESIGN.md §2,
/// §3.5, §6).
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "pd/contact.hpp"
#include "pd/loading.hpp"
#include "pd/simulation.hpp"

namespace pd {

/// How the run advances (pdsolve --integrator).
enum class Integrator {
  verlet,  ///< explicit velocity Verlet at the physical strain rate (DESIGN §3.5)
  adr,     ///< quasi-static load steps, each relaxed by adaptive dynamic relaxation
};

/// Everything that defines a run. Stored in checkpoints, so that a restart continues the
/// same run whatever its command line says (apart from the stopping rules and outputs).
struct CompressionOptions {
  SolverOptions solver;
  Integrator integrator = Integrator::verlet;
  /// The quasi-static path's options (integrator adr); its strain is then the platen
  /// approach of the load steps, and ε̇ only maps it to the boundary's time.
  RelaxationOptions relaxation;
  double strain_rate = 0.01;     ///< ε̇ [1/s] (paper §5.1)
  double friction = 0.5;         ///< platen–sample Coulomb μ (rigid planes or platen bodies)
  /// Touch-aware contact between the bodies (DESIGN §3.4); its platen_friction is `friction`.
  ContactOptions contact;
  /// false: no contact between bodies nor repulsion across broken bonds (rigid platens only).
  bool use_contact = true;
  double ramp_time = -1;         ///< speed ramp [s]; < 0: RigidPlatenOptions' default
  /// Fast loading until the sample starts to break (explicit runs); none by default.
  RateSchedule rate_schedule;
  double max_strain = 0.01;      ///< stop at this strain (--max-strain)
  std::uint64_t max_steps = 0;   ///< stop after this many steps; 0: no limit (--steps)
  double stop_after_peak = 0.7;  ///< stop when σ < this × peak after the peak; 0: never
  /// steps (adr: load steps) per /history row; 0: ≈ 2000 rows per run (adr: every load step)
  std::uint64_t history_every = 0;
  /// steps (adr: load steps) per frame; 0: adaptive, 17–32 frames evenly spread over the steps
  /// the run reaches, from the history interval up (FrameSchedule); either way also the frame
  /// at the peak row and the last step's
  std::uint64_t output_every = 0;
  bool bond_filter = true;       ///< no bond through void (Embree segment query, DESIGN §3.3)
  /// Triaxial confining pressure p [Pa] on the lateral surface (pd/membrane.hpp), reached in an
  /// isotropic stage before the axial loading (pd::IsotropicStage); 0: uniaxial
  double confining_pressure = 0;
  /// t_p of the pressure's ramp [s], the stage then holds p as long; < 0: 20 transit times
  double confining_ramp_time = -1;
  std::string checkpoint;        ///< checkpoint file; "" = "<output>.ckpt.h5"
  std::uint64_t checkpoint_every = 0;  ///< steps (adr: load steps) between checkpoints; 0: by time only
  double checkpoint_minutes = 10;      ///< wall minutes between checkpoints; 0: by steps only
  bool keep_checkpoint = false;  ///< keep the checkpoint after a finished run
};

/// What the run reports while it goes (every history row).
struct CompressionProgress {
  Measurement m;
  double peak_stress = 0;  ///< [Pa]
  double done = 0;         ///< estimated fraction of the run done, in [0, 1]
};

/// Where the wall time of the stepping loop went [s] (this session; docs/profile.md).
struct LoopTimes {
  double bonds = 0;        ///< both bond passes: extensions, breaking, θ, internal force
  double contact = 0;      ///< touch-aware contact (search, forces, repulsion; body platens)
  double platens = 0;      ///< rigid platens
  double integration = 0;  ///< kicks, drift, prescribed motions
  double energy = 0;       ///< the strain-energy pass of each /history row
  double output = 0;       ///< frames and checkpoints
  double other = 0;        ///< the rest: measurements, stopping rules, progress
};

/// How a run under MPI shared its work (docs/mpi.md); ranks = 1 otherwise.
struct ParallelSummary {
  int ranks = 1;                     ///< MPI ranks
  double work_imbalance = 1;         ///< max/mean over ranks of owned points × (1 + bonds)
  double time_imbalance = 1;         ///< max/mean over ranks of the loop's compute time
  double communication_share = 0;    ///< mean over ranks of communication / loop wall time
  double communication_share_max = 0;  ///< the largest rank's share
  double ghost_points = 0;           ///< ghosts over all ranks
  double messages_per_step = 0;      ///< ghost-update messages per step, all ranks
  double ghost_bytes_per_step = 0;   ///< ghost-update bytes per step, all ranks
};

/// What a finished run did.
struct CompressionSummary {
  std::size_t points = 0;
  std::size_t bonds = 0;             ///< directed bonds (each pair twice) at the start
  std::uint64_t steps = 0;           ///< steps (adr: relaxation iterations)
  /// Δt [s] of the last step (adr: the explicit step it would have had)
  double time_step = 0;
  /// Δt of the first step [s]; above time_step where the measured contact bound lowered it
  double initial_time_step = 0;
  /// times the measured contact bound lowered Δt (this session; ContactStepBound::measured)
  std::uint64_t time_step_changes = 0;
  /// share of the model's mass the mass scaling added, Σ (ρ' − ρ) V / Σ ρ V (0 without)
  double added_mass_fraction = 0;
  std::size_t mass_scaled_points = 0;  ///< points whose inertia the mass scaling raised
  double stable_time_step = 0;       ///< the stable-step estimate Δt was taken from [s]
  /// The estimate from the bonds alone [s]: above stable_time_step where contact or the
  /// platens' stiffness sets Δt.
  double stable_time_step_bonds = 0;
  /// The LPS diagonal's limit on Δt [s] (lps_diagonal_stiffness.hpp): a step above it is
  /// unstable.
  double stable_time_step_lps = 0;
  /// Points stepped above safety × their LPS limit by the PD estimate's step (TimeStepControl::
  /// stiff_points): families too small for the horizon; 0 in a resolved sample.
  std::uint64_t stiff_points = 0;
  RelaxationTotals relaxation;       ///< adr: load steps, relaxations, unconverged ones (this session)
  double loop_wall_time = 0;         ///< wall time of the stepping loop [s] (this session)
  double bond_updates_per_second = 0;  ///< Σ intact directed bonds per step / loop wall time
  double setup_wall_time = 0;        ///< bonds, filter, setup [s]
  LoopTimes loop_times;              ///< the loop's wall time by phase (this session)
  double peak_memory = 0;            ///< resident set high-water mark [bytes]
  double peak_stress = 0;            ///< [Pa]
  double fast_factor = 1;  ///< the run's RateSchedule::fast_factor (1: no schedule)
  /// The rate schedule's slow-down: its start [s] and the platen strain then; ∞ and NaN if
  /// the loading never slowed down (no schedule, or no bond broke)
  double slow_down_time = std::numeric_limits<double>::infinity();
  double slow_down_strain = std::numeric_limits<double>::quiet_NaN();
  double peak_strain = 0;
  StopReason reason = StopReason::max_strain;
  std::size_t frames = 0;
  std::string checkpoint;            ///< where checkpoints went
  /// stop_requested() stopped the run: the checkpoint holds its last step and no result was
  /// written (continue it with resume_compression)
  bool interrupted = false;
  std::string resumed_from;          ///< continue_compression: the checkpoint it went on from ("": none)
  ParallelSummary parallel;          ///< MPI ranks, load balance and communication
};

/// Asked after every step whether to stop early (pdsolve: a SIGTERM or SIGINT came). Under MPI
/// the ranks' answers are combined at the history rows, so that all stop at the same step.
using StopRequest = std::function<bool()>;

/// Runs a uniaxial compression test of a sample and writes its result file.
/// Under MPI (MpiSession started, docs/mpi.md) every rank calls it alike: the sample is split
/// over the ranks by recursive coordinate bisection and rank 0 writes the file, the same as
/// the single-process run's (rigid platens without contact; other runs need one rank).
/// Loads with the sample's platens: rigid planes (RigidPlatens) or PD platen bodies
/// (BodyPlatens, which carry the contact); the contact acts between all bodies either way.
/// @param[in] sample_path  sample.h5 (stage sample, with platens)
/// @param[in] output       result.h5 (written atomically, with result.xmf)
/// @param[in] opt          the run
/// @param[in] creator      tool, version, command line (root attribute `creator`)
/// @param[in] progress     called at every history row (may be empty)
/// @param[in] stop_requested  true: finish the step, write the checkpoint, remove the
///                         temporary output and return with `interrupted` (may be empty)
/// @throws geom::InputError for a file of the wrong stage, a sample without platens, bad
///         parameters (named), or I/O failures
CompressionSummary run_compression(const std::string& sample_path, const std::string& output,
                                   const CompressionOptions& opt, const std::string& creator,
                                   const std::function<void(const CompressionProgress&)>& progress = {},
                                   const StopRequest& stop_requested = {});

/// What a restart may change; everything else comes from the checkpoint.
struct ResumeOptions {
  std::optional<double> max_strain;         ///< new --max-strain
  std::optional<std::uint64_t> max_steps;   ///< new --steps
  std::optional<double> stop_after_peak;    ///< new --stop-after-peak
  std::string checkpoint;                   ///< where to checkpoint next; "" = "<output>.ckpt.h5"
  std::uint64_t checkpoint_every = 0;       ///< as CompressionOptions
  double checkpoint_minutes = 10;
  bool keep_checkpoint = false;
};

/// Continues a run from its checkpoint; the result equals the uninterrupted run's bit for bit
/// (when the stopping rules are unchanged).
CompressionSummary resume_compression(const std::string& checkpoint, const std::string& output,
                                      const ResumeOptions& resume, const std::string& creator,
                                      const std::function<void(const CompressionProgress&)>& progress = {},
                                      const StopRequest& stop_requested = {});

/// pdsolve --continue: run_compression, or, when the run's checkpoint (opt.checkpoint, default
/// "<output>.ckpt.h5") exists and is newer than the sample, resume_compression from it with
/// opt's stopping rules and checkpoint options; `resumed_from` says which.
/// @throws geom::InputError if that checkpoint was written with other physics options (named)
CompressionSummary continue_compression(const std::string& sample_path, const std::string& output,
                                        const CompressionOptions& opt, const std::string& creator,
                                        const std::function<void(const CompressionProgress&)>& progress = {},
                                        const StopRequest& stop_requested = {});

}  // namespace pd
