#include "lps_kernel.hpp"

#include <omp.h>

#include <algorithm>
#include <numeric>
#include <type_traits>
#include <vector>

#include "pd/lps.hpp"
#include "parallel.hpp"
#include "simd.hpp"

namespace pd::detail {

namespace {

template <class Real>
struct VectorBackend {
  using type = simd::Scalar<Real>;
};
#if defined(PD_SIMD_AVX512)
template <>
struct VectorBackend<float> {
  using type = simd::Avx512Float;
};
template <>
struct VectorBackend<double> {
  using type = simd::Avx512Double;
};
#endif

// Rows differ in length (surface points have fewer bonds): a dynamic schedule balances
// them; the result of each point does not depend on which thread computes it.
constexpr int kRowChunk = 512;

// One batch of bonds of row i: reference ξ (from the records), Y = ξ + η, |Y|, and
// η·(ξ + Y) = |Y|² − |ξ|² (lps::extension).
template <class B>
struct BondGeometry {
  typename B::V xi[3];
  typename B::V y[3];
  typename B::V y_len;
  typename B::V y2_minus_xi2;
  typename B::V pad[2];  // the neighbours' PointRecord::pad, read only with kPad
};

// @param j  the batch's neighbour indices (B::lanes of them, live lanes only read)
// kPad: also the records' pad (plain LPS: the neighbours' a, b, pack_coefficients).
template <class B, bool kPad = false, class Rec>
inline BondGeometry<B> bond_geometry(const Rec* rec, const Rec& ri, const std::uint32_t* j, typename B::M live) {
  using V = typename B::V;
  static_assert(sizeof(Rec) == 8 * sizeof(typename B::Real), "gather_fields reads 8-Real records");
  BondGeometry<B> g;
  V xu[kPad ? 8 : 6];  // x[0..3), u[0..3) (and pad[0..2)) of each lane's neighbour
  B::gather_fields(&rec[0].x[0], j, live, xu);
  if constexpr (kPad) g.pad[0] = xu[6], g.pad[1] = xu[7];
  V dot = B::zero();
  V y2 = B::zero();
  for (int c = 0; c < 3; ++c) {
    g.xi[c] = xu[c] - B::set1(ri.x[c]);
    const V eta = xu[3 + c] - B::set1(ri.u[c]);
    g.y[c] = g.xi[c] + eta;
    dot = dot + eta * (g.xi[c] + g.y[c]);
    y2 = y2 + g.y[c] * g.y[c];
  }
  g.y_len = B::sqrt(y2);
  g.y2_minus_xi2 = dot;
  return g;
}

// DESIGN §3.2: s = e/|ξ| > s_c breaks the bond (tension only). Screens the batch with the
// smallest s_c of all types and looks up the bond's own s_c for the few lanes that pass;
// returns `live` without the lanes that broke, whose row positions go to `broken`.
template <class B>
inline typename B::M screen_breaks(const Bonds& bonds, const BreakRule& rule, std::uint64_t begin,
                                   std::uint64_t k, typename B::V e, typename B::V xl,
                                   typename B::M live, std::vector<std::uint32_t>& broken) {
  using Real = typename B::Real;
  if (!rule.enabled) return live;
  const typename B::M over =
      B::and_(B::greater(e, B::set1(static_cast<Real>(rule.min_critical_stretch)) * xl), live);
  if (!B::bits(over)) return live;
  alignas(64) Real e_lane[B::lanes];
  B::store(e_lane, e);
  typename B::M ok = live;
  for (int lane = 0; lane < B::lanes; ++lane) {
    if (!((B::bits(over) >> lane) & 1u)) continue;
    const std::uint64_t p = k + static_cast<std::uint64_t>(lane);
    const Real threshold =
        static_cast<Real>(rule.critical_stretch[bonds.type[p]]) * static_cast<Real>(bonds.xi_len[p]);
    if (e_lane[lane] > threshold) {
      broken.push_back(static_cast<std::uint32_t>(p - begin));
      ok = B::clear(ok, lane);
    }
  }
  return ok;
}

template <class B>
double dilatation_row(const PointRecord<typename B::Real>* rec, std::size_t i, const Bonds& bonds,
                      const BreakRule& rule, std::vector<std::uint32_t>& broken) {
  using V = typename B::V;
  const std::uint64_t begin = bonds.offset[i];
  const std::uint64_t end = begin + bonds.intact_count[i];
  V sum = B::zero();
  for (std::uint64_t k = begin; k < end; k += B::lanes) {
    const auto live = B::tail(static_cast<std::int64_t>(end - k));
    const V xl = B::load(bonds.xi_len.data() + k, live);
    const V w = B::load(bonds.weight.data() + k, live);
    const BondGeometry<B> g = bond_geometry<B>(rec, rec[i], bonds.neighbor.data() + k, live);
    const V e = lps::extension(g.y2_minus_xi2, g.y_len, xl);
    const auto ok = screen_breaks<B>(bonds, rule, begin, k, e, xl, live, broken);
    sum = sum + B::select(ok, lps::dilatation_term(w, xl, e));
  }
  return static_cast<double>(B::sum(sum));
}

template <class B>
void moment_row(const PointRecord<typename B::Real>* rec, std::size_t i, const Bonds& bonds,
                const BreakRule& rule, std::vector<std::uint32_t>& broken, double* moment) {
  using V = typename B::V;
  const std::uint64_t begin = bonds.offset[i];
  const std::uint64_t end = begin + bonds.intact_count[i];
  V s[6] = {B::zero(), B::zero(), B::zero(), B::zero(), B::zero(), B::zero()};
  for (std::uint64_t k = begin; k < end; k += B::lanes) {
    const auto live = B::tail(static_cast<std::int64_t>(end - k));
    const V xl = B::load(bonds.xi_len.data() + k, live);
    const V w = B::load(bonds.weight.data() + k, live);
    const BondGeometry<B> g = bond_geometry<B>(rec, rec[i], bonds.neighbor.data() + k, live);
    const V e = lps::extension(g.y2_minus_xi2, g.y_len, xl);
    const auto ok = screen_breaks<B>(bonds, rule, begin, k, e, xl, live, broken);
    // ω V' e ξξᵀ/|ξ|: the bond's share of Σ ω V' |ξ| e n⊗n (surface_correction.hpp).
    const V c = B::select(ok, w * e / xl);
    s[0] = s[0] + c * g.xi[0] * g.xi[0];
    s[1] = s[1] + c * g.xi[1] * g.xi[1];
    s[2] = s[2] + c * g.xi[2] * g.xi[2];
    s[3] = s[3] + c * g.xi[1] * g.xi[2];
    s[4] = s[4] + c * g.xi[0] * g.xi[2];
    s[5] = s[5] + c * g.xi[0] * g.xi[1];
  }
  for (int q = 0; q < 6; ++q) moment[q] = static_cast<double>(B::sum(s[q]));
}

// Shared by both force rows: with the bond's pair force state t (per unit weight),
// accumulates weight · t · Y/|Y|.
template <class B>
struct ForceBatch {
  typename B::V e;      // extension
  typename B::V inv_y;  // 1/|Y|
};

template <class B>
inline ForceBatch<B> force_batch(const BondGeometry<B>& g, typename B::V xl) {
  using Real = typename B::Real;
  using V = typename B::V;
  // |Y| → 0 (two points pressed onto each other) is guarded; never reached in practice.
  const V y_len = B::max(g.y_len, B::set1(Real(1e-30)));
  // One division for both e = η·(ξ+Y)/(|Y| + |ξ|) and 1/|Y|: q = 1/(|Y| (|Y| + |ξ|)).
  const V y_plus = y_len + xl;
  const V q = B::set1(Real(1)) / (y_len * y_plus);
  return {g.y2_minus_xi2 * y_len * q, y_plus * q};
}

// One bond's term of the LPS energy residual Σ ω (e − θ|ξ|/3)² V' (lps_residual_row and the
// force row's ResidualSums share it: the same operations, so the same bits).
template <class B>
inline typename B::V lps_residual_term(const BondGeometry<B>& g, typename B::V xl, typename B::V w,
                                       typename B::V theta3) {
  const typename B::V e = lps::extension(g.y2_minus_xi2, g.y_len, xl);
  return lps::deviatoric_energy_term(w, e, theta3 * xl);
}

// ξᵀTξ with T in the AffineCoefficients::t layout.
template <class V>
inline V quadratic_form(const V t[6], const V xi[3]) {
  return t[0] * xi[0] * xi[0] + t[1] * xi[1] * xi[1] + t[2] * xi[2] * xi[2] + t[3] * xi[1] * xi[2] +
         t[4] * xi[0] * xi[2] + t[5] * xi[0] * xi[1];
}

// One bond's term of the affine model's residual Σ ω (e − ξᵀEξ/|ξ|)² V'.
template <class B>
inline typename B::V affine_residual_term(const BondGeometry<B>& g, typename B::V xl, typename B::V w,
                                          const typename B::V E[6]) {
  const typename B::V e = lps::extension(g.y2_minus_xi2, g.y_len, xl);
  return lps::deviatoric_energy_term(w, e, quadratic_form(E, g.xi) / xl);
}

// With kResidual also point i's energy residual (ResidualSums) from θ_i = *state.
template <class B, bool kResidual>
void force_row(const PointRecord<typename B::Real>* rec, const LpsCoefficients<typename B::Real>* coef,
               std::size_t i, const Bonds& bonds, double* f, const double* state, double* residual) {
  using Real = typename B::Real;
  using Rec = PointRecord<Real>;
  using V = typename B::V;
  const Rec& ri = rec[i];
  const std::uint64_t begin = bonds.offset[i];
  const std::uint64_t end = begin + bonds.intact_count[i];
  const V ai = B::set1(coef[i].a), bi = B::set1(coef[i].b);
  V f0 = B::zero(), f1 = B::zero(), f2 = B::zero();
  V theta3 = B::zero(), res = B::zero();
  if constexpr (kResidual) theta3 = B::set1(static_cast<Real>(*state / 3.0));
  for (std::uint64_t k = begin; k < end; k += B::lanes) {
    const auto live = B::tail(static_cast<std::int64_t>(end - k));
    const V xl = B::load(bonds.xi_len.data() + k, live);
    const V w = B::load(bonds.weight.data() + k, live);
    // The neighbours' a, b ride in their records (pack_coefficients): the loads of the records
    // fetch them, where two gathers from coef did (a fifth of this loop's time, perf).
    const BondGeometry<B> g = bond_geometry<B, true>(rec, ri, bonds.neighbor.data() + k, live);
    const ForceBatch<B> fb = force_batch<B>(g, xl);
    const V aj = g.pad[0];
    const V bj = g.pad[1];
    // DESIGN §3.1: f_i += (t_i<ξ> + t_j<−ξ>) M V', M = Y/|Y|.
    const V t = lps::pair_force_state(ai + aj, bi + bj, xl, fb.e);
    const V c = B::select(live, w * t * fb.inv_y);
    f0 = f0 + c * g.y[0];
    f1 = f1 + c * g.y[1];
    f2 = f2 + c * g.y[2];
    if constexpr (kResidual) res = res + B::select(live, lps_residual_term<B>(g, xl, w, theta3));
  }
  f[0] = static_cast<double>(B::sum(f0));
  f[1] = static_cast<double>(B::sum(f1));
  f[2] = static_cast<double>(B::sum(f2));
  if constexpr (kResidual) *residual = static_cast<double>(B::sum(res));
}

// With kResidual also point i's energy residual (ResidualSums) from its strain E = state[0..6).
template <class B, bool kResidual>
void force_row(const PointRecord<typename B::Real>* rec, const AffineCoefficients<typename B::Real>* coef,
               std::size_t i, const Bonds& bonds, double* f, const double* state, double* residual) {
  using Real = typename B::Real;
  using Rec = PointRecord<Real>;
  using V = typename B::V;
  const Rec& ri = rec[i];
  const std::uint64_t begin = bonds.offset[i];
  const std::uint64_t end = begin + bonds.intact_count[i];
  V ti[6];
  for (int q = 0; q < 6; ++q) ti[q] = B::set1(coef[i].t[q]);
  const V bi = B::set1(coef[i].b);
  V f0 = B::zero(), f1 = B::zero(), f2 = B::zero();
  V E[6], res = B::zero();
  for (int q = 0; q < 6; ++q) E[q] = kResidual ? B::set1(static_cast<Real>(state[q])) : B::zero();
  for (std::uint64_t k = begin; k < end; k += B::lanes) {
    const auto live = B::tail(static_cast<std::int64_t>(end - k));
    const V xl = B::load(bonds.xi_len.data() + k, live);
    const V w = B::load(bonds.weight.data() + k, live);
    const BondGeometry<B> g = bond_geometry<B>(rec, ri, bonds.neighbor.data() + k, live);
    const ForceBatch<B> fb = force_batch<B>(g, xl);
    V cj[7];  // T (6) and b of each lane's neighbour
    B::gather_fields(&coef[0].t[0], bonds.neighbor.data() + k, live, cj);
    V tsum[6];
    for (int q = 0; q < 6; ++q) tsum[q] = ti[q] + cj[q];
    const V bj = cj[6];
    // t_i + t_j = ξᵀ(T_i + T_j)ξ/|ξ| + (b_i + b_j) e (surface_correction.hpp).
    const V t = quadratic_form(tsum, g.xi) / xl + (bi + bj) * fb.e;
    const V c = B::select(live, w * t * fb.inv_y);
    f0 = f0 + c * g.y[0];
    f1 = f1 + c * g.y[1];
    f2 = f2 + c * g.y[2];
    if constexpr (kResidual) res = res + B::select(live, affine_residual_term<B>(g, xl, w, E));
  }
  f[0] = static_cast<double>(B::sum(f0));
  f[1] = static_cast<double>(B::sum(f1));
  f[2] = static_cast<double>(B::sum(f2));
  if constexpr (kResidual) *residual = static_cast<double>(B::sum(res));
}

template <class B>
double lps_residual_row(const PointRecord<typename B::Real>* rec, std::size_t i, const Bonds& bonds,
                        double theta) {
  using Real = typename B::Real;
  using V = typename B::V;
  const std::uint64_t begin = bonds.offset[i];
  const std::uint64_t end = begin + bonds.intact_count[i];
  const V theta3 = B::set1(static_cast<Real>(theta / 3.0));
  V sum = B::zero();
  for (std::uint64_t k = begin; k < end; k += B::lanes) {
    const auto live = B::tail(static_cast<std::int64_t>(end - k));
    const V xl = B::load(bonds.xi_len.data() + k, live);
    const V w = B::load(bonds.weight.data() + k, live);
    const BondGeometry<B> g = bond_geometry<B>(rec, rec[i], bonds.neighbor.data() + k, live);
    sum = sum + B::select(live, lps_residual_term<B>(g, xl, w, theta3));
  }
  return static_cast<double>(B::sum(sum));
}

template <class B>
double affine_residual_row(const PointRecord<typename B::Real>* rec, std::size_t i, const Bonds& bonds,
                           const double* strain) {
  using Real = typename B::Real;
  using V = typename B::V;
  const std::uint64_t begin = bonds.offset[i];
  const std::uint64_t end = begin + bonds.intact_count[i];
  V E[6];
  for (int q = 0; q < 6; ++q) E[q] = B::set1(static_cast<Real>(strain[q]));
  V sum = B::zero();
  for (std::uint64_t k = begin; k < end; k += B::lanes) {
    const auto live = B::tail(static_cast<std::int64_t>(end - k));
    const V xl = B::load(bonds.xi_len.data() + k, live);
    const V w = B::load(bonds.weight.data() + k, live);
    const BondGeometry<B> g = bond_geometry<B>(rec, rec[i], bonds.neighbor.data() + k, live);
    sum = sum + B::select(live, affine_residual_term<B>(g, xl, w, E));
  }
  return static_cast<double>(B::sum(sum));
}

// Pass 1 over all points with any row function `row(i, broken, sums)`; the row's breaks are
// applied (row reordered) before `finish` sees its sums.
template <class Row>
std::uint64_t run_breaking_pass(Bonds& bonds, const RowFinish& finish, Row row) {
  const std::size_t N = bonds.points();
  std::uint64_t nbroken = 0;  // an integer sum: exact in any order
#pragma omp parallel reduction(+ : nbroken) if (bonds.size() >= kParallelMinBonds)
  {
    std::vector<std::uint32_t> broken;
    double sums[6];
#pragma omp for schedule(dynamic, kRowChunk)
    for (std::size_t i = 0; i < N; ++i) {
      broken.clear();
      row(i, broken, sums);
      if (!broken.empty()) {
        nbroken += broken.size();
        break_bonds_in_row(bonds, i, broken);
      }
      finish(i, sums);
    }
  }
  return nbroken;
}

template <class Row>
void run_pass(const Bonds& bonds, Row row) {
  const std::size_t N = bonds.points();
#pragma omp parallel for schedule(dynamic, kRowChunk) if (bonds.size() >= kParallelMinBonds)
  for (std::size_t i = 0; i < N; ++i) row(i);
}

}  // namespace

void break_bonds_in_row(Bonds& bonds, std::size_t i, std::span<const std::uint32_t> broken) {
  const std::uint64_t begin = bonds.offset[i];
  const std::uint32_t len = static_cast<std::uint32_t>(bonds.offset[i + 1] - begin);
  std::vector<std::uint8_t> is_broken(len, 0);
  for (std::uint32_t p = bonds.intact_count[i]; p < len; ++p) is_broken[p] = 1;
  for (std::uint32_t p : broken) is_broken[p] = 1;
  std::vector<std::uint32_t> order(len);
  std::iota(order.begin(), order.end(), 0u);
  const std::uint32_t* nb = bonds.neighbor.data() + begin;
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return is_broken[a] != is_broken[b] ? is_broken[a] < is_broken[b] : nb[a] < nb[b];
  });
  auto permute = [&](auto& arr) {
    using T = typename std::decay_t<decltype(arr)>::value_type;
    std::vector<T> tmp(len);
    for (std::uint32_t p = 0; p < len; ++p) tmp[p] = arr[begin + order[p]];
    std::copy(tmp.begin(), tmp.end(), arr.begin() + static_cast<std::ptrdiff_t>(begin));
  };
  permute(bonds.neighbor);
  permute(bonds.xi_len);
  permute(bonds.weight);
  permute(bonds.type);
  bonds.intact_count[i] -= static_cast<std::uint32_t>(broken.size());
}

