#include "pd/ghost_rows.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>

namespace pd {

Bonds owned_rows(const Bonds& local, std::span<const std::uint8_t> owned) {
  const std::size_t N = local.points();
  Bonds kept;
  kept.offset.assign(N + 1, 0);
  kept.intact_count.assign(N, 0);
  for (std::size_t i = 0; i < N; ++i) {
    const std::uint64_t len = owned[i] ? local.offset[i + 1] - local.offset[i] : 0;
    kept.offset[i + 1] = kept.offset[i] + len;
    kept.intact_count[i] = static_cast<std::uint32_t>(len);
  }
  kept.neighbor.resize(kept.offset[N]);
  kept.xi_len.resize(kept.offset[N]);
  kept.weight.resize(kept.offset[N]);
  kept.type.assign(kept.offset[N], 1);
  for (std::size_t i = 0; i < N; ++i) {
    if (!owned[i]) continue;
    const auto from = static_cast<std::ptrdiff_t>(local.offset[i]);
    const auto to = static_cast<std::ptrdiff_t>(kept.offset[i]);
    const auto len = static_cast<std::ptrdiff_t>(kept.offset[i + 1] - kept.offset[i]);
    std::copy_n(local.neighbor.begin() + from, len, kept.neighbor.begin() + to);
    std::copy_n(local.xi_len.begin() + from, len, kept.xi_len.begin() + to);
    std::copy_n(local.weight.begin() + from, len, kept.weight.begin() + to);
  }
  return kept;
}

GhostRows::GhostRows(const Bonds& local, std::span<const std::uint8_t> owned, const Bonds& bonds) {
  // build_bonds leaves the rows ascending and intact.
  const std::size_t N = local.points();
  rows_.offset.assign(N + 1, 0);
  rows_.intact_count.assign(N, 0);
  for (std::size_t i = 0; i < N; ++i) {
    const std::uint64_t len = owned[i] ? 0 : local.offset[i + 1] - local.offset[i];
    rows_.offset[i + 1] = rows_.offset[i] + len;
    rows_.intact_count[i] = static_cast<std::uint32_t>(len);
    if (len)
      rows_.neighbor.insert(rows_.neighbor.end(), local.neighbor.begin() + static_cast<std::ptrdiff_t>(local.offset[i]),
                            local.neighbor.begin() + static_cast<std::ptrdiff_t>(local.offset[i + 1]));
  }
  exposed_.assign(N, 0);
  synced_intact_ = bonds.intact_count;
}

void GhostRows::sync(const Bonds& bonds, Subdomain& sub) {
  const auto gi = sub.global_index();
  // To each neighbour, per shared point whose row lost bonds since the last sync: its global
  // index, the number of its broken bonds, their neighbours' global indices (all of them:
  // the receiver applies what it has not yet).
  std::vector<std::vector<double>> out(sub.peers());
  for (std::size_t p = 0; p < out.size(); ++p)
    for (std::uint32_t i : sub.shared_with(p)) {
      if (bonds.intact_count[i] == synced_intact_[i]) continue;
      const std::uint64_t split = bonds.offset[i] + bonds.intact_count[i], end = bonds.offset[i + 1];
      out[p].push_back(gi[i]);
      out[p].push_back(static_cast<double>(end - split));
      for (std::uint64_t e = split; e < end; ++e) out[p].push_back(gi[bonds.neighbor[e]]);
    }
  const auto owned = sub.owned();
  for (std::size_t i = 0; i < bonds.points(); ++i) {
    if (!owned[i]) continue;
    synced_intact_[i] = bonds.intact_count[i];
    exposed_[i] = bonds.intact_count[i] < bonds.offset[i + 1] - bonds.offset[i] ? 1 : 0;
  }
  for (const std::vector<double>& in : sub.exchange(out))
    for (std::size_t r = 0; r < in.size();) {
      const std::int64_t k = sub.local_index(static_cast<std::uint32_t>(in[r]));
      const auto broken = static_cast<std::size_t>(in[r + 1]);
      if (k < 0 || owned[static_cast<std::size_t>(k)])
        throw std::logic_error("Simulation: a neighbour sent the bonds of a point that is not a ghost here");
      exposed_[static_cast<std::size_t>(k)] = 1;
      const std::uint64_t begin = rows_.offset[k];
      std::uint32_t* nb = rows_.neighbor.data() + begin;
      std::uint32_t& intact = rows_.intact_count[static_cast<std::size_t>(k)];
      const auto len = static_cast<std::uint32_t>(rows_.offset[k + 1] - begin);
      for (std::size_t q = 0; q < broken; ++q) {
        const std::int64_t j = sub.local_index(static_cast<std::uint32_t>(in[r + 2 + q]));
        if (j < 0) continue;  // beyond this rank's points: never asked
        std::uint32_t* at = std::lower_bound(nb, nb + intact, static_cast<std::uint32_t>(j));
        if (at == nb + intact || *at != static_cast<std::uint32_t>(j)) continue;  // broken already
        // Intact part stays ascending, the broken part too.
        std::rotate(at, at + 1, nb + intact);
        --intact;
        std::sort(nb + intact, nb + len);
      }
      r += 2 + broken;
    }
}

void GhostRows::reset(const Bonds& bonds) {
  for (std::size_t i = 0; i < rows_.points(); ++i) {
    const std::uint64_t b = rows_.offset[i], e = rows_.offset[i + 1];
    std::sort(rows_.neighbor.begin() + static_cast<std::ptrdiff_t>(b),
              rows_.neighbor.begin() + static_cast<std::ptrdiff_t>(e));
    rows_.intact_count[i] = static_cast<std::uint32_t>(e - b);
  }
  std::fill(exposed_.begin(), exposed_.end(), 0);
  // Every owned row counts as changed: the next sync sends all its broken bonds.
  for (std::size_t i = 0; i < synced_intact_.size(); ++i)
    synced_intact_[i] = static_cast<std::uint32_t>(bonds.offset[i + 1] - bonds.offset[i]);
}

}  // namespace pd
