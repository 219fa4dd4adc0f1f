// The touch-aware contact's pair terms and law (docs/contact.md §2, DESIGN eqs. 12–13), the
// friction springs, and the scatter of the contact and repulsion forces onto the points.
#include "pd/contact.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "pd/contact_law.hpp"
#include "contact_detail.hpp"

namespace pd {

using detail::dist2;
using detail::intact_bond;

bool TouchAwareContact::bondable(int a, int b) const {
  const auto B = static_cast<std::uint64_t>(kind_.size());
  const std::uint64_t key = static_cast<std::uint64_t>(std::min(a, b)) * B + static_cast<std::uint64_t>(std::max(a, b));
  return std::binary_search(bondable_.begin(), bondable_.end(), key);
}

double TouchAwareContact::mu(int a, int b) const {
  const bool platen = kind_[a] == BodyKind::platen || kind_[b] == BodyKind::platen;
  return platen && opt_.platen_friction >= 0 ? opt_.platen_friction : opt_.friction;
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
      // A plain loop, summed in q order: an `omp simd reduction` here did not vectorise (the
      // sqrt may set errno) and kept Q in memory, a store-to-load round trip per term.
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

void TouchAwareContact::trade_contacts() {
  // The contacts whose j* another process owns go there, those whose j* is owned here come
  // in, in the contact order of the single process ((point, body) ascending: local indices
  // ascend with the global ones).
  const auto owned = exchange_->owned();
  std::vector<SharedContact> out;
  for (const Contact& c : contacts_) {
    if (owned[c.partner]) continue;
    out.push_back({c.point, c.partner, c.body, {c.G[0], c.G[1], c.G[2]}, c.normal_force, c.kn});
  }
  const std::size_t own = contacts_.size();
  for (const SharedContact& sc : exchange_->trade(out)) {
    contacts_.push_back({.point = sc.point,
                         .partner = sc.partner,
                         .body = sc.body,
                         .G = {sc.force[0], sc.force[1], sc.force[2]},
                         .normal_force = sc.normal_force,
                         .kn = sc.stiffness});
  }
  auto before = [](const Contact& a, const Contact& b) {
    return a.point != b.point ? a.point < b.point : a.body < b.body;
  };
  std::sort(contacts_.begin() + static_cast<std::ptrdiff_t>(own), contacts_.end(), before);
  std::inplace_merge(contacts_.begin(), contacts_.begin() + static_cast<std::ptrdiff_t>(own), contacts_.end(),
                     before);
}

}  // namespace pd
