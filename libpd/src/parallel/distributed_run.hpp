#pragma once
/// @file distributed_run.hpp (private)
/// The distributed side of a pdsolve run (docs/mpi.md): recursive coordinate bisection of
/// the model, this rank's local model (owned points and ghosts), its Subdomain, and the
/// gathers and scatters that turn local state into the serial run's global arrays (frames,
/// checkpoints) and back. Without MPI in the build, create() returns null.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "pd/bonds.hpp"
#include "pd/contact.hpp"
#include "pd/model.hpp"
#include "pd/simulation.hpp"
#include "pd/subdomain.hpp"

namespace pd::detail {

/// Whether this process runs under MPI (MpiSession started it) with `ranks()` processes.
bool mpi_active();
int mpi_world_size();
int mpi_world_rank();

/// Wall time per rank, summarised on every rank.
struct RankBalance {
  int ranks = 1;
  double work_imbalance = 1;   ///< max/mean over ranks of Σ_owned (1 + bonds) (points × bonds)
  double time_imbalance = 1;   ///< max/mean over ranks of the loop's compute time (loop − communication)
  double communication_share = 0;      ///< mean over ranks of communication time / loop time
  double communication_share_max = 0;  ///< its maximum
  double ghost_points = 0;     ///< Σ ghosts over ranks
  /// point-to-point messages per step, all ranks (ghost updates; with contact also the
  /// broken-bond and contact exchanges)
  double messages_per_step = 0;
  double ghost_bytes_per_step = 0; ///< bytes of those messages per step, all ranks
};

class DistributedRun {
 public:
  /// Decomposes `model` over the ranks (collective; every rank holds the whole model).
  /// @param[in] model   the whole model
  /// @param[in] solver  the run's solver options (horizon, partial volumes, point order)
  /// @param[in] contact the run's contact options, or null without contact: with them the
  ///                    ghosts reach the contact's candidates and keep their rows of bonds
  /// @return null when MPI is not active
  static std::unique_ptr<DistributedRun> create(const Model& model, const SolverOptions& solver,
                                                const ContactOptions* contact);
  virtual ~DistributedRun() = default;

  virtual bool root() const = 0;
  virtual int ranks() const = 0;
  /// The owned points and their ghosts in ascending global internal index, the bodies,
  /// materials and sample of the model.
  virtual const Model& local_model() const = 0;
  virtual std::shared_ptr<Subdomain> subdomain() const = 0;
  /// The veto for the local model's points: ghost–ghost pairs are refused unless the ghosts
  /// keep their rows (Subdomain::keeps_ghost_rows), the others go to `global` with model
  /// indices.
  virtual BondFilter local_filter(const BondFilter& global) const = 0;

  /// Directed bonds of the whole model (collective).
  virtual std::uint64_t global_bonds(const Simulation& sim) = 0;
  /// A per-point array of the local points in the Model's point order, on rank 0 (empty
  /// elsewhere; collective).
  virtual std::vector<double> to_model_order(std::span<const double> local, int components) = 0;
  /// The serial run's snapshot (global internal order, canonical bond flags, global topology
  /// hash) on rank 0; an empty one elsewhere (collective).
  virtual SolverSnapshot global_snapshot(const Simulation& sim) = 0;
  /// This rank's part of a serial-format snapshot, for sim.restore (collective).
  /// @throws geom::InputError if the snapshot is not of this model and options
  virtual SolverSnapshot local_snapshot(const SolverSnapshot& global, const Simulation& sim) = 0;
  /// rank 0's value on every rank (collective).
  virtual bool decide(bool value) = 0;
  /// Max of a value over the ranks (collective).
  virtual double max(double value) = 0;
  /// Load balance and communication of the loop so far (collective).
  /// @param[in] loop_time  this rank's loop wall time [s]
  /// @param[in] steps      steps taken in the loop
  virtual RankBalance balance(const Simulation& sim, double loop_time, std::uint64_t steps) = 0;
  /// Starts the counters that balance() reports (communication time, messages, bytes).
  virtual void mark_loop_start() = 0;
  /// Communication wall time of this rank so far [s].
  virtual double communication_time() const = 0;
};

}  // namespace pd::detail
