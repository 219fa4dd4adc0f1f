// The touch-aware contact's candidate search (docs/contact.md): the points near other bodies,
// and the lists that hold until the points have moved more than the skin.
#include "pd/contact.hpp"

#include <algorithm>
#include <cmath>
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

// Flattens per-query lists, those of the queries `keep` names (ascending) or all, into CSR.
void flatten(const std::vector<std::vector<std::uint32_t>>& lists, const std::vector<std::uint32_t>* keep,
             std::vector<std::uint64_t>& offset, std::vector<std::uint32_t>& entries) {
  const std::size_t nq = keep ? keep->size() : lists.size();
  const auto list = [&](std::size_t q) -> const std::vector<std::uint32_t>& { return lists[keep ? (*keep)[q] : q]; };
  offset.assign(nq + 1, 0);
  for (std::size_t q = 0; q < nq; ++q) offset[q + 1] = offset[q] + list(q).size();
  entries.resize(offset[nq]);
  for (std::size_t q = 0; q < nq; ++q) std::copy(list(q).begin(), list(q).end(), entries.begin() + offset[q]);
}

// CSR of per-query lists built in parallel, each sorted, flattened in query order.
template <class Query>
void build_csr(std::size_t nq, Query&& query, std::vector<std::uint64_t>& offset, std::vector<std::uint32_t>& entries) {
  std::vector<std::vector<std::uint32_t>> lists(nq);
#pragma omp parallel for schedule(dynamic, 256) if (nq >= detail::kParallelMinPoints)
  for (std::size_t q = 0; q < nq; ++q) {
    query(q, lists[q]);
    std::sort(lists[q].begin(), lists[q].end());
  }
  flatten(lists, nullptr, offset, entries);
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
  // superset of what any later configuration within the skin needs: the forces do not depend
  // on when the last search ran (exact restarts).
  // With them, in the same walk of the grid, the candidates of the contact neighbourhood L_i
  // (any point of another body within r_c) of the points that may touch: those with touch
  // candidates.
  const double near2 = near_r * near_r;
  {
    std::vector<std::vector<std::uint32_t>> touch(N), near(N);
#pragma omp parallel for schedule(dynamic, 256) if (N >= detail::kParallelMinPoints)
    for (std::size_t i = 0; i < N; ++i) {
      if (!searched[i]) continue;
      const double r2 = (p.radius[i] + touch_pad) * (p.radius[i] + touch_pad);
      grid.around(&p.y[3 * i], [&](std::uint32_t j) {
        if (p.body[j] == p.body[i]) return;
        const double d2 = dist2(&p.y[3 * i], &p.y[3 * j]);
        if (d2 < r2) touch[i].push_back(j);
        if (d2 < near2) near[i].push_back(j);
      });
      std::sort(touch[i].begin(), touch[i].end());
      std::sort(near[i].begin(), near[i].end());
    }
    active_.clear();
    for (std::size_t i = 0; i < N; ++i)
      if (!touch[i].empty()) active_.push_back(static_cast<std::uint32_t>(i));
    flatten(touch, nullptr, touch_offset_, touch_);
    flatten(near, &active_, near_offset_, near_);
  }
  touch_bonded_.resize(touch_.size());
  intact_search_.resize(active_.size());
#pragma omp parallel for schedule(static) if (active_.size() >= detail::kParallelMinPoints)
  for (std::size_t a = 0; a < active_.size(); ++a) {
    const std::uint32_t i = active_[a];
    intact_search_[a] = f.intact_count[i];
    for (std::uint64_t e = touch_offset_[i]; e < touch_offset_[i + 1]; ++e)
      touch_bonded_[e] = intact_bond(f, i, touch_[e]) ? 1 : 0;
  }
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
  // The k that can reach each j of a point's neighbourhood are listed at the point's first
  // evaluation as a direct contact point (candidates): most points near another body never
  // become one before the next search (a falling packing searches every few steps). A point
  // found dense at its last listing is taken as dense again without listing; every eighth
  // search lists anew. Either path adds the same terms in the same order.
  cand_built_.resize(active_.size());
  cand_dense_.resize(active_.size());
  dense_hint_.resize(N, 0);
  const bool hints = stats_.searches % 8 != 0;
  for (std::size_t a = 0; a < active_.size(); ++a)
    cand_built_[a] = cand_dense_[a] = hints && dense_hint_[active_[a]] ? 1 : 0;
  cand_store_.resize(active_.size());
  cand_begin_.assign(near_.size(), 0);
  cand_count_.assign(near_.size(), 0);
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

void TouchAwareContact::candidates(std::size_t a, const ContactPoints& p, const ContactFamilies& f) {
  // A term needs |y_k − y_j| < r_c; both points move at most a skin from their positions at
  // the search, so the k within r_c + 2 skin of j there (padded by 1e-9 relative against
  // rounding) are all that can reach j before the next search. The family is today's (bonds
  // broken since the search are gone from it): the lists refresh_bonds would have made. The
  // flag: bonded to j now, which only a break can change (contact_pairs.cpp).
  const std::uint32_t i = active_[a];
  const double* y0 = y_search_.data();
  const double cand_r = (rc_ + 2 * skin_) * (1 + 1e-9), cand_r2 = cand_r * cand_r;
  std::vector<std::uint32_t>& out = cand_store_[a];
  out.clear();
  for (std::uint64_t e = near_offset_[a]; e < near_offset_[a + 1]; ++e) {
    const std::uint32_t j = near_[e];
    const bool check_bonds = bondable(p.body[i], p.body[j]);
    cand_begin_[e] = static_cast<std::uint32_t>(out.size());
    for (std::uint32_t t = 0; t <= fam_count_[a]; ++t) {
      const std::uint32_t k = t == 0 ? i : fam_[fam_offset_[a] + t - 1];
      if (dist2(&y0[3 * k], &y0[3 * j]) < cand_r2)
        out.push_back(check_bonds && intact_bond(f, k, j) ? t | detail::kBondedAtSearch : t);
    }
    cand_count_[e] = static_cast<std::uint32_t>(out.size() - cand_begin_[e]);
  }
  cand_built_[a] = 1;
  // Where testing the whole family eight k at a time (family_sum) costs less than the lists'
  // one candidate at a time, drop them. The estimated cost of an evaluation, in candidate
  // tests: 2 per family member copied, 4/3 per eight-wide test of each j. Chosen on two
  // cases where one path is clearly faster (docs/contact.md §1): the smoke's rigid packing
  // (lists of 44 % of the pairs) ran in 17.0 s through the lists and 15.6 s with this choice;
  // the quickstart's bonds sample spent 12.1 s in the contact without lists, 7.1 s with this
  // choice (6.95 s with lists everywhere, 7.25 s with a copy cost of 2/3); the lists of its
  // clogs sample hold 10 % of the pairs.
  const std::uint64_t nj = near_offset_[a + 1] - near_offset_[a], m = std::uint64_t{fam_count_[a]} + 1;
  cand_dense_[a] = dense_hint_[i] = 6 * m + 4 * nj * ((m + 7) / 8) < 3 * out.size() ? 1 : 0;
  if (cand_dense_[a]) out.clear();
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
    if (!cand_built_[a] || cand_dense_[a]) continue;
    for (std::uint64_t e = near_offset_[a]; e < near_offset_[a + 1]; ++e) {
      std::uint32_t* c = &cand_store_[a][cand_begin_[e]];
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