template <class Real>
std::uint64_t dilatation_pass(const PointRecord<Real>* rec, Bonds& bonds, const BreakRule& rule,
                              const RowFinish& finish, bool vectorize) {
  auto run = [&]<class B>() {
    return run_breaking_pass(bonds, finish, [&](std::size_t i, std::vector<std::uint32_t>& broken, double* sums) {
      sums[0] = dilatation_row<B>(rec, i, bonds, rule, broken);
    });
  };
  return vectorize ? run.template operator()<typename VectorBackend<Real>::type>()
                   : run.template operator()<simd::Scalar<Real>>();
}

template <class Real>
std::uint64_t moment_pass(const PointRecord<Real>* rec, Bonds& bonds, const BreakRule& rule,
                          const RowFinish& finish, bool vectorize) {
  auto run = [&]<class B>() {
    return run_breaking_pass(bonds, finish, [&](std::size_t i, std::vector<std::uint32_t>& broken, double* sums) {
      moment_row<B>(rec, i, bonds, rule, broken, sums);
    });
  };
  return vectorize ? run.template operator()<typename VectorBackend<Real>::type>()
                   : run.template operator()<simd::Scalar<Real>>();
}

template <class Real, class Coef>
void force_pass_impl(const PointRecord<Real>* rec, const Coef* coef, const Bonds& bonds, std::span<double> f,
                     bool vectorize, const ResidualSums& residual) {
  // θ (LPS, one value a point) or E (affine, six).
  constexpr std::size_t kState = std::is_same_v<Coef, LpsCoefficients<Real>> ? 1 : 6;
  auto run = [&]<class B>() {
    if (residual.out.empty()) {
      run_pass(bonds, [&](std::size_t i) {
        force_row<B, false>(rec, coef, i, bonds, f.data() + 3 * i, nullptr, nullptr);
      });
    } else {
      run_pass(bonds, [&](std::size_t i) {
        force_row<B, true>(rec, coef, i, bonds, f.data() + 3 * i, residual.state.data() + kState * i,
                           residual.out.data() + i);
      });
    }
  };
  if (vectorize)
    run.template operator()<typename VectorBackend<Real>::type>();
  else
    run.template operator()<simd::Scalar<Real>>();
}

