// Over 500 lines: one class's steps sharing its state and inline pair helpers; split pending a bit-identity check.
#include "pd/contact.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "geom/error.hpp"
#include "pd/contact_law.hpp"
#include "parallel.hpp"
#include "format_number.hpp"

namespace pd {

namespace {

using geom::InputError;

using detail::num;

// The other bodies a point can touch at once: a point near more keeps the first eight its
// touch candidates (ascending point index) reach.
constexpr int kMaxBodies = 8;

double dist2(const double* a, const double* b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

// Whether k and j share an intact bond: j in the intact (ascending) part of row k (a ghost's:
// of its row among this process's points).
bool intact_bond(const ContactFamilies& f, std::uint32_t k, std::uint32_t j) {
  if (f.offset[k + 1] == f.offset[k] && !f.ghost_offset.empty()) {
    const std::uint32_t* b = f.ghost_neighbor.data() + f.ghost_offset[k];
    return std::binary_search(b, b + f.ghost_intact_count[k], j);
  }
  const std::uint32_t* b = f.neighbor.data() + f.offset[k];
  return std::binary_search(b, b + f.intact_count[k], j);
}

// A point that can be a direct contact point (or the j* it touches): on its body's surface,
// or exposed by a broken bond (a crack face).
bool capable(const ContactPoints& p, const ContactFamilies& f, std::size_t i) {
  if (p.surface[i]) return true;
  return f.exposed.empty() ? f.intact_count[i] < f.offset[i + 1] - f.offset[i] : f.exposed[i] != 0;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

/// Points binned into cubic cells (sorted by cell key, then index): fixed-radius queries whose
/// results come out ascending, whatever the thread count.
class CellGrid {
 public:
  /// @param[in] y       #N×3 positions [m]
  /// @param[in] subset  the points to bin (ascending), or null: all of them
  /// @param[in] cell    cell edge [m]
  CellGrid(std::span<const double> y, const std::vector<std::uint32_t>* subset, double cell) : cell_(cell) {
    const std::size_t n = subset ? subset->size() : y.size() / 3;
    auto point = [&](std::size_t u) { return subset ? (*subset)[u] : static_cast<std::uint32_t>(u); };
    for (int c = 0; c < 3; ++c) {
      lo_[c] = std::numeric_limits<double>::infinity();
      double hi = -lo_[c];
      for (std::size_t u = 0; u < n; ++u) {
        lo_[c] = std::min(lo_[c], y[3 * point(u) + c]);
        hi = std::max(hi, y[3 * point(u) + c]);
      }
      dim_[c] = n ? static_cast<std::int64_t>(std::floor((hi - lo_[c]) / cell_)) + 1 : 1;
    }
    entries_.resize(n);
    for (std::size_t u = 0; u < n; ++u) entries_[u] = {key(&y[3 * point(u)]), point(u)};
    std::sort(entries_.begin(), entries_.end());
    // A table of where each cell starts, when the box holds not many more cells than points
    // (a sparse box keeps the binary search).
    const double cells = static_cast<double>(dim_[0]) * static_cast<double>(dim_[1]) * static_cast<double>(dim_[2]);
    if (cells <= 8.0 * static_cast<double>(n) + 4096) {
      start_.assign(static_cast<std::size_t>(cells) + 1, 0);
      std::size_t e = 0;
      for (std::size_t k = 0; k < start_.size(); ++k) {
        while (e < n && entries_[e].key < k) ++e;
        start_[k] = static_cast<std::uint32_t>(e);
      }
    }
  }

  /// Calls visit(j) for every point in the 27 cells around q (a superset of the points within
  /// one cell edge of q).
  template <class F>
  void around(const double* q, F&& visit) const {
    std::int64_t c[3];
    for (int d = 0; d < 3; ++d) c[d] = static_cast<std::int64_t>(std::floor((q[d] - lo_[d]) / cell_));
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const std::int64_t x = c[0] + dx, yy = c[1] + dy, z = c[2] + dz;
          if (x < 0 || yy < 0 || z < 0 || x >= dim_[0] || yy >= dim_[1] || z >= dim_[2]) continue;
          const std::uint64_t k = static_cast<std::uint64_t>(x + dim_[0] * (yy + dim_[1] * z));
          if (!start_.empty()) {
            for (std::uint32_t e = start_[k]; e < start_[k + 1]; ++e) visit(entries_[e].point);
            continue;
          }
          auto it = std::lower_bound(entries_.begin(), entries_.end(), Entry{k, 0});
          for (; it != entries_.end() && it->key == k; ++it) visit(it->point);
        }
  }

 private:
  struct Entry {
    std::uint64_t key;
    std::uint32_t point;
    bool operator<(const Entry& o) const { return key < o.key || (key == o.key && point < o.point); }
  };
  std::uint64_t key(const double* q) const {
    std::int64_t c[3];
    for (int d = 0; d < 3; ++d)
      c[d] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((q[d] - lo_[d]) / cell_)), 0, dim_[d] - 1);
    return static_cast<std::uint64_t>(c[0] + dim_[0] * (c[1] + dim_[1] * c[2]));
  }
  double cell_;
  double lo_[3];
  std::int64_t dim_[3];
  std::vector<Entry> entries_;
  std::vector<std::uint32_t> start_;  // #cells+1 first entry of each cell, or empty
};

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

// CSR of per-query lists built in parallel, flattened in query order.
template <class Query>
void build_csr(std::size_t nq, Query&& query, std::vector<std::uint64_t>& offset,
               std::vector<std::uint32_t>& entries) {
  std::vector<std::vector<std::uint32_t>> lists(nq);
#pragma omp parallel for schedule(dynamic, 256) if (nq >= detail::kParallelMinPoints)
  for (std::size_t q = 0; q < nq; ++q) {
    query(q, lists[q]);
    std::sort(lists[q].begin(), lists[q].end());
  }
  offset.assign(nq + 1, 0);
  for (std::size_t q = 0; q < nq; ++q) offset[q + 1] = offset[q] + lists[q].size();
  entries.resize(offset[nq]);
  for (std::size_t q = 0; q < nq; ++q) std::copy(lists[q].begin(), lists[q].end(), entries.begin() + offset[q]);
}

}  // namespace

