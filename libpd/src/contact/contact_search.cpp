// The touch-aware contact's candidate search (docs/contact.md): the points near other bodies,
// and the lists that hold until the points have moved more than the skin.
#include "pd/contact.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "geom/error.hpp"
#include "pd/cell_grid.hpp"
#include "contact_detail.hpp"
#include "format_number.hpp"
#include "parallel.hpp"

namespace pd {

namespace {

using geom::InputError;

using detail::dist2;
using detail::intact_bond;
using detail::num;

// The points that may have a point of another body within `reach`: those within reach of the
// bounding sphere of some other body's points (centre: the mean of the body's points, radius:
// the farthest of them), of a body whose sphere comes within reach of their own body's. The
// others' candidate lists are empty: leaving them out of the search changes no list. Ascending.
std::vector<std::uint32_t> near_other_bodies(const ContactPoints& p, std::size_t B, double reach) {
  const std::size_t N = p.size();
  std::vector<double> centre(3 * B, 0.0), rho(B, 0.0);
  std::vector<std::size_t> count(B, 0);
  for (std::size_t i = 0; i < N; ++i) {
    const int b = p.body[i];
    ++count[b];
    for (int q = 0; q < 3; ++q) centre[3 * b + q] += p.y[3 * i + q];
  }
  for (std::size_t b = 0; b < B; ++b)
    for (int q = 0; q < 3; ++q) centre[3 * b + q] /= count[b] ? static_cast<double>(count[b]) : 1.0;
  for (std::size_t i = 0; i < N; ++i) {
    const int b = p.body[i];
    rho[b] = std::max(rho[b], dist2(&p.y[3 * i], &centre[3 * b]));
  }
  for (double& r : rho) r = std::sqrt(r);
  // Neighbouring bodies: bounding spheres within reach of each other.
  std::vector<std::vector<std::uint32_t>> nbr(B);
  for (std::size_t a = 0; a < B; ++a)
    for (std::size_t b = a + 1; b < B; ++b) {
      if (!count[a] || !count[b]) continue;
      const double r = rho[a] + rho[b] + reach;
      if (!(dist2(&centre[3 * a], &centre[3 * b]) < r * r)) continue;
      nbr[a].push_back(static_cast<std::uint32_t>(b));
      nbr[b].push_back(static_cast<std::uint32_t>(a));
    }
  std::vector<std::uint8_t> keep(N, 0);
#pragma omp parallel for schedule(static) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i)
    for (std::uint32_t b : nbr[p.body[i]]) {
      const double r = rho[b] + reach;
      if (dist2(&p.y[3 * i], &centre[3 * b]) < r * r) {
        keep[i] = 1;
        break;
      }
    }
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < N; ++i)
    if (keep[i]) out.push_back(static_cast<std::uint32_t>(i));
  return out;
}

// CSR of per-query lists built in parallel, each sorted by `less`, flattened in query order.
template <class Query, class Less = std::less<>>
void build_csr(std::size_t nq, Query&& query, std::vector<std::uint64_t>& offset,
               std::vector<std::uint32_t>& entries, Less less = {}) {
  std::vector<std::vector<std::uint32_t>> lists(nq);
#pragma omp parallel for schedule(dynamic, 256) if (nq >= detail::kParallelMinPoints)
  for (std::size_t q = 0; q < nq; ++q) {
    query(q, lists[q]);
    std::sort(lists[q].begin(), lists[q].end(), less);
  }
  offset.assign(nq + 1, 0);
  for (std::size_t q = 0; q < nq; ++q) offset[q + 1] = offset[q] + lists[q].size();
  entries.resize(offset[nq]);
  for (std::size_t q = 0; q < nq; ++q) std::copy(lists[q].begin(), lists[q].end(), entries.begin() + offset[q]);
}

}  // namespace

bool TouchAwareContact::needs_search(const ContactPoints& p, const ContactFamilies&) const {
  if (y_search_.size() != p.y.size()) return true;
  const double skin2 = skin_ * skin_;
  const std::size_t N = p.size();
  bool moved = false;
  // The flag is an OR: order independent.
#pragma omp parallel for schedule(static) reduction(|| : moved) if (N >= detail::kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i) moved = moved || dist2(&p.y[3 * i], &y_search_[3 * i]) > skin2;
  return moved;
}

void TouchAwareContact::set_skin(double skin) {
  if (!(skin > 0) || !std::isfinite(skin)) throw InputError("contact: skin " + num(skin) + " m must be positive");
  next_skin_ = skin;
}

