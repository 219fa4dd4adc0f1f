#pragma once
/// @file ghost_rows.hpp
/// The bonds of a subdomain's ghosts (docs/mpi.md): a ghost's state comes from its owner, so
/// its row of the force loops is empty (owned_rows), but the contact asks whether two local
/// points are bonded (ContactFamilies), a ghost's too. GhostRows keeps each ghost's bonds to
/// the other local points with its owner's broken flags, kept current by a message per step
/// to each neighbour that carries the rows that lost bonds.
#include <cstdint>
#include <span>
#include <vector>

#include "pd/bonds.hpp"
#include "pd/subdomain.hpp"

namespace pd {

/// The bonds a subdomain's force loops use: the owned rows of `local` as they are, the
/// ghosts' rows empty (their owners compute the ghosts' state, subdomain.hpp); types all 1.
/// @param[in] local  CSR bonds build_bonds made over all local points (owned and ghosts)
/// @param[in] owned  #N 1 for the owned points
Bonds owned_rows(const Bonds& local, std::span<const std::uint8_t> owned);

class GhostRows {
 public:
  /// Empty: a single process, or a subdomain that does not keep ghost rows.
  GhostRows() = default;
  /// The ghosts' rows of `local` (neighbours only, ascending, all intact), nothing exposed.
  /// @param[in] local   CSR bonds build_bonds made over all local points
  /// @param[in] owned   #N 1 for the owned points
  /// @param[in] bonds   the force loops' bonds (owned_rows of `local`): their intact counts
  ///                    are the state of the first sync
  GhostRows(const Bonds& local, std::span<const std::uint8_t> owned, const Bonds& bonds);

  bool empty() const { return exposed_.empty(); }
  /// Each ghost's bonds to the other local points in the layout of Bonds (offset,
  /// intact_count, neighbor; no per-bond data), with its owner's broken flags; owned rows empty.
  const Bonds& rows() const { return rows_; }
  /// #N 1 where the point's whole row holds a broken bond (ghosts: their owners' rows).
  std::span<const std::uint8_t> exposed() const { return exposed_; }

  /// Sends the owned rows of `bonds` that lost bonds since the last call to the neighbours
  /// that hold them as ghosts, applies what they sent to the ghost rows, and updates exposed()
  /// (collective among neighbours).
  /// @throws std::logic_error if a neighbour sends a row of a point that is not a ghost here
  void sync(const Bonds& bonds, Subdomain& sub);
  /// Ghost rows back to all intact, to be broken again by the next sync (restore): every
  /// owned row of `bonds` counts as changed.
  void reset(const Bonds& bonds);

 private:
  Bonds rows_;
  std::vector<std::uint8_t> exposed_;        // #N
  std::vector<std::uint32_t> synced_intact_;  // #N owned rows' intact count at the last sync
};

}  // namespace pd