template <class Real>
void force_pass(PointRecord<Real>* rec, const LpsCoefficients<Real>* coef, const Bonds& bonds,
                std::span<double> f, bool vectorize, const ResidualSums& residual) {
  // After pass 1 and the ghosts' update: no thread writes a record another one reads.
  const std::size_t N = bonds.points();
#pragma omp parallel for schedule(static) if (N >= kParallelMinPoints)
  for (std::size_t i = 0; i < N; ++i) {
    rec[i].pad[0] = coef[i].a;
    rec[i].pad[1] = coef[i].b;
  }
  force_pass_impl<Real>(rec, coef, bonds, f, vectorize, residual);
}
template <class Real>
void force_pass(const PointRecord<Real>* rec, const AffineCoefficients<Real>* coef, const Bonds& bonds,
                std::span<double> f, bool vectorize, const ResidualSums& residual) {
  force_pass_impl(rec, coef, bonds, f, vectorize, residual);
}

template <class Real>
void lps_residual_pass(const PointRecord<Real>* rec, const Bonds& bonds, std::span<const double> theta,
                       std::span<double> out, bool vectorize) {
  auto run = [&]<class B>() {
    run_pass(bonds, [&](std::size_t i) { out[i] = lps_residual_row<B>(rec, i, bonds, theta[i]); });
  };
  if (vectorize)
    run.template operator()<typename VectorBackend<Real>::type>();
  else
    run.template operator()<simd::Scalar<Real>>();
}

