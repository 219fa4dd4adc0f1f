#pragma once
/// @file simd.hpp (private)
/// The few vector operations the bond loops need, behind one interface with a scalar and an
/// AVX-512 implementation, so that lps_kernel.cpp writes each loop once. Masked lanes read
/// nothing (masked loads and gathers) and contribute nothing (select); the same instruction
/// sequence serves every bond, including row tails, which makes bond (i, j) and bond (j, i)
/// bitwise mirror images.
#include <cmath>
#include <cstddef>
#include <cstdint>

#if defined(__AVX512F__) && defined(__AVX512VL__)
#define PD_SIMD_AVX512 1
// GCC 12 warns about the deliberately undefined pass-through operands inside its own
// AVX-512 headers (_mm512_undefined_*); the warning is about the header, not our code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif

namespace pd::simd {

/// One lane of T; the portable fallback and the reference for the vector backends.
template <class T>
struct Scalar {
  using Real = T;
  using V = T;
  using M = bool;
  using I = std::uint32_t;
  static constexpr int lanes = 1;

  static M tail(std::int64_t remaining) { return remaining > 0; }
  template <unsigned S>
  static I record_index(const std::uint32_t* j, M) { return *j * S; }
  static V load(const float* p, M) { return static_cast<T>(*p); }
  static V gather(const T* base, I idx, M) { return base[idx]; }
  /// The first F fields of the 8-Real records base[8 j .. 8 j + 8) of each live lane:
  /// out[f] lane l = base[8 j_l + f] (PointRecord, AffineCoefficients).
  template <int F>
  static void gather_fields(const T* base, const std::uint32_t* j, M m, V (&out)[F]) {
    for (int f = 0; f < F; ++f) out[f] = m ? base[8 * std::size_t{*j} + f] : T(0);
  }
  static V set1(T v) { return v; }
  static V zero() { return T(0); }
  static V sqrt(V a) { return std::sqrt(a); }
  static V max(V a, V b) { return a > b ? a : b; }
  static V select(M m, V a) { return m ? a : T(0); }
  static M greater(V a, V b) { return a > b; }
  static M and_(M a, M b) { return a && b; }
  static M clear(M, int) { return false; }
  static unsigned bits(M m) { return m ? 1u : 0u; }
  static void store(T* p, V a) { *p = a; }
  static T sum(V a) { return a; }
};

#if defined(PD_SIMD_AVX512)

/// 16 floats.
struct Avx512Float {
  using Real = float;
  using V = __m512;
  using M = __mmask16;
  using I = __m512i;
  static constexpr int lanes = 16;