ContactScales contact_scales(const ContactOptions& opt, std::span<const double> volume,
                             std::span<const double> radius, std::span<const std::uint8_t> surface) {
  ContactScales out;
  // Point spacing and radius of the surface points (all points if none is flagged).
  std::vector<double> h, r;
  for (std::size_t i = 0; i < volume.size(); ++i) {
    out.max_radius = std::max(out.max_radius, radius[i]);
    if (surface[i]) {
      h.push_back(std::cbrt(volume[i]));
      r.push_back(radius[i]);
    }
  }
  if (h.empty())
    for (std::size_t i = 0; i < volume.size(); ++i) {
      h.push_back(std::cbrt(volume[i]));
      r.push_back(radius[i]);
    }
  // Default: the factor × the median spacing, at least 1.25 × the largest touch distance.
  out.contact_radius = opt.contact_radius > 0
                           ? opt.contact_radius
                           : std::max(opt.contact_radius_factor * median(h), 2.5 * out.max_radius);
  out.skin = opt.skin > 0 ? opt.skin : 0.5 * median(r);
  return out;
}

TouchAwareContact::TouchAwareContact(const ContactOptions& opt, double horizon, const ContactBodies& bodies,
                                     const ContactPoints& p)
    : opt_(opt), horizon_(horizon) {
  auto finite_nonneg = [](double v) { return v >= 0 && std::isfinite(v); };
  if (!(opt.stiffness > 0) || !std::isfinite(opt.stiffness))
    throw InputError("contact: stiffness " + num(opt.stiffness) + " N/m must be positive (the paper: 550e6)");
  if (!finite_nonneg(opt.friction))
    throw InputError("contact: friction coefficient " + num(opt.friction) + " must be ≥ 0 (the paper: 0.5)");
  if (!std::isfinite(opt.platen_friction))
    throw InputError("contact: platen friction must be finite (< 0 = the contact's friction)");
  if (!(opt.damping_ratio >= 0 && opt.damping_ratio < 1))
    throw InputError("contact: damping ratio " + num(opt.damping_ratio) + " must be in [0, 1) (the paper: 0.05)");
  if (!finite_nonneg(opt.contact_radius) || !(opt.contact_radius_factor > 0) ||
      !std::isfinite(opt.contact_radius_factor))
    throw InputError("contact: contact radius " + num(opt.contact_radius) + " m must be ≥ 0 (0 = " +
                     num(opt.contact_radius_factor) + " × point spacing) and its factor positive");
  if (!finite_nonneg(opt.stiffness_cap))
    throw InputError("contact: stiffness cap " + num(opt.stiffness_cap) +
                     " must be ≥ 0 (a multiple of the PD bond stiffness; 0 = no cap)");
  if (!finite_nonneg(opt.skin)) throw InputError("contact: skin " + num(opt.skin) + " m must be ≥ 0 (0 = automatic)");
  if (!(horizon > 0) || !std::isfinite(horizon))
    throw InputError("contact: horizon " + num(horizon) + " m must be positive");
  n_ = p.size();
  if (p.x.size() != 3 * n_ || p.radius.size() != n_ || p.density.size() != n_ || p.bulk_modulus.size() != n_ ||
      p.body.size() != n_ || p.surface.size() != n_)
    throw InputError("contact: the point arrays have different lengths");
  kind_.assign(bodies.kind.begin(), bodies.kind.end());
  for (std::size_t i = 0; i < n_; ++i) {
    if (!(p.radius[i] > 0) || !std::isfinite(p.radius[i]) || !(p.volume[i] > 0) || !std::isfinite(p.volume[i]))
      throw InputError("contact: point " + std::to_string(i) + " has radius " + num(p.radius[i]) + " m and volume " +
                       num(p.volume[i]) + " m³; contact needs positive radii and volumes");
    if (p.body[i] < 0 || static_cast<std::size_t>(p.body[i]) >= kind_.size())
      throw InputError("contact: point " + std::to_string(i) + " names body " + std::to_string(p.body[i]) +
                       " of " + std::to_string(kind_.size()));
    r_max_ = std::max(r_max_, p.radius[i]);
  }
  const std::size_t B = kind_.size();
  for (std::size_t k = 0; k + 1 < bodies.bondable_pairs.size(); k += 2) {
    const auto a = static_cast<std::uint64_t>(std::min(bodies.bondable_pairs[k], bodies.bondable_pairs[k + 1]));
    const auto b = static_cast<std::uint64_t>(std::max(bodies.bondable_pairs[k], bodies.bondable_pairs[k + 1]));
    bondable_.push_back(a * B + b);
  }
  std::sort(bondable_.begin(), bondable_.end());

  const ContactScales scales = contact_scales(opt, p.volume, p.radius, p.surface);
  rc_ = scales.contact_radius;
  skin_ = scales.skin;
  if (!(rc_ > 2 * r_max_))
    throw InputError("contact: contact radius " + num(rc_) + " m must exceed the largest touch distance 2 r_max = " +
                     num(2 * r_max_) + " m (raise the contact radius or its factor)");
  c_ = contact_law::micromodulus(opt.stiffness, horizon);
  springs_.assign(n_ * kSlots * 4, 0.0);
  for (std::size_t s = 0; s < n_ * kSlots; ++s) springs_[4 * s + 3] = -1;
  force_.assign(3 * n_, 0.0);
  body_force_.assign(3 * B, 0.0);
  loaded_mark_.assign(n_, 0);
}

