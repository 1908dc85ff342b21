// Horizontal min and max of a float lane (xsimd 8.1 has only hadd).
#pragma once

#include <algorithm>

#include "../lanes.hpp"

namespace raypack::RAYPACK_ISA {

inline float reduce_min(float v) { return v; }
inline float reduce_max(float v) { return v; }

template <class A>
inline float reduce_min(const xsimd::batch<float, A>& v) {
  constexpr std::size_t W = xsimd::batch<float, A>::size;
  alignas(64) float a[W];
  v.store_aligned(a);
  float m = a[0];
  for (std::size_t k = 1; k < W; ++k) m = std::min(m, a[k]);
  return m;
}
template <class A>
inline float reduce_max(const xsimd::batch<float, A>& v) {
  constexpr std::size_t W = xsimd::batch<float, A>::size;
  alignas(64) float a[W];
  v.store_aligned(a);
  float m = a[0];
  for (std::size_t k = 1; k < W; ++k) m = std::max(m, a[k]);
  return m;
}

}  // namespace raypack::RAYPACK_ISA
