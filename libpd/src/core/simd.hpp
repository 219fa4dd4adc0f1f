#pragma once
/// @file simd.hpp (private)
/// The few vector operations the bond loops need, behind one interface with a scalar and an
/// AVX-512 implementation, so that lps_kernel.cpp writes each loop once. Masked lanes read
/// nothing (masked loads and gathers) and contribute nothing (select); the same instruction
/// sequence serves every bond, including row tails, which makes bond (i, j) and bond (j, i)
/// bitwise mirror images.
#include <cmath>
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