void TouchAwareContact::search(const ContactPoints& p, const ContactFamilies& f) {
  const std::size_t N = p.size();
  // A new skin takes effect here: the lists of the last search were built for the old one.
  if (next_skin_ > 0) skin_ = next_skin_, next_skin_ = 0;
  const double touch_pad = r_max_ + 2 * skin_;
  const double near_r = rc_ + 2 * skin_;
  // Every query below reaches at most `reach`; only the points within reach of another body's
  // bounding sphere can find anything (rigid particles falling apart: a small part of them).
  const double reach = std::max(near_r, r_max_ + touch_pad);
  if (exchange_) exchange_->before_search(reach);
  // (The sphere test is padded by 1e-9 relative: rounding must not drop a pair at the edge.)
  const std::vector<std::uint32_t> near_points = near_other_bodies(p, kind_.size(), reach * (1 + 1e-9));
  std::vector<std::uint8_t> searched(N, 0);
  // Distributed: the other processes search for their own points.
  for (std::uint32_t i : near_points) searched[i] = exchange_ ? exchange_->owned()[i] : 1;
  const CellGrid grid = CellGrid::of_points(p.y, reach, &near_points);
  // Touch candidates of every point: points of other bodies within r_i + r_max + 2 skin. Every
  // point near another body is searched (not only the surface points of now) so that a point
  // exposed later by a broken bond is covered without a new search, and the lists are a
  // superset of what any
  // later configuration within the skin needs: the forces do not depend on when the last
  // search ran (exact restarts).
  build_csr(N, [&](std::size_t i, std::vector<std::uint32_t>& out) {
    if (!searched[i]) return;
    const double r2 = (p.radius[i] + touch_pad) * (p.radius[i] + touch_pad);
    grid.around(&p.y[3 * i], [&](std::uint32_t j) {
      if (p.body[j] != p.body[i] && dist2(&p.y[3 * i], &p.y[3 * j]) < r2) out.push_back(j);
    });
  }, touch_offset_, touch_);
  touch_bonded_.resize(touch_.size());
  active_.clear();
  for (std::size_t i = 0; i < N; ++i)
    if (touch_offset_[i + 1] > touch_offset_[i]) active_.push_back(static_cast<std::uint32_t>(i));
  intact_search_.resize(active_.size());
#pragma omp parallel for schedule(static) if (active_.size() >= detail::kParallelMinPoints)
  for (std::size_t a = 0; a < active_.size(); ++a) {
    const std::uint32_t i = active_[a];
    intact_search_[a] = f.intact_count[i];
    for (std::uint64_t e = touch_offset_[i]; e < touch_offset_[i + 1]; ++e)
      touch_bonded_[e] = intact_bond(f, i, touch_[e]) ? 1 : 0;
  }
  // Candidates of the contact neighbourhood L_i (any point of another body within r_c) of
  // the points that may touch.
  const double near2 = near_r * near_r;
  build_csr(active_.size(), [&](std::size_t a, std::vector<std::uint32_t>& out) {
    const std::uint32_t i = active_[a];
    grid.around(&p.y[3 * i], [&](std::uint32_t j) {
      if (p.body[j] != p.body[i] && dist2(&p.y[3 * i], &p.y[3 * j]) < near2) out.push_back(j);
    });
  }, near_offset_, near_);
  // The family of each touching point within 2 r_c + 2 skin: no point beyond it can come
  // within 2 r_c (the reach of a term) before the next search. Same body, intact, ascending.
  const double fam_r = 2 * rc_ + 2 * skin_, fam_r2 = fam_r * fam_r;
  build_csr(active_.size(), [&](std::size_t a, std::vector<std::uint32_t>& out) {
    const std::uint32_t i = active_[a];
    for (std::uint64_t e = f.offset[i]; e < f.offset[i] + f.intact_count[i]; ++e) {
      const std::uint32_t k = f.neighbor[e];
      if (p.body[k] == p.body[i] && dist2(&p.y[3 * i], &p.y[3 * k]) < fam_r2) out.push_back(k);
    }
  }, fam_offset_, fam_);
  fam_count_.resize(active_.size());
  for (std::size_t a = 0; a < active_.size(); ++a)
    fam_count_[a] = static_cast<std::uint32_t>(fam_offset_[a + 1] - fam_offset_[a]);
  // The k that can reach each j (a term needs |y_k − y_j| < r_c; both move at most a skin
  // before the next search; padded by 1e-9 relative against rounding): the evaluations test
  // these instead of every k of the family (docs/contact.md §1). Same terms, same order.
  std::vector<std::uint32_t> near_owner(near_.size());
  for (std::size_t a = 0; a < active_.size(); ++a)
    std::fill(near_owner.begin() + static_cast<std::ptrdiff_t>(near_offset_[a]),
              near_owner.begin() + static_cast<std::ptrdiff_t>(near_offset_[a + 1]), static_cast<std::uint32_t>(a));
  const double cand_r = (rc_ + 2 * skin_) * (1 + 1e-9), cand_r2 = cand_r * cand_r;
  build_csr(near_.size(), [&](std::size_t e, std::vector<std::uint32_t>& out) {
    const std::uint32_t a = near_owner[e], i = active_[a], j = near_[e];
    const double* yj = &p.y[3 * j];
    const bool check_bonds = bondable(p.body[i], p.body[j]);
    for (std::uint32_t t = 0; t <= fam_count_[a]; ++t) {
      const std::uint32_t k = t == 0 ? i : fam_[fam_offset_[a] + t - 1];
      if (dist2(&p.y[3 * k], yj) < cand_r2) out.push_back(check_bonds && intact_bond(f, k, j) ? t | detail::kBondedAtSearch : t);
    }
  }, cand_offset_, cand_, [](std::uint32_t a, std::uint32_t b) {
    return (a & ~detail::kBondedAtSearch) < (b & ~detail::kBondedAtSearch);  // by t: the sums' order
  });
  cand_count_.resize(near_.size());
  for (std::size_t e = 0; e < near_.size(); ++e)
    cand_count_[e] = static_cast<std::uint32_t>(cand_offset_[e + 1] - cand_offset_[e]);
  intact_at_search_.resize(N);
  for (std::size_t k = 0; k < N; ++k) intact_at_search_[k] = detail::intact_row_count(f, static_cast<std::uint32_t>(k));
  y_search_.assign(p.y.begin(), p.y.end());
  // The points the evaluations until the next search read: the points with candidates, their
  // candidates and their families.
  {
    std::vector<std::uint8_t> mark(N, 0);
    for (std::uint32_t i : active_) mark[i] = 1;
    for (std::uint32_t j : touch_) mark[j] = 1;
    for (std::uint32_t j : near_) mark[j] = 1;
    for (std::uint32_t k : fam_) mark[k] = 1;
    watched_.clear();
    for (std::size_t i = 0; i < N; ++i)
      if (mark[i]) watched_.push_back(static_cast<std::uint32_t>(i));
  }
  ++stats_.searches;
  stats_.touch_candidates = touch_.size();
  stats_.neighbourhood_candidates = near_.size();
}

