// The touch-aware contact (docs/contact.md): its checks and scales, and the steps of an evaluation.
#include "pd/contact.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "geom/error.hpp"
#include "pd/contact_law.hpp"
#include "contact_detail.hpp"
#include "format_number.hpp"
#include "parallel.hpp"

namespace pd {

namespace {

using geom::InputError;

using detail::capable;
using detail::dist2;
using detail::num;

// The other bodies a point can touch at once: a point near more keeps the first eight its
// touch candidates (ascending point index) reach.
constexpr int kMaxBodies = 8;

double upper_median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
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
                           : std::max(opt.contact_radius_factor * upper_median(h), 2.5 * out.max_radius);
  // An eighth of the median radius: the forces do not depend on the skin (the lists are
  // supersets), only the cost does. Measured on the quickstart's clogs sample (1 thread, 1/s to
  // its post-peak stop): contact 17.5 s at r/2, 14.3 s at r/4, 12.5 s at r/8, 12.8 s at r/16;
  // a thinner skin searches more often, a thicker one tests more pairs each step.
  out.skin = opt.skin > 0 ? opt.skin : 0.125 * upper_median(r);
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
// A contact's evaluation is the sequence of steps below (the search's in contact_search.cpp,
// the pairs' in contact_pairs.cpp); each reads what the ones before left in the members (the
// candidate lists of the last search, contacts_, force_).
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
    // The normal's family: the intact members within 2 r_c now, in family order. The list holds
    // those within 2 r_c + 2 skin at the last search; all of it would make the normal depend on
    // when that search ran (and a restart, which searches at once, go another way).
    const double reach2 = 4 * rc_ * rc_;
    for (std::size_t u = 0; u < cpoints_.size(); ++u) {
      const std::size_t a = cand_active[u];
      const std::uint32_t i = cpoints_[u];
      for (std::uint32_t q = 0; q < fam_count_[a]; ++q) {
        const std::uint32_t k = fam_[fam_offset_[a] + q];
        if (dist2(&p.y[3 * i], &p.y[3 * k]) < reach2) nb.push_back(k);
      }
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

}  // namespace pd
