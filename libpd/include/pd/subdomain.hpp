#pragma once
/// @file subdomain.hpp
/// One rank's share of a distributed run (pdsolve under MPI, docs/mpi.md): which of a
/// Simulation's points it owns, and the communication the Simulation and its external forces
/// need to reproduce the single-process run bit for bit. No MPI types here: the MPI
/// implementation lives in libpd's sources (mpi_subdomain.cpp).
///
/// The Simulation of a subdomain holds the owned points and their ghosts (every point within
/// the bond search radius of an owned point), in ascending global internal (Morton) index, so
/// that each owned row of bonds holds the same neighbours in the same order as in the serial
/// run. Ghost rows are empty: a ghost's state comes from its owner.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace pd {

/// Rows of the points one rank sent, collected on rank 0 in ascending global index.
struct GatheredRows {
  std::vector<std::uint32_t> global;  ///< #R global internal index of each row (ascending)
  std::vector<double> values;         ///< #R×C the rows
};

class Subdomain {
 public:
  virtual ~Subdomain() = default;
  virtual int rank() const = 0;
  virtual int ranks() const = 0;
  /// #N 1 for the points this rank owns (complete rows), 0 for ghosts (local order).
  virtual std::span<const std::uint8_t> owned() const = 0;
  /// #N global internal index of each local point (ascending).
  virtual std::span<const std::uint32_t> global_index() const = 0;
  /// #3 centre of the whole model's bounding box [m] (the records' origin: the same float
  /// positions on every rank as in the serial run).
  virtual const double* centre() const = 0;
  /// The local index of global internal index g; −1 when g is not a local point.
  std::int64_t local_index(std::uint32_t g) const {
    const auto gi = global_index();
    const auto it = std::lower_bound(gi.begin(), gi.end(), g);
    return it != gi.end() && *it == g ? it - gi.begin() : -1;
  }

  /// Copies, for every ghost, `bytes` bytes at base + i·stride of its owner's point i over
  /// the ghost's own (collective).
  virtual void update_ghosts(void* base, std::size_t stride, std::size_t bytes) = 0;
  /// The owned rows of a per-point array (`components` values per point) of every rank, on
  /// rank 0 in global internal order (#N_global×C); empty on the other ranks (collective).
  /// Sums over points are taken there with the serial run's own code, so that they round
  /// (and contract to FMAs) alike.
  virtual std::vector<double> gather_owned(std::span<const double> local, int components) = 0;
  /// Rows (C values each) of the listed owned points of every rank, on rank 0 in ascending
  /// global index; empty on the other ranks (collective).
  /// @param[in] points #R local indices of owned points
  /// @param[in] rows   #R×C their values
  virtual GatheredRows gather_rows(std::span<const std::uint32_t> points, std::span<const double> rows,
                                   int components) = 0;
  /// Overwrites `values` on every rank with rank 0's (collective).
  virtual void broadcast(std::span<double> values) = 0;
  /// Whether the ghosts keep their rows of bonds to the other local points, with the owners'
  /// broken flags (Simulation::ghost_rows): the contact reads them (docs/mpi.md).
  virtual bool keeps_ghost_rows() const = 0;
  /// Ghost depth [m]: every point within it of an owned point (at the reference) is local.
  virtual double ghost_depth() const = 0;
  /// The neighbouring ranks (those this rank shares ghosts with, either way), in a fixed order.
  virtual std::size_t peers() const = 0;
  /// The rank of neighbour p.
  virtual int peer_rank(std::size_t p) const = 0;
  /// Local indices of the owned points that are ghosts on neighbour p (ascending).
  virtual std::span<const std::uint32_t> shared_with(std::size_t p) const = 0;
  /// #N the neighbour (index into peers) that owns each local point; −1 for the owned ones.
  virtual std::span<const int> owner_peer() const = 0;
  /// One message of any length to every neighbour and one from each, in the order of peers
  /// (collective among neighbours).
  /// @param[in] out  #peers messages
  /// @return #peers messages received
  virtual std::vector<std::vector<double>> exchange(const std::vector<std::vector<double>>& out) = 0;
  /// Every rank's values, concatenated in rank order, on every rank (collective).
  virtual std::vector<double> all_gather(std::span<const double> mine) = 0;
  virtual bool any(bool v) = 0;                      ///< true on one rank: true on all (collective)
  virtual double min(double v) = 0;                  ///< over all ranks (collective)
  virtual double max(double v) = 0;                  ///< over all ranks (collective)
  virtual std::uint64_t sum(std::uint64_t v) = 0;    ///< over all ranks (collective)
};

}  // namespace pd
