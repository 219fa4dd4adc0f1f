#pragma once
/// @file contact_detail.hpp (private)
/// The small pair helpers that the touch-aware contact's steps (contact*.cpp) share. Inline:
/// they sit in the inner loops, and a call across translation units would change what the
/// compiler contracts into fused multiply-adds there (the results must stay bit-identical).
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "pd/contact.hpp"

namespace pd::detail {

inline double dist2(const double* a, const double* b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

// Whether k's row lives among the ghosts' (a distributed run: its owner holds the real one).
inline bool ghost_row(const ContactFamilies& f, std::uint32_t k) {
  return f.offset[k + 1] == f.offset[k] && !f.ghost_offset.empty();
}

// Whether k and j share an intact bond: j in the intact (ascending) part of row k (a ghost's:
// of its row among this process's points).
inline bool intact_bond(const ContactFamilies& f, std::uint32_t k, std::uint32_t j) {
  if (ghost_row(f, k)) {
    const std::uint32_t* b = f.ghost_neighbor.data() + f.ghost_offset[k];
    return std::binary_search(b, b + f.ghost_intact_count[k], j);
  }
  const std::uint32_t* b = f.neighbor.data() + f.offset[k];
  return std::binary_search(b, b + f.intact_count[k], j);
}

// The flag on a contact candidate (TouchAwareContact::cand_store_) bonded to its j when listed.
inline constexpr std::uint32_t kBondedAtSearch = 1u << 31;

// The intact bonds in the row intact_bond reads for k: bonds only break, so while this count
// is unchanged, so is every intact_bond(f, k, ·).
inline std::uint32_t intact_row_count(const ContactFamilies& f, std::uint32_t k) {
  return ghost_row(f, k) ? f.ghost_intact_count[k] : f.intact_count[k];
}

// A point that can be a direct contact point (or the j* it touches): on its body's surface,
// or exposed by a broken bond (a crack face).
inline bool capable(const ContactPoints& p, const ContactFamilies& f, std::size_t i) {
  if (p.surface[i]) return true;
  return f.exposed.empty() ? f.intact_count[i] < f.offset[i + 1] - f.offset[i] : f.exposed[i] != 0;
}

}  // namespace pd::detail