void TouchAwareContact::distribute(std::shared_ptr<ContactExchange> exchange) {
  if (exchange && exchange->owned().size() != n_)
    throw InputError("contact: the exchange describes " + std::to_string(exchange->owned().size()) +
                     " points, the contact has " + std::to_string(n_));
  exchange_ = std::move(exchange);
}

bool TouchAwareContact::bondable(int a, int b) const {
  const auto B = static_cast<std::uint64_t>(kind_.size());
  const std::uint64_t key = static_cast<std::uint64_t>(std::min(a, b)) * B + static_cast<std::uint64_t>(std::max(a, b));
  return std::binary_search(bondable_.begin(), bondable_.end(), key);
}

double TouchAwareContact::mu(int a, int b) const {
  const bool platen = kind_[a] == BodyKind::platen || kind_[b] == BodyKind::platen;
  return platen && opt_.platen_friction >= 0 ? opt_.platen_friction : opt_.friction;
}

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
  const CellGrid grid(p.y, &near_points, reach);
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

// A contact's evaluation is the sequence of steps below; each reads what the ones before
// left in the members (the candidate lists of the last search, contacts_, force_).
void TouchAwareContact::evaluate(const ContactPoints& p, const ContactFamilies& f, const NormalFunction& normals,
                                 double dt, ContactSearch when) {
  if (p.size() != n_)
    throw InputError("contact: evaluated with " + std::to_string(p.size()) + " points, built for " +
                     std::to_string(n_));
  ++stats_.evaluations;
  if (search_due(p, f, when)) search(p, f);
  refresh_bonds(f);
  find_touching(p, f);
  const double max_overlap = make_contacts(p, normals);
  const PairCounts counts = pair_terms(p, f, dt);
  release_springs(p.size(), dt);
  if (exchange_) trade_contacts();
  scatter();
  const std::size_t repulsion = opt_.repulsion ? repel(p, f) : 0;
  sum_bodies(p);
  record(counts, repulsion, max_overlap);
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
    // The family shrinks to the members still bonded (in place, order kept).
    std::uint32_t keep = 0;
    for (std::uint32_t q = 0; q < fam_count_[a]; ++q) {
      const std::uint32_t k = fam_[fam_offset_[a] + q];
      if (intact_bond(f, i, k)) fam_[fam_offset_[a] + keep++] = k;
    }
    fam_count_[a] = keep;
  }
}

void TouchAwareContact::find_touching(const ContactPoints& p, const ContactFamilies& f) {
  // Direct contact points (eq. 11): per point i and other body B, the nearest capable point
  // j* not bonded to i; in touch when d = |y_i − y_j*| < R = r_i + r_j*. Ties go to the
  // lower index (lists ascend). The overlap is measured between the points (not along the
  // normal): a gap along n would jump where curved surfaces tilt against each other
  // (docs/contact.md).
  found_.resize(active_.size() * kMaxBodies);
  nfound_.assign(active_.size(), 0);
#pragma omp parallel for schedule(static) if (active_.size() >= detail::kParallelMinPoints)
  for (std::size_t a = 0; a < active_.size(); ++a) {
    const std::uint32_t i = active_[a];
    if (!capable(p, f, i)) continue;
    Candidate* best = &found_[a * kMaxBodies];
    int nb = 0;
    for (std::uint64_t e = touch_offset_[i]; e < touch_offset_[i + 1]; ++e) {
      const std::uint32_t j = touch_[e];
      if (touch_bonded_[e] || !capable(p, f, j)) continue;
      const double d2 = dist2(&p.y[3 * i], &p.y[3 * j]);
      int s = 0;
      while (s < nb && best[s].body != p.body[j]) ++s;
      if (s == nb) {
        if (nb == kMaxBodies) continue;
        best[nb++] = {j, p.body[j], d2};
      } else if (d2 < best[s].d2) {
        best[s] = {j, p.body[j], d2};
      }
    }
    int keep = 0;
    for (int s = 0; s < nb; ++s) {
      const double R = p.radius[i] + p.radius[best[s].partner];
      if (best[s].d2 < R * R && best[s].d2 > 0) best[keep++] = best[s];
    }
    // Bodies in ascending order: the contacts of a point in a fixed order.
    std::sort(best, best + keep, [](const Candidate& x, const Candidate& y) { return x.body < y.body; });
    nfound_[a] = static_cast<std::uint8_t>(keep);
  }
}

