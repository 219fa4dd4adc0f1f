// The touch-aware contact's pair terms and law (docs/contact.md §2, DESIGN eqs. 12–13), the
// friction springs, and the scatter of the contact and repulsion forces onto the points.
#include "pd/contact.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#if defined(__AVX512F__)
// GCC 12's own AVX-512 headers trip -Wmaybe-uninitialized (their undefined pass-through
// operands), as in core/simd.hpp.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif

#include "pd/contact_law.hpp"
#include "contact_detail.hpp"

namespace pd {

using detail::dist2;
using detail::intact_bond;

namespace {

// The k side of a contact's terms (contact_sum): i and its family row (same body, intact, within
// 2 r_c + 2 skin of i at the search), positions t = 0 (i) and t ≥ 1 (fam[t − 1]); in_k[t] says
// whether k lies within 2 r_c of i now (1), not (2) or is not yet known (0): no j lies within
// r_c of both i and a farther k, and the results on record summed only the k within it.
struct KSide {
  const double *y, *vol;
  std::uint32_t i;
  const std::uint32_t* fam;
  double four_rc2;
  std::uint8_t* in_k;
  const std::uint32_t* intact_at_search;  // #N intact_row_count at the search
  std::uint32_t point(std::uint32_t t) const { return t == 0 ? i : fam[t - 1]; }
  bool within(std::uint32_t t) const {
    if (in_k[t] == 0) in_k[t] = t == 0 || dist2(&y[3 * fam[t - 1]], &y[3 * i]) < four_rc2 ? 1 : 2;
    return in_k[t] == 1;
  }
};

// |y_k − y_j|² as the results on record computed it: on AVX-512 as family_sum's eight-wide
// fma(dz, dz, fma(dx, dx, dy²)); elsewhere the scalar expression as GCC contracts it.
inline double reach_d2(double dx, double dy, double dz) {
#if defined(__AVX512F__)
  return std::fma(dz, dz, std::fma(dx, dx, dy * dy));
#else
  return dx * dx + dy * dy + dz * dz;
#endif
}

// Q_j = Σ_k V_k/|y_k − y_j| over the k within r_c of j and, with kCheckBonds, not bonded to j
// (eqs. 12–13), summed in k order: the results on record were made so. Only j's candidates
// from the search (ascending t) are tested; every other k is out of reach and added nothing
// before. The tests are the old vector loop's: d² < r_c² without the bond check, !(d² ≥ r_c²)
// with it.
// @param[out] in_reach  terms counted
template <bool kCheckBonds>
double reach_sum(const KSide& K, const std::uint32_t* cand, std::uint32_t ncand, const double yj[3],
                 std::uint32_t j, double rc2, const ContactFamilies& f, std::uint64_t& in_reach) {
  double Q = 0;
  for (std::uint32_t c = 0; c < ncand; ++c) {
    const std::uint32_t t = cand[c] & ~detail::kBondedAtSearch, k = K.point(t);
    const double* yk = &K.y[3 * k];
    const double d2 = reach_d2(yk[0] - yj[0], yk[1] - yj[1], yk[2] - yj[2]);
    if (kCheckBonds) {
      // Not bonded at the search: not bonded now. Bonded then and no bond of k broken since:
      // bonded now. Otherwise the row tells.
      if (d2 >= rc2) continue;
      if ((cand[c] & detail::kBondedAtSearch) &&
          (detail::intact_row_count(f, k) == K.intact_at_search[k] || intact_bond(f, k, j)))
        continue;
    } else if (!(d2 < rc2)) {
      continue;
    }
    if (!K.within(t)) continue;
    Q += K.vol[k] / std::sqrt(d2);
    ++in_reach;
  }
  return Q;
}

// The k side of a dense contact (contact_sum): i and its family within 2 r_c of i, copied
// into arrays, #n.
struct KTerms {
  const double *x, *y, *z, *v;
  const std::uint32_t* k;
  std::size_t n;
};

// reach_sum over every k of K: for a point whose candidates are a large part of its family
// (a rigid packing's thin shells: 44 %), testing all of them eight at a time is cheaper than
// one candidate at a time. The distances, the test and the terms go eight k at a time with
// AVX-512 (the same d² as reach_d2, a correctly rounded sqrt and division); only those in
// reach are then added, in k order: the same terms in the same order as reach_sum.
// @param[out] in_reach  terms counted
template <bool kCheckBonds>
double family_sum(const KTerms& K, const double yj[3], std::uint32_t j, double rc2, const ContactFamilies& f,
                  std::uint64_t& in_reach) {
  double Q = 0;
  std::size_t q = 0;
#if defined(__AVX512F__)
  const __m512d jx = _mm512_set1_pd(yj[0]), jy = _mm512_set1_pd(yj[1]), jz = _mm512_set1_pd(yj[2]);
  const __m512d r2 = _mm512_set1_pd(rc2);
  alignas(64) double t[8];
  for (; q < K.n; q += 8) {
    const std::size_t left = K.n - q;
    const __mmask8 live = left >= 8 ? __mmask8(0xff) : __mmask8((1u << left) - 1u);
    const __m512d dx = _mm512_sub_pd(_mm512_maskz_loadu_pd(live, K.x + q), jx);
    const __m512d dy = _mm512_sub_pd(_mm512_maskz_loadu_pd(live, K.y + q), jy);
    const __m512d dz = _mm512_sub_pd(_mm512_maskz_loadu_pd(live, K.z + q), jz);
    const __m512d d2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy)));
    unsigned in = _mm512_mask_cmp_pd_mask(live, d2, r2, kCheckBonds ? _CMP_NGE_UQ : _CMP_LT_OQ);
    if (!in) continue;
    _mm512_store_pd(t, _mm512_maskz_div_pd(__mmask8(in), _mm512_maskz_loadu_pd(live, K.v + q),
                                           _mm512_sqrt_pd(d2)));
    for (; in; in &= in - 1) {
      const int lane = __builtin_ctz(in);
      if (kCheckBonds && intact_bond(f, K.k[q + static_cast<std::size_t>(lane)], j)) continue;
      Q += t[lane];
      ++in_reach;
    }
  }
