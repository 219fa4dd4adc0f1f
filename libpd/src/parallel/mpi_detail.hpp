#pragma once
/// @file mpi_detail.hpp (private)
/// The distributed run under MPI (docs/mpi.md), built with PDCGM_HAVE_MPI only: a rank's
/// subdomain (mpi_subdomain.cpp: the ghost exchange, the gathers and the reductions) and the
/// run (mpi_decompose.cpp: the decomposition and the ghost plan; mpi_run.cpp: the snapshots,
/// the topology hash and the balance). MPI's own types stay in those sources.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "distributed_run.hpp"
#include "pd/subdomain.hpp"
#include "geom/wall_timer.hpp"

namespace pd::detail {

// An exchange's wall time, added to the rank's communication time.
using CommTimer = geom::PhaseTimer;

// The layout of an MPI_Gatherv to rank 0: every rank's count, the displacements and their
// total (both zero on the other ranks).
struct GatherLayout {
  std::vector<int> counts, displs;
  std::size_t total = 0;
};
GatherLayout gather_layout(int mine, int ranks, bool root);

class Grid;  // mpi_decompose.cpp: cell list over the points for fixed-radius queries

class MpiSubdomain final : public Subdomain {
 public:
  int rank_ = 0, size_ = 1;
  std::vector<std::uint8_t> owned_;
  std::vector<std::uint32_t> global_;
  double centre_[3] = {0, 0, 0};
  std::size_t n_global_ = 0;
  std::vector<std::uint32_t> owned_local_;  // local indices of the owned points (ascending)
  std::vector<int> owned_count_;            // #ranks owned points per rank
  std::vector<int> owned_displ_;            // #ranks
  std::vector<std::uint32_t> rank_major_;   // #N global index of each point, rank by rank
  std::vector<int> peers_;
  std::vector<std::vector<std::uint32_t>> send_, recv_;  // per peer: local indices
  std::vector<std::vector<unsigned char>> sbuf_, rbuf_;
  std::vector<int> owner_peer_;             // #N peer owning each local point, −1: owned
  bool ghost_rows_ = false;
  double depth_ = 0;
  double comm_time_ = 0;
  std::uint64_t messages_ = 0, bytes_ = 0;

  int rank() const override { return rank_; }
  int ranks() const override { return size_; }
  std::span<const std::uint8_t> owned() const override { return owned_; }
  std::span<const std::uint32_t> global_index() const override { return global_; }
  const double* centre() const override { return centre_; }

  void update_ghosts(void* base, std::size_t stride, std::size_t bytes) override;

  // The owned rows of a per-point array (C values each) on rank 0 in global order.
  std::vector<double> gather_owned(std::span<const double> local, int C) override;

  GatheredRows gather_rows(std::span<const std::uint32_t> points, std::span<const double> rows,
                           int components) override;

  bool keeps_ghost_rows() const override { return ghost_rows_; }
  double ghost_depth() const override { return depth_; }
  std::size_t peers() const override { return peers_.size(); }
  int peer_rank(std::size_t p) const override { return peers_[p]; }
  std::span<const std::uint32_t> shared_with(std::size_t p) const override { return send_[p]; }
  std::span<const int> owner_peer() const override { return owner_peer_; }

  std::vector<std::vector<double>> exchange(const std::vector<std::vector<double>>& out) override;

  std::vector<double> all_gather(std::span<const double> mine) override;

  bool any(bool v) override;

  void broadcast(std::span<double> values) override;
  double min(double v) override;
  double max(double v) override;
  std::uint64_t sum(std::uint64_t v) override;
};

// The horizon and the ghost layer of a run.
struct GhostLayer {
  double delta = 0;   ///< the bond search radius of build_bonds, δ [m]
  double radius = 0;  ///< the ghost layer's depth (and the grid's cell) [m]
};

class MpiRun final : public DistributedRun {
 public:
  MpiRun(const Model& model, const SolverOptions& solver, const ContactOptions* contact);

  bool root() const override { return sub_->rank_ == 0; }
  int ranks() const override { return sub_->size_; }
  const Model& local_model() const override { return local_; }
  std::shared_ptr<Subdomain> subdomain() const override { return sub_; }

  BondFilter local_filter(const BondFilter& global) const override;

  std::uint64_t global_bonds(const Simulation& sim) override { return sub_->sum(sim.bonds().size()); }

  std::vector<double> to_model_order(std::span<const double> local, int C) override;

  SolverSnapshot global_snapshot(const Simulation& sim) override;

  SolverSnapshot local_snapshot(const SolverSnapshot& global, const Simulation& sim) override;

  bool decide(bool value) override;
  double max(double value) override { return sub_->max(value); }
  double communication_time() const override { return sub_->comm_time_; }

  RankBalance balance(const Simulation& sim, double loop_time, std::uint64_t steps) override;

  void mark_loop_start() override;

 private:
  // The constructor's steps, in order (mpi_decompose.cpp).
  // order_ (the serial run's internal order) and the points' positions in it (xg, #N×3), and
  // the subdomain's centre; returns the largest point spacing h_max [m].
  double global_order(std::vector<double>& xg);
  // The horizon δ and the depth of the ghost layer.
  GhostLayer ghost_layer(const ContactOptions* contact, double h_max) const;
  // owner_: recursive coordinate bisection of the points weighted by points × bonds.
  void decompose(std::span<const double> xg, const Grid& grid, double delta);
  // The local points (owned, and ghosts within the layer of an owned point) and where each
  // rank's owned points go in a gather.
  void local_points(const Grid& grid);
  // The ghost plan: the points each peer sends this rank and this rank sends it.
  void plan_ghosts();
  // local_: the same bodies, materials and sample; the local points.
  void build_local_model();

  std::uint32_t local_index(std::uint32_t g) const;

  // #N+1 row starts of the whole model's bonds in global internal order (collective, once).
  const std::vector<std::uint64_t>& global_offsets(const Simulation& sim);

  // The serial run's topology hash: the reference bonds of the owned rows (each row sorted
  // back to ascending neighbours) gathered on rank 0 in global order, typed and hashed as the
  // Simulation does (collective, once).
  std::uint64_t global_hash(const Simulation& sim);

  const Model& model_;
  SolverOptions solver_;
  std::shared_ptr<MpiSubdomain> sub_;
  std::vector<std::uint32_t> order_;   // #N model index of global internal point g
  std::vector<int> owner_;             // #N rank owning global point g
  std::vector<std::uint32_t> model_index_;  // #local model index of each local point
  Model local_;
  std::vector<std::uint64_t> global_offset_;
  std::uint64_t hash_ = 0;
  bool hash_known_ = false;
  double comm_at_loop_start_ = 0;
  std::uint64_t messages_at_loop_start_ = 0, bytes_at_loop_start_ = 0;
};

}  // namespace pd::detail