double TouchAwareContact::make_contacts(const ContactPoints& p, const NormalFunction& normals) {
  std::vector<std::uint32_t> cand_active;  // the direct contact points' index in active_
  cpoints_.clear();
  for (std::size_t a = 0; a < active_.size(); ++a)
    if (nfound_[a]) cpoints_.push_back(active_[a]), cand_active.push_back(static_cast<std::uint32_t>(a));
  std::vector<double> n_buf(3 * cpoints_.size(), 0.0);
  // Only the surface_normal direction needs the normals (their cost is ~20 % of the contact).
  if (!cpoints_.empty() && normals && opt_.direction == ContactDirection::surface_normal) {
    std::vector<std::uint64_t> nb_offset(cpoints_.size() + 1, 0);
    std::vector<std::uint32_t> nb;
    for (std::size_t u = 0; u < cpoints_.size(); ++u) {
      const std::size_t a = cand_active[u];
      nb.insert(nb.end(), fam_.begin() + static_cast<std::ptrdiff_t>(fam_offset_[a]),
                fam_.begin() + static_cast<std::ptrdiff_t>(fam_offset_[a] + fam_count_[a]));
      nb_offset[u + 1] = nb.size();
    }
    normals(NormalRequest{cpoints_, nb_offset, nb}, n_buf);
  }
  // The contacts, ascending in (point, body), and where each point's first one is.
  contacts_.clear();
  cfirst_.clear();
  double max_overlap = 0;
  for (std::size_t u = 0; u < cpoints_.size(); ++u) {
    const std::uint32_t i = cpoints_[u];
    const std::size_t a = cand_active[u];
    const double* n = &n_buf[3 * u];
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    cfirst_.push_back(static_cast<std::uint32_t>(contacts_.size()));
    for (int s = 0; s < nfound_[a]; ++s) {
      const Candidate& b = found_[a * kMaxBodies + s];
      Contact c;
      c.point = i;
      c.partner = b.partner;
      c.body = b.body;
      c.active = static_cast<std::uint32_t>(a);
      c.d = std::sqrt(b.d2);
      c.R = p.radius[i] + p.radius[b.partner];
      // The force's direction: the line from i to j* (centre_line), or the outward normal of A
      // at i (surface_normal; none known: the line to j*).
      const bool use_normal = opt_.direction == ContactDirection::surface_normal && nn > 0;
      for (int q = 0; q < 3; ++q) c.n[q] = use_normal ? n[q] / nn : (p.y[3 * b.partner + q] - p.y[3 * i + q]) / c.d;
      max_overlap = std::max(max_overlap, (c.R - c.d) / c.R);
      contacts_.push_back(c);
    }
  }
  cfirst_.push_back(static_cast<std::uint32_t>(contacts_.size()));
  return max_overlap;
}

// Scratch of one thread in pair_terms: L_i of the contact at hand, and its k within 2 r_c.
struct TouchAwareContact::PairScratch {
  std::vector<double> lx, ly, lz, lv;
  std::vector<std::uint32_t> lj;
  std::vector<double> kx, ky, kz, kv;
  std::vector<std::uint32_t> kk;
};

TouchAwareContact::PairCounts TouchAwareContact::pair_terms(const ContactPoints& p, const ContactFamilies& f,
                                                            double dt) {
  // One task per direct contact point: its friction slots are its own.
  std::uint64_t terms = 0, checks = 0;
  std::size_t exhausted = 0;
  const std::size_t U = cpoints_.size();
#pragma omp parallel if (U >= 64)
  {
    PairScratch scratch;
#pragma omp for schedule(dynamic, 4) reduction(+ : terms, checks, exhausted)
    for (std::size_t u = 0; u < U; ++u) {
      const std::uint32_t i = cpoints_[u];
      bool slot_used[kSlots] = {};
      for (std::uint32_t ci = cfirst_[u]; ci < cfirst_[u + 1]; ++ci) {
        Contact& c = contacts_[ci];
        const double S = contact_sum(p, f, c, scratch, terms, checks);
        c.G[0] = c.G[1] = c.G[2] = 0;
        c.normal_force = 0;
        if (S > 0) apply_law(p, c, S, dt, slot_used, exhausted);
      }
      // Springs of bodies i no longer touches go.
      if (dt > 0)
        for (int s = 0; s < kSlots; ++s)
          if (!slot_used[s]) {
            double* sp = &springs_[(static_cast<std::size_t>(i) * kSlots + s) * 4];
            sp[0] = sp[1] = sp[2] = 0;
            sp[3] = -1;
          }
    }
  }
  return {terms, checks, exhausted};
}