bool TouchAwareContact::search_due(const ContactPoints& p, const ContactFamilies& f, ContactSearch when) {
  const bool never_searched = y_search_.size() != p.y.size();
  // The repulsion reads points beyond the watched ones: no skip there.
  if (when == ContactSearch::skip && opt_.repulsion) when = ContactSearch::automatic;
  bool due = never_searched || when == ContactSearch::now || (when == ContactSearch::automatic && needs_search(p, f));
  // Every point moved as on its owner: the processes search when the single process would.
  if (exchange_) due = exchange_->any(due);
  return due;
}

void TouchAwareContact::refresh_bonds(const ContactFamilies& f) {
  // Bonds only break: re-check the cached "bonded" flags of the points that lost bonds.
#pragma omp parallel for schedule(static) if (active_.size() >= detail::kParallelMinPoints)
  for (std::size_t a = 0; a < active_.size(); ++a) {
    const std::uint32_t i = active_[a];
    if (f.intact_count[i] == intact_search_[a]) continue;
    intact_search_[a] = f.intact_count[i];
    for (std::uint64_t e = touch_offset_[i]; e < touch_offset_[i + 1]; ++e)
      touch_bonded_[e] = touch_bonded_[e] && intact_bond(f, i, touch_[e]) ? 1 : 0;
    // The family shrinks to the members still bonded (in place, order kept), and the
    // candidates of i's near entries follow their new positions (0 → 0: i stays).
    std::vector<std::uint32_t> moved_to(fam_count_[a] + 1, 0);
    std::uint32_t keep = 0;
    for (std::uint32_t q = 0; q < fam_count_[a]; ++q) {
      const std::uint32_t k = fam_[fam_offset_[a] + q];
      if (intact_bond(f, i, k)) fam_[fam_offset_[a] + keep++] = k, moved_to[q + 1] = keep;
    }
    fam_count_[a] = keep;
    for (std::uint64_t e = near_offset_[a]; e < near_offset_[a + 1]; ++e) {
      std::uint32_t* c = &cand_[cand_offset_[e]];
      std::uint32_t n = 0;
      for (std::uint32_t q = 0; q < cand_count_[e]; ++q) {
        const std::uint32_t t = c[q] & ~detail::kBondedAtSearch, bonded = c[q] & detail::kBondedAtSearch;
        if (t == 0 || moved_to[t] > 0) c[n++] = (t == 0 ? 0 : moved_to[t]) | bonded;
      }
      cand_count_[e] = n;
    }
  }
}

}  // namespace pd