template <class Real>
void affine_residual_pass(const PointRecord<Real>* rec, const Bonds& bonds, std::span<const double> strain,
                          std::span<double> out, bool vectorize) {
  auto run = [&]<class B>() {
    run_pass(bonds, [&](std::size_t i) { out[i] = affine_residual_row<B>(rec, i, bonds, strain.data() + 6 * i); });
  };
  if (vectorize)
    run.template operator()<typename VectorBackend<Real>::type>();
  else
    run.template operator()<simd::Scalar<Real>>();
}

#define PD_INSTANTIATE(Real)                                                                       \
  template std::uint64_t dilatation_pass<Real>(const PointRecord<Real>*, Bonds&, const BreakRule&,   \
                                               const RowFinish&, bool);                            \
  template std::uint64_t moment_pass<Real>(const PointRecord<Real>*, Bonds&, const BreakRule&,       \
                                           const RowFinish&, bool);                                \
  template void force_pass<Real>(PointRecord<Real>*, const LpsCoefficients<Real>*, const Bonds&,       \
                                 std::span<double>, bool, const ResidualSums&);                    \
  template void force_pass<Real>(const PointRecord<Real>*, const AffineCoefficients<Real>*,          \
                                 const Bonds&, std::span<double>, bool, const ResidualSums&);      \
  template void lps_residual_pass<Real>(const PointRecord<Real>*, const Bonds&,                      \
                                        std::span<const double>, std::span<double>, bool);         \
  template void affine_residual_pass<Real>(const PointRecord<Real>*, const Bonds&,                   \
                                           std::span<const double>, std::span<double>, bool);
PD_INSTANTIATE(float)
PD_INSTANTIATE(double)
#undef PD_INSTANTIATE

}  // namespace pd::detail