double TouchAwareContact::contact_sum(const ContactPoints& p, const ContactFamilies& f, const Contact& c,
                                      PairScratch& s, std::uint64_t& terms, std::uint64_t& checks) const {
  const std::uint32_t i = c.point;
  const double* yi = &p.y[3 * i];
  const double rc2 = rc_ * rc_;
  // L_i: points of B within r_c of i.
  s.lx.clear(), s.ly.clear(), s.lz.clear(), s.lv.clear(), s.lj.clear();
  for (std::uint64_t e = near_offset_[c.active]; e < near_offset_[c.active + 1]; ++e) {
    const std::uint32_t j = near_[e];
    if (p.body[j] != c.body || dist2(yi, &p.y[3 * j]) >= rc2) continue;
    s.lx.push_back(p.y[3 * j]), s.ly.push_back(p.y[3 * j + 1]), s.lz.push_back(p.y[3 * j + 2]);
    s.lv.push_back(p.volume[j]), s.lj.push_back(j);
  }
  // k ∈ {i} ∪ H_i within 2 r_c of i (no j lies within r_c of both i and a farther k), from
  // the family cached by the search.
  s.kx.clear(), s.ky.clear(), s.kz.clear(), s.kv.clear(), s.kk.clear();
  const std::uint32_t* fam = &fam_[fam_offset_[c.active]];
  for (std::uint32_t t = 0; t <= fam_count_[c.active]; ++t) {
    const std::uint32_t k = t == 0 ? i : fam[t - 1];
    if (t > 0 && !(dist2(&p.y[3 * k], yi) < 4 * rc2)) continue;
    s.kx.push_back(p.y[3 * k]), s.ky.push_back(p.y[3 * k + 1]), s.kz.push_back(p.y[3 * k + 2]);
    s.kv.push_back(p.volume[k]), s.kk.push_back(k);
  }
  // The terms (k, j), j ∈ L_i ∩ L_k not bonded to k (eqs. 12–13): S = Σ_j V_j Σ_k V_k/|y_k − y_j|,
  // the k sum vectorised where no pair of the two bodies can be bonded.
  const bool check_bonds = bondable(p.body[i], c.body);
  const std::size_t nl = s.lj.size(), nk = s.kk.size();
  double S = 0;
  for (std::size_t l = 0; l < nl; ++l) {
    const double jx = s.lx[l], jy = s.ly[l], jz = s.lz[l];
    double Q = 0;
    std::uint64_t in_reach = 0;
    if (check_bonds) {
      for (std::size_t q = 0; q < nk; ++q) {
        const double dx = s.kx[q] - jx, dy = s.ky[q] - jy, dz = s.kz[q] - jz;
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 >= rc2 || intact_bond(f, s.kk[q], s.lj[l])) continue;
        Q += s.kv[q] / std::sqrt(d2);
        ++in_reach;
      }
    } else {
      const double* kx = s.kx.data();
      const double* ky = s.ky.data();
      const double* kz = s.kz.data();
      const double* kv = s.kv.data();
#pragma omp simd reduction(+ : Q, in_reach)
      for (std::size_t q = 0; q < nk; ++q) {
        const double dx = kx[q] - jx, dy = ky[q] - jy, dz = kz[q] - jz;
        const double d2 = dx * dx + dy * dy + dz * dz;
        const bool in = d2 < rc2;
        Q += in ? kv[q] / std::sqrt(d2) : 0.0;
        in_reach += in ? 1 : 0;
      }
    }
    S += s.lv[l] * Q;
    terms += in_reach;
    checks += nk;
  }
  return S;
}

void TouchAwareContact::apply_law(const ContactPoints& p, Contact& c, double S, double dt, bool* slot_used,
                                  std::size_t& exhausted) {
  const std::uint32_t i = c.point, j = c.partner;
  // The contact's total force acts on the direct pair (i, j*) (docs/contact.md §2), with the
  // pair's relative velocity and reduced mass, written as the terms' weighted means
  // v̄ = (S Δv)/S and m* = S²/(S² (1/m_i + 1/m_j)): not Δv and m_i m_j/(m_i + m_j) to the last
  // bit, and the results on record were made with these.
  double vr[3];
  for (int q = 0; q < 3; ++q) vr[q] = S * (p.v[3 * i + q] - p.v[3 * j + q]) / S;
  const double mi = p.density[i] * p.volume[i], mj = p.density[j] * p.volume[j];
  const double m_eff = S * S / (S * S * (1.0 / mi + 1.0 / mj));
  // Along the normal n of i (outward of A); the stiffness cap scales c by the smaller factor
  // of the pair (cap_stiffness).
  const double* n = c.n;
  const double half_c = factor_.empty() ? 0.5 * c_ : 0.5 * c_ * std::min(factor_[i], factor_[j]);
  const double delta = contact_law::overlap_ratio(c.R, c.d);
  const double Fn = contact_law::normal_force(half_c, delta, S);
  c.kn = contact_law::normal_stiffness(half_c, S, c.R, c.d);
  const double vn = vr[0] * n[0] + vr[1] * n[1] + vr[2] * n[2];  // > 0: approaching
  const double N = contact_law::damped_normal_force(Fn, opt_.damping_ratio, m_eff * c.kn, vn);
  // Friction: the stick spring of the contact of i with B (its slot), stretched by the slip;
  // dt = 0 applies the stored spring unchanged (exact restarts).
  double t[3] = {0, 0, 0};
  const double mu_c = mu(p.body[i], c.body);
  if (mu_c > 0) {
    double* slot = friction_slot(i, c.body, dt, slot_used);
    if (slot) {
      for (int q = 0; q < 3; ++q) t[q] = slot[q];
    } else {
      ++exhausted;
    }
    if (dt > 0) {
      contact_law::stick_slip(t, n, vr, vn, c.kn, dt, mu_c * N);
      if (slot)
        for (int q = 0; q < 3; ++q) slot[q] = t[q];
    }
  }
  // Force on i: −N n + t (−it on j*).
  for (int q = 0; q < 3; ++q) c.G[q] = -N * n[q] + t[q];
  c.normal_force = N;
}