#endif
  for (; q < K.n; ++q) {
    const double d2 = reach_d2(K.x[q] - yj[0], K.y[q] - yj[1], K.z[q] - yj[2]);
    if (kCheckBonds ? (d2 >= rc2 || intact_bond(f, K.k[q], j)) : !(d2 < rc2)) continue;
    Q += K.v[q] / std::sqrt(d2);
    ++in_reach;
  }
  return Q;
}

}  // namespace

bool TouchAwareContact::bondable(int a, int b) const {
  const auto B = static_cast<std::uint64_t>(kind_.size());
  const std::uint64_t key = static_cast<std::uint64_t>(std::min(a, b)) * B + static_cast<std::uint64_t>(std::max(a, b));
  return std::binary_search(bondable_.begin(), bondable_.end(), key);
}

double TouchAwareContact::mu(int a, int b) const {
  const bool platen = kind_[a] == BodyKind::platen || kind_[b] == BodyKind::platen;
  return platen && opt_.platen_friction >= 0 ? opt_.platen_friction : opt_.friction;
}

// Scratch of one thread in pair_terms: L_i of the contact at hand, and its k within 2 r_c,
// written by index into arrays that only grow (building the lists by push_back was a third of
// contact_sum's perf samples; by index the smoke run's contact time fell 8 %).
struct TouchAwareContact::PairScratch {
  std::vector<double> lx, ly, lz, lv;
  std::vector<std::uint32_t> lj;
  std::vector<std::uint64_t> le;  // j's near_ entry
  std::vector<std::uint8_t> in_k;  // KSide::in_k
  std::vector<double> kx, ky, kz, kv;  // KTerms
  std::vector<std::uint32_t> kk;
  // Room for n entries in each L array and m in in_k and the k arrays.
  void fit(std::size_t n, std::size_t m) {
    if (lj.size() < n) lx.resize(n), ly.resize(n), lz.resize(n), lv.resize(n), lj.resize(n), le.resize(n);
    if (in_k.size() < m) in_k.resize(m), kx.resize(m), ky.resize(m), kz.resize(m), kv.resize(m), kk.resize(m);
  }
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
                                      PairScratch& s, std::uint64_t& terms, std::uint64_t& checks) {
  const std::uint32_t i = c.point;
  // The lists of i's neighbourhood entries, made once per search (one thread holds each i).
  if (!cand_built_[c.active]) candidates(c.active, p, f);
  const double* yi = &p.y[3 * i];
  const double rc2 = rc_ * rc_;
  // L_i: points of B within r_c of i.
  const std::uint64_t near_begin = near_offset_[c.active], near_end = near_offset_[c.active + 1];
  const std::uint32_t fam_n = fam_count_[c.active];
  s.fit(near_end - near_begin, std::size_t{fam_n} + 1);
  const double* y = p.y.data();
  const double* vol = p.volume.data();
  std::size_t nl = 0;
  for (std::uint64_t e = near_begin; e < near_end; ++e) {
    const std::uint32_t j = near_[e];
    if (p.body[j] != c.body || dist2(yi, &y[3 * j]) >= rc2) continue;
    s.lx[nl] = y[3 * j], s.ly[nl] = y[3 * j + 1], s.lz[nl] = y[3 * j + 2];
    s.lv[nl] = vol[j], s.lj[nl] = j, s.le[nl] = e;
    ++nl;
  }
  const bool check_bonds = bondable(p.body[i], c.body);
  double S = 0;
  if (cand_dense_[c.active]) {
    // k ∈ {i} ∪ H_i within 2 r_c of i (no j lies within r_c of both i and a farther k), from
    // the family cached by the search, every one tested (family_sum).
    const std::uint32_t* fam = &fam_[fam_offset_[c.active]];
    std::size_t nk = 0;
    for (std::uint32_t t = 0; t <= fam_n; ++t) {
      const std::uint32_t k = t == 0 ? i : fam[t - 1];
      if (t > 0 && !(dist2(&y[3 * k], yi) < 4 * rc2)) continue;
      s.kx[nk] = y[3 * k], s.ky[nk] = y[3 * k + 1], s.kz[nk] = y[3 * k + 2];
      s.kv[nk] = vol[k], s.kk[nk] = k;
      ++nk;
    }
    const KTerms K{s.kx.data(), s.ky.data(), s.kz.data(), s.kv.data(), s.kk.data(), nk};
    for (std::size_t l = 0; l < nl; ++l) {
      std::uint64_t in_reach = 0;
      const double yj[3] = {s.lx[l], s.ly[l], s.lz[l]};
      const double Q = check_bonds ? family_sum<true>(K, yj, s.lj[l], rc2, f, in_reach)
                                   : family_sum<false>(K, yj, s.lj[l], rc2, f, in_reach);
      S += s.lv[l] * Q;
      terms += in_reach;
      checks += nk;
    }
    return S;
  }
  // k ∈ {i} ∪ H_i, from j's candidates; whether within 2 r_c of i, on demand.
  std::fill_n(s.in_k.begin(), std::size_t{fam_n} + 1, std::uint8_t{0});
  const KSide K{y, vol, i, &fam_[fam_offset_[c.active]], 4 * rc2, s.in_k.data(), intact_at_search_.data()};
  // The terms (k, j), j ∈ L_i ∩ L_k not bonded to k (eqs. 12–13): S = Σ_j V_j Σ_k V_k/|y_k − y_j|;
  // the bond check only where the two bodies can be bonded (reach_sum, family_sum).
  for (std::size_t l = 0; l < nl; ++l) {
    std::uint64_t in_reach = 0;
    const double yj[3] = {s.lx[l], s.ly[l], s.lz[l]};
    const std::uint32_t* cand = &cand_store_[c.active][cand_begin_[s.le[l]]];
    const std::uint32_t ncand = cand_count_[s.le[l]];
    const double Q = check_bonds ? reach_sum<true>(K, cand, ncand, yj, s.lj[l], rc2, f, in_reach)
                                 : reach_sum<false>(K, cand, ncand, yj, s.lj[l], rc2, f, in_reach);
    S += s.lv[l] * Q;
    terms += in_reach;
    checks += ncand;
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
