#pragma once
// The private record of a compression run (compression_run.cpp) and the steps that live in
// their own files: build (compression_build.cpp) and the checkpoint state
// (compression_checkpoint.cpp).
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "distributed_run.hpp"
#include "pd/compression_run.hpp"
#include "pd/frame_schedule.hpp"
#include "pd/loading.hpp"
#include "pd/membrane.hpp"
#include "pd/result_file.hpp"
#include "pd/simulation.hpp"

namespace pd::detail {

/// The pieces of a run, built the same way for a new run and a restart.
struct Run {
  Model model;
  CompressionOptions opt;
  std::unique_ptr<Simulation> sim;
  std::shared_ptr<LoadingBoundary> platens;
  std::unique_ptr<UniaxialTest> test;
  /// The confining membrane of a triaxial run; null for a uniaxial one.
  std::shared_ptr<Membrane> membrane;
  /// Under MPI: the decomposition and this rank's subdomain; null for a single process.
  std::unique_ptr<detail::DistributedRun> dist;
  double setup_time = 0;
  /// The frame at the history row of the highest stress so far (the peak once the run ends),
  /// written among the frames at the end; its stress. Under MPI the arrays are rank 0's.
  /// Between checkpoints the newest peak is held as peak_state, and made this frame only when
  /// written (compression_run.cpp's settle_peak_frame).
  std::optional<Frame> peak_frame;
  double peak_row_stress = -std::numeric_limits<double>::infinity();
  /// The state of the newest peak row, in the simulation's order and this rank's points:
  /// copied into the same buffers at every new peak row (a pre-peak run has one at nearly
  /// every row), with no reordering and, under MPI, no gathers.
  struct PeakState {
    std::int64_t step = 0;
    double t = 0;
    std::vector<double> u, v, damage, external;  ///< #N×3, #N×3, #N, #N×3 force density
  };
  std::optional<PeakState> peak_state;
  /// Which steps get a frame (--output-every; adaptive by default); the same on every rank.
  FrameSchedule frames;
  bool root() const { return !dist || dist->root(); }
};

/// Builds r's simulation, platens, membrane and test from r.model and r.opt (a new run and a
/// restart alike); sets r.setup_time. @throws geom::InputError for a sample or option the run
/// cannot take
void build(Run& r);

/// The checkpoint state of r after `loop_time` seconds of loop.
CheckpointState to_state(const Run& r, double loop_time);

/// Restores r from st (read from `file`); returns the loop time so far [s].
/// @throws geom::InputError for a checkpoint of another model or options
double restore_state(Run& r, const CheckpointState& st, const std::string& file);

}  // namespace pd::detail