double* TouchAwareContact::friction_slot(std::uint32_t i, int body, double dt, bool* slot_used) {
  // A slot holds the spring of the contact of i with one body; a new contact takes a free
  // slot only when time advances (dt > 0), so a re-evaluation leaves the history as it was.
  int free_slot = -1;
  for (int s = 0; s < kSlots; ++s) {
    double* sp = &springs_[(static_cast<std::size_t>(i) * kSlots + s) * 4];
    if (sp[3] == body) {
      slot_used[s] = true;
      return sp;
    }
    if (sp[3] < 0 && !slot_used[s] && free_slot < 0) free_slot = s;
  }
  if (!(dt > 0) || free_slot < 0) return nullptr;
  double* slot = &springs_[(static_cast<std::size_t>(i) * kSlots + free_slot) * 4];
  slot[0] = slot[1] = slot[2] = 0;
  slot[3] = body;
  slot_used[free_slot] = true;
  return slot;
}

void TouchAwareContact::release_springs(std::size_t N, double dt) {
  // Springs of points that touch nothing now go (cpoints_ ascends: merge). Only the points of
  // the last such clean-up's contacts can hold one (slots are taken only at dt > 0), unless
  // history() handed the springs out since: then all points are looked at.
  if (!(dt > 0)) return;
  auto clear = [&](std::size_t i) {
    for (int s = 0; s < kSlots; ++s) {
      double* sp = &springs_[(i * kSlots + s) * 4];
      if (sp[3] >= 0) sp[0] = sp[1] = sp[2] = 0, sp[3] = -1;
    }
  };
  const std::size_t U = cpoints_.size();
  std::size_t u = 0;
  const std::size_t M = sprung_valid_ ? sprung_.size() : N;
  for (std::size_t m = 0; m < M; ++m) {
    const std::size_t i = sprung_valid_ ? sprung_[m] : m;
    while (u < U && cpoints_[u] < i) ++u;
    if (u < U && cpoints_[u] == i) continue;
    clear(i);
  }
  sprung_.assign(cpoints_.begin(), cpoints_.end());
  sprung_valid_ = true;
}

void TouchAwareContact::load(std::uint32_t k, double s, const double* G) {
  for (int q = 0; q < 3; ++q) force_[3 * k + q] += s * G[q];
  if (!loaded_mark_[k]) loaded_mark_[k] = 1, loaded_.push_back(k);
}

void TouchAwareContact::scatter() {
  // Every contact once on each side, in contact order (serial: the same sums for any thread
  // count).
  for (std::uint32_t k : loaded_) {
    force_[3 * k] = force_[3 * k + 1] = force_[3 * k + 2] = 0;
    loaded_mark_[k] = 0;
  }
  loaded_.clear();
  for (const Contact& c : contacts_) {
    if (c.normal_force == 0 && c.G[0] == 0 && c.G[1] == 0 && c.G[2] == 0) continue;
    load(c.point, 1.0, c.G);
    load(c.partner, -1.0, c.G);
  }
}

