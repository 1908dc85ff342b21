// Float bit steps and rounding bounds: the next float up and down, and
// pbrt-v4's gamma(n). Plain float code for the baseline units and the ISA
// kernels alike; internal linkage, so every unit keeps its own copy and the
// linker cannot hand an AVX-compiled one to the scalar path.
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>

namespace raypack::detail {

/// std::nextafter(v, +inf) without its libm call: +inf and NaN stay, -0 and
/// +0 give the smallest denormal.
static inline float float_next_up(float v) {
  if (!(v < std::numeric_limits<float>::infinity())) return v;
  if (v == 0.f) return std::numeric_limits<float>::denorm_min();
  uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  bits = v > 0.f ? bits + 1 : bits - 1;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

/// std::nextafter(v, -inf) without its libm call: -inf and NaN stay, -0 and
/// +0 give the negative smallest denormal.
static inline float float_next_down(float v) {
  if (!(v > -std::numeric_limits<float>::infinity())) return v;
  if (v == 0.f) return -std::numeric_limits<float>::denorm_min();
  uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  bits = v > 0.f ? bits - 1 : bits + 1;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

/// gamma(n) = n·eps / (1 - n·eps), eps = 2^-24: pbrt-v4's bound on the
/// relative error of n float roundings, rounded to float.
static constexpr float rounding_gamma(int n) {
  constexpr double eps = 1.0 / 16777216.0;
  return float(n * eps / (1.0 - n * eps));
}

}  // namespace raypack::detail