  static M tail(std::int64_t remaining) {
    return remaining >= 16 ? M(0xffff) : M((1u << remaining) - 1u);
  }
  template <unsigned S>
  static I record_index(const std::uint32_t* j, M m) {
    static_assert(S == 2 || S == 8 || S == 16);
    return _mm512_slli_epi32(_mm512_maskz_loadu_epi32(m, j), S == 16 ? 4 : S == 8 ? 3 : 1);
  }
  static V load(const float* p, M m) { return _mm512_maskz_loadu_ps(m, p); }
  static V gather(const float* base, I idx, M m) {
    return _mm512_mask_i32gather_ps(_mm512_setzero_ps(), m, idx, base, 4);
  }
  /// gather_fields of Scalar for 16 lanes, by 16 aligned 32-byte loads and an 8 × 8
  /// transpose in each 256-bit half instead of F gathers: a gather fetches one float per
  /// lane, and on this loop's records (8 floats, one cache line holds two) the loads and
  /// shuffles take a fraction of the F × 16 element fetches. Masked lanes read record 0 and
  /// are zeroed, so every value is the one the gathers give.
  template <int F>
  static void gather_fields(const float* base, const std::uint32_t* j, M m, V (&out)[F]) {
    static_assert(F >= 1 && F <= 8);
    alignas(64) std::uint32_t jl[16];
    _mm512_store_epi32(jl, _mm512_maskz_loadu_epi32(m, j));
    // z[k]: record of lane k in the low half, of lane k + 8 in the high half.
    __m512 z[8];
    for (int k = 0; k < 8; ++k)
      z[k] = _mm512_insertf32x8(_mm512_castps256_ps512(_mm256_loadu_ps(base + 8 * std::size_t{jl[k]})),
                                _mm256_loadu_ps(base + 8 * std::size_t{jl[k + 8]}), 1);
    // The 8 × 8 transpose of AVX (unpack, shuffle, 128-bit lane exchange), in both halves.
    __m512 t[8], u[8];
    for (int k = 0; k < 4; ++k) {
      t[2 * k] = _mm512_unpacklo_ps(z[2 * k], z[2 * k + 1]);
      t[2 * k + 1] = _mm512_unpackhi_ps(z[2 * k], z[2 * k + 1]);
    }
    for (int h = 0; h < 2; ++h) {
      u[4 * h + 0] = _mm512_shuffle_ps(t[4 * h], t[4 * h + 2], 0x44);
      u[4 * h + 1] = _mm512_shuffle_ps(t[4 * h], t[4 * h + 2], 0xEE);
      u[4 * h + 2] = _mm512_shuffle_ps(t[4 * h + 1], t[4 * h + 3], 0x44);
      u[4 * h + 3] = _mm512_shuffle_ps(t[4 * h + 1], t[4 * h + 3], 0xEE);
    }
    // Field f < 4: 128-bit lanes (a.0, b.0, a.2, b.2) of a = u[f], b = u[f + 4]; f ≥ 4: lanes
    // (a.1, b.1, a.3, b.3) of a = u[f − 4], b = u[f].
    const __m512i lo = _mm512_setr_epi32(0, 1, 2, 3, 16, 17, 18, 19, 8, 9, 10, 11, 24, 25, 26, 27);
    const __m512i hi = _mm512_setr_epi32(4, 5, 6, 7, 20, 21, 22, 23, 12, 13, 14, 15, 28, 29, 30, 31);
    for (int f = 0; f < F; ++f) {
      const __m512 v = f < 4 ? _mm512_permutex2var_ps(u[f], lo, u[f + 4])
                             : _mm512_permutex2var_ps(u[f - 4], hi, u[f]);
      out[f] = _mm512_maskz_mov_ps(m, v);
    }
  }
  static V set1(float v) { return _mm512_set1_ps(v); }
  static V zero() { return _mm512_setzero_ps(); }
  static V sqrt(V a) { return _mm512_sqrt_ps(a); }
  static V max(V a, V b) { return _mm512_max_ps(a, b); }
  static V select(M m, V a) { return _mm512_maskz_mov_ps(m, a); }
  static M greater(V a, V b) { return _mm512_cmp_ps_mask(a, b, _CMP_GT_OQ); }
  static M and_(M a, M b) { return M(a & b); }
  static M clear(M m, int lane) { return M(m & ~(1u << lane)); }
  static unsigned bits(M m) { return m; }
  static void store(float* p, V a) { _mm512_storeu_ps(p, a); }
  static float sum(V a) { return _mm512_reduce_add_ps(a); }
};

/// 8 doubles; the per-bond float arrays are widened on load.
struct Avx512Double {
  using Real = double;
  using V = __m512d;
  using M = __mmask8;
  using I = __m256i;
  static constexpr int lanes = 8;

  static M tail(std::int64_t remaining) {
    return remaining >= 8 ? M(0xff) : M((1u << remaining) - 1u);
  }
  template <unsigned S>
  static I record_index(const std::uint32_t* j, M m) {
    static_assert(S == 2 || S == 8 || S == 16);
    return _mm256_slli_epi32(_mm256_maskz_loadu_epi32(m, j), S == 16 ? 4 : S == 8 ? 3 : 1);
  }
  static V load(const float* p, M m) { return _mm512_cvtps_pd(_mm256_maskz_loadu_ps(m, p)); }
  static V gather(const double* base, I idx, M m) {
    return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), m, idx, base, 8);
  }
  /// gather_fields of Scalar for 8 lanes (F gathers).
  template <int F>
  static void gather_fields(const double* base, const std::uint32_t* j, M m, V (&out)[F]) {
    const I idx = record_index<8>(j, m);
    for (int f = 0; f < F; ++f) out[f] = gather(base + f, idx, m);
  }
  static V set1(double v) { return _mm512_set1_pd(v); }
  static V zero() { return _mm512_setzero_pd(); }
  static V sqrt(V a) { return _mm512_sqrt_pd(a); }
  static V max(V a, V b) { return _mm512_max_pd(a, b); }
  static V select(M m, V a) { return _mm512_maskz_mov_pd(m, a); }
  static M greater(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
  static M and_(M a, M b) { return M(a & b); }
  static M clear(M m, int lane) { return M(m & ~(1u << lane)); }
  static unsigned bits(M m) { return m; }
  static void store(double* p, V a) { _mm512_storeu_pd(p, a); }
  static double sum(V a) { return _mm512_reduce_add_pd(a); }
};

#endif

}  // namespace pd::simd