std::size_t TouchAwareContact::repel(const ContactPoints& p, const ContactFamilies& f) {
  // Repulsion across broken bonds of one body (pd/contact_law.hpp): F = k (d_r − d) along the
  // pair when d < d_r, with a dashpot of ratio ζ. Each point gathers over its own row; the
  // pair's two forces are exact negatives.
  const std::size_t N = p.size();
  std::vector<std::uint32_t> broken;
  for (std::size_t i = 0; i < N; ++i)
    if (f.intact_count[i] < f.offset[i + 1] - f.offset[i]) broken.push_back(static_cast<std::uint32_t>(i));
  std::vector<double> rep(3 * broken.size(), 0.0);
  const double c_per_K = contact_law::micromodulus(1.0, horizon_);
  const double zeta = opt_.damping_ratio;
  std::size_t pairs = 0;
#pragma omp parallel for schedule(static) reduction(+ : pairs) if (broken.size() >= 1024)
  for (std::size_t b = 0; b < broken.size(); ++b) {
    const std::uint32_t i = broken[b];
    for (std::uint64_t e = f.offset[i] + f.intact_count[i]; e < f.offset[i + 1]; ++e) {
      const std::uint32_t j = f.neighbor[e];
      if (p.body[j] != p.body[i]) continue;
      const double xi = std::sqrt(dist2(&p.x[3 * i], &p.x[3 * j]));
      const double dr = contact_law::repulsion_distance(p.radius[i] + p.radius[j], xi);
      const double d2 = dist2(&p.y[3 * i], &p.y[3 * j]);
      if (!(d2 < dr * dr) || !(d2 > 0)) continue;
      const double d = std::sqrt(d2);
      double e_ij[3], vn = 0;
      for (int q = 0; q < 3; ++q) {
        e_ij[q] = (p.y[3 * i + q] - p.y[3 * j + q]) / d;  // from j to i
        vn += (p.v[3 * i + q] - p.v[3 * j + q]) * e_ij[q];   // < 0: approaching
      }
      const double k = contact_law::repulsion_stiffness(c_per_K, p.bulk_modulus[i], p.volume[i], p.volume[j], xi);
      const double mi = p.density[i] * p.volume[i], mj = p.density[j] * p.volume[j];
      const double F = contact_law::damped_normal_force(k * (dr - d), zeta, k * mi * mj / (mi + mj), -vn);
      for (int q = 0; q < 3; ++q) rep[3 * b + q] += F * e_ij[q];
      ++pairs;
    }
  }
  for (std::size_t b = 0; b < broken.size(); ++b) {
    if (rep[3 * b] == 0 && rep[3 * b + 1] == 0 && rep[3 * b + 2] == 0) continue;
    load(broken[b], 1.0, &rep[3 * b]);
  }
  return pairs;
}

void TouchAwareContact::sum_bodies(const ContactPoints& p) {
  // Loaded points ascending, body sums in that order.
  std::sort(loaded_.begin(), loaded_.end());
  std::fill(body_force_.begin(), body_force_.end(), 0.0);
  for (std::uint32_t k : loaded_)
    for (int q = 0; q < 3; ++q) body_force_[3 * p.body[k] + q] += force_[3 * k + q];
}

void TouchAwareContact::record(const PairCounts& counts, std::size_t repulsion, double max_overlap) {
  direct_.resize(contacts_.size());
  for (std::size_t k = 0; k < contacts_.size(); ++k)
    direct_[k] = {contacts_[k].point, contacts_[k].partner, contacts_[k].body, contacts_[k].normal_force,
                  contacts_[k].kn};
  stats_.direct_contacts = contacts_.size();
  stats_.contact_points = cpoints_.size();
  stats_.pair_terms = counts.terms;
  stats_.pair_checks = counts.checks;
  stats_.total_pair_terms += counts.terms;
  stats_.repulsion_pairs = repulsion;
  stats_.slots_exhausted = counts.exhausted;
  stats_.max_overlap_ratio = max_overlap;
}

void TouchAwareContact::trade_contacts() {
  // The contacts whose j* another process owns go there, those whose j* is owned here come
  // in, in the contact order of the single process ((point, body) ascending: local indices
  // ascend with the global ones).
  const auto owned = exchange_->owned();
  std::vector<SharedContact> out;
  for (const Contact& c : contacts_) {
    if (owned[c.partner]) continue;
    SharedContact sc;
    sc.point = c.point;
    sc.partner = c.partner;
    sc.body = c.body;
    for (int q = 0; q < 3; ++q) sc.force[q] = c.G[q];
    sc.normal_force = c.normal_force;
    sc.stiffness = c.kn;
    out.push_back(sc);
  }
  const std::size_t own = contacts_.size();
  for (const SharedContact& sc : exchange_->trade(out)) {
    Contact c;
    c.point = sc.point;
    c.partner = sc.partner;
    c.body = sc.body;
    for (int q = 0; q < 3; ++q) c.G[q] = sc.force[q];
    c.normal_force = sc.normal_force;
    c.kn = sc.stiffness;
    contacts_.push_back(c);
  }
  auto before = [](const Contact& a, const Contact& b) {
    return a.point != b.point ? a.point < b.point : a.body < b.body;
  };
  std::sort(contacts_.begin() + static_cast<std::ptrdiff_t>(own), contacts_.end(), before);
  std::inplace_merge(contacts_.begin(), contacts_.begin() + static_cast<std::ptrdiff_t>(own), contacts_.end(),
                     before);
}

void TouchAwareContact::add_stiffness(const ContactPoints& p, const ContactFamilies& f,
                                      std::span<const double> reference_normal, std::span<double> kappa) const {
  if (opt_.step_bound == ContactStepBound::measured) return;
  if (factor_.empty()) return estimate_stiffness(p, f, reference_normal, kappa);
  std::vector<double> k(p.size(), 0.0);
  estimate_stiffness(p, f, reference_normal, k);
  for (std::size_t i = 0; i < k.size(); ++i) kappa[i] += factor_[i] * k[i];
}

void TouchAwareContact::add_engaged_stiffness(std::span<const double> volume, std::span<double> kappa,
                                              std::vector<std::uint32_t>& points) const {
  auto add = [&](std::uint32_t k, double kn) {
    if (kappa[k] == 0) points.push_back(k);
    kappa[k] += kn / volume[k];
  };
  for (const Contact& c : contacts_) {
    if (!(c.kn > 0)) continue;
    add(c.point, c.kn);
    add(c.partner, c.kn);
  }
}

