// Horizontal min and max of a float lane (xsimd 8.1 has only hadd). The
// intrinsics sit in templates, so the scalar unit never instantiates them.
// NaN lanes are not expected (callers select +-inf into unused lanes).
#pragma once

#include <algorithm>

#include "../lanes.hpp"

namespace raypack::RAYPACK_ISA {

inline float reduce_min(float v) { return v; }
inline float reduce_max(float v) { return v; }

template <class A>
inline float reduce_min(const xsimd::batch<float, A>& v) {
  constexpr std::size_t W = xsimd::batch<float, A>::size;
  if constexpr (W == 16) {
    return _mm512_reduce_min_ps(v);
  } else if constexpr (W == 8) {
    const __m128 h = _mm_min_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
    const __m128 q = _mm_min_ps(h, _mm_movehl_ps(h, h));
    return _mm_cvtss_f32(_mm_min_ss(q, _mm_shuffle_ps(q, q, 1)));
  }
  alignas(64) float a[W];
  v.store_aligned(a);
  float m = a[0];
  for (std::size_t k = 1; k < W; ++k) m = std::min(m, a[k]);
  return m;
}
template <class A>
inline float reduce_max(const xsimd::batch<float, A>& v) {
  constexpr std::size_t W = xsimd::batch<float, A>::size;
  if constexpr (W == 16) {
    return _mm512_reduce_max_ps(v);
  } else if constexpr (W == 8) {
    const __m128 h = _mm_max_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
    const __m128 q = _mm_max_ps(h, _mm_movehl_ps(h, h));
    return _mm_cvtss_f32(_mm_max_ss(q, _mm_shuffle_ps(q, q, 1)));
  }
  alignas(64) float a[W];
  v.store_aligned(a);
  float m = a[0];
  for (std::size_t k = 1; k < W; ++k) m = std::max(m, a[k]);
  return m;
}

}  // namespace raypack::RAYPACK_ISA