void TouchAwareContact::cap_stiffness(const ContactPoints& p, const ContactFamilies& f,
                                      std::span<const double> reference_normal,
                                      std::span<const double> bond_stiffness) {
  if (!(opt_.stiffness_cap > 0)) return;
  if (bond_stiffness.size() != p.size())
    throw InputError("contact: bond stiffness for " + std::to_string(bond_stiffness.size()) + " points, contact has " +
                     std::to_string(p.size()));
  std::vector<double> k(p.size(), 0.0);
  estimate_stiffness(p, f, reference_normal, k);
  factor_.assign(p.size(), 1.0);
  for (std::size_t i = 0; i < k.size(); ++i)
    if (k[i] > 0 && bond_stiffness[i] > 0) factor_[i] = std::min(1.0, opt_.stiffness_cap * bond_stiffness[i] / k[i]);
  // A ghost's estimate needs its whole row: its owner's factor.
  if (exchange_) exchange_->update_ghosts(factor_);
}

void TouchAwareContact::estimate_stiffness(const ContactPoints& p, const ContactFamilies& f,
                                           std::span<const double> reference_normal, std::span<double> kappa) const {
  const std::size_t N = p.size();
  const double rc2 = rc_ * rc_;
  // One body alone never touches another: its broken bonds' repulsion has the bond's own
  // stiffness, which the stable step holds already.
  bool several = false;
  for (std::size_t i = 1; i < N && !several; ++i) several = p.body[i] != p.body[0];
  if (!several) return;
  // The direct pair carries k_n = ½ c S_i R/d² (R/d² ≤ 1.1/R up to 5 % overlap). S_i is
  // estimated at the reference configuration with the other body taken as the mirror image
  // of i's own neighbourhood in the tangent plane r_i outside i (a flat contact of the same
  // point density). A point carries its own contact and is the touching point j* of the
  // other body's: kMultiplicity springs to points of its own mass, whose Gershgorin bound is
  // 2 k/m each (docs/contact.md; the tangential spring acts in the orthogonal directions).
  constexpr double kMultiplicity = 3;
  const std::span<const std::uint8_t> owned = exchange_ ? exchange_->owned() : std::span<const std::uint8_t>{};
#pragma omp parallel for schedule(dynamic, 64) if (N >= 1024)
  for (std::size_t i = 0; i < N; ++i) {
    // (a ghost's row is its owner's: its estimate is made there)
    if (!capable(p, f, i) || (!owned.empty() && !owned[i])) continue;
    const int A = p.body[i];
    double n[3] = {0, 0, 0};
    if (!reference_normal.empty()) {
      const double* n0 = &reference_normal[3 * i];
      const double len = std::sqrt(n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]);
      if (len > 0)
        for (int q = 0; q < 3; ++q) n[q] = n0[q] / len;
    }
    // Family of i within 2 r_c (farther points have no j within r_c of both).
    std::vector<std::uint32_t> fam{static_cast<std::uint32_t>(i)};
    for (std::uint64_t e = f.offset[i]; e < f.offset[i] + f.intact_count[i]; ++e) {
      const std::uint32_t k = f.neighbor[e];
      if (p.body[k] == A && dist2(&p.x[3 * k], &p.x[3 * i]) < 4 * rc2) fam.push_back(k);
    }
    const bool flat = n[0] != 0 || n[1] != 0 || n[2] != 0;
    if (!flat) n[2] = 1;  // no normal: mirror in an arbitrary plane (any is as good)
    // Mirror plane through x_i + r_i n, normal n: x' = x + 2 (s − (x − x_i)·n) n, s = r_i.
    // Only the points at or behind i's tangent plane take part: on a curved surface the
    // others stick out towards the plane, and their images would sit on top of them.
    std::vector<double> mj;  // mirrored points within r_c of i: x, y, z, V, r
    std::vector<std::uint32_t> behind;
    for (std::uint32_t k : fam) {
      double y[3];
      double s = 0;
      for (int q = 0; q < 3; ++q) s += (p.x[3 * k + q] - p.x[3 * i + q]) * n[q];
      if (s > 0) continue;
      behind.push_back(k);
      for (int q = 0; q < 3; ++q) y[q] = p.x[3 * k + q] + 2 * (p.radius[i] - s) * n[q];
      if (dist2(y, &p.x[3 * i]) < rc2) mj.insert(mj.end(), {y[0], y[1], y[2], p.volume[k], p.radius[k]});
    }
    double S = 0;
    for (std::uint32_t k : behind)
      for (std::size_t l = 0; l < mj.size(); l += 5) {
        // No pair is closer than touching (less the 5 % overlap the stiffness allows).
        const double touch = 0.95 * (p.radius[k] + mj[l + 4]);
        const double d2 = std::max(dist2(&p.x[3 * k], &mj[l]), touch * touch);
        if (d2 < rc2) S += p.volume[k] * mj[l + 3] / std::sqrt(d2);
      }
    const double kn = 0.5 * c_ * S * 1.1 / (2 * p.radius[i]);
    kappa[i] += 2 * kMultiplicity * kn / p.volume[i];
  }
}

}  // namespace pd
