// The shims that let `float` (the scalar path) and `xsimd::batch<float, A>`
// share one kernel template: width, masks, select, any/all, loads and stores.
//
// Included only by ISA units; everything lives in the per-ISA namespace
// RAYPACK_ISA so no inline copy compiled with AVX flags can be merged by the
// linker into the scalar path.
#pragma once

#include <immintrin.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <xsimd/xsimd.hpp>

#include "float_bits.hpp"

#ifndef RAYPACK_ISA
#error "lanes.hpp is for ISA units, which define RAYPACK_ISA"
#endif

/// For the per-sphere tests called in the brute-force and leaf loops: g++
/// otherwise keeps them out of line, and the call (arguments through memory,
/// loop invariants reloaded) costs about as much as the test.
#define RAYPACK_HOT_INLINE inline __attribute__((always_inline))

/// For scalar kernels that write one-ray packets into stack arrays and read
/// them back at once (render_tile.hpp's tile_surfaces_one_ray): g++'s SLP
/// vectorizer packs neighbouring float fields into vectors, and its narrow
/// stores then feed wider loads of the same struct, which cannot forward
/// and stall on every packet. The flag changes no rounding.
#if defined(__GNUC__) && !defined(__clang__)
#define RAYPACK_NO_SLP __attribute__((optimize("no-tree-slp-vectorize")))
#else
#define RAYPACK_NO_SLP
#endif

namespace raypack::RAYPACK_ISA {

template <class Lane>
struct LaneTraits;

template <>
struct LaneTraits<float> {
  static constexpr std::size_t kWidth = 1;
  using Mask = bool;
};

template <class A>
struct LaneTraits<xsimd::batch<float, A>> {
  static constexpr std::size_t kWidth = xsimd::batch<float, A>::size;
  using Mask = xsimd::batch_bool<float, A>;
};

template <class Lane>
inline constexpr std::size_t kWidth = LaneTraits<Lane>::kWidth;
template <class Lane>
using MaskOf = typename LaneTraits<Lane>::Mask;

// --- scalar overloads -------------------------------------------------------
inline float select(bool m, float a, float b) { return m ? a : b; }
inline double select(bool m, double a, double b) { return m ? a : b; }
inline bool any(bool m) { return m; }
inline bool all(bool m) { return m; }
inline void store(float v, float* p) { *p = v; }

// --- batch overloads --------------------------------------------------------
// select, any and all for batches are xsimd's own, found by argument-dependent lookup.

template <class Lane>
inline Lane load(const float* p) {
  if constexpr (std::is_same_v<Lane, float>) {
    return *p;
  } else {
    return Lane::load_unaligned(p);
  }
}
template <class A>
inline void store(const xsimd::batch<float, A>& v, float* p) { v.store_unaligned(p); }

/// The first n floats at p (0 < n < the width) and `fill` in the other
/// lanes, by a masked load: nothing past p[n - 1] is read, and no scalar
/// stores feed a wide load (which would stall store forwarding).
template <class Lane>
inline Lane load_partial(const float* p, std::size_t n, float fill) {
  if constexpr (std::is_same_v<Lane, float>) {
    return n != 0 ? *p : fill;
  } else if constexpr (kWidth<Lane> == 16) {
    return _mm512_mask_loadu_ps(_mm512_set1_ps(fill), __mmask16((1u << n) - 1u), p);
  } else {
    static_assert(kWidth<Lane> == 8, "a width without a masked load");
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m256i inside = _mm256_cmpgt_epi32(_mm256_set1_epi32(int(n)), lane);
    return _mm256_blendv_ps(_mm256_set1_ps(fill), _mm256_maskload_ps(p, inside), _mm256_castsi256_ps(inside));
  }
}

/// For each 8-bit mask, the positions of its set bits in order (then zeros):
/// the permutation that compresses 8 lanes on AVX2, which has no compress.
struct CompressTable {
  uint8_t lanes[256][8];
  constexpr CompressTable() : lanes{} {
    for (unsigned m = 0; m < 256; ++m) {
      unsigned n = 0;
      for (unsigned k = 0; k < 8; ++k)
        if ((m >> k) & 1u) lanes[m][n++] = uint8_t(k);
    }
  }
};
inline constexpr CompressTable kCompressTable{};

/// Writes index[k] for the set bits k of `bits` (k < kWidth<Lane>) to out in
/// order, and returns how many; out has room for kWidth<Lane> entries.
template <class Lane>
inline std::size_t compress_indices(uint32_t bits, const int32_t* index, int32_t* out) {
  if constexpr (kWidth<Lane> == 16) {
    _mm512_storeu_si512(out, _mm512_maskz_compress_epi32(__mmask16(bits), _mm512_loadu_si512(index)));
  } else {
    static_assert(kWidth<Lane> == 8, "a width without a compress");
    const __m256i lanes =
        _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(kCompressTable.lanes[bits])));
    const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(index));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), _mm256_permutevar8x32_epi32(v, lanes));
  }
  return std::size_t(__builtin_popcount(bits));
}

// --- sphere ids carried as int32 bit patterns in float lanes ------------------
// Selecting on bit patterns is exact, and it keeps one mask type for t and id.
inline float id_bits(int32_t id) {
  float f;
  std::memcpy(&f, &id, sizeof f);
  return f;
}
inline int32_t bits_id(float f) {
  int32_t id;
  std::memcpy(&id, &f, sizeof id);
  return id;
}

/// -v with the sign bit flipped in every lane, zeros included. xsimd 8.1's
/// AVX-512 unary minus computes 0 - v, which leaves +0 at +0 (AVX2 and scalar
/// give -0), so a kernel value that can be zero is negated with this to stay
/// bit-identical across paths.
inline float negate(float v) { return -v; }
inline double negate(double v) { return -v; }
template <class T, class A>
inline xsimd::batch<T, A> negate(const xsimd::batch<T, A>& v) {
  return xsimd::bitwise_xor(v, xsimd::batch<T, A>(T(-0.0)));
}

/// The next float above v in every lane (std::nextafter(v, +inf)): +inf and
/// NaN stay, -0 and +0 give the smallest denormal. xsimd 8.1's batch
/// nextafter steps the bit pattern up whatever the sign, so it moves negative
/// numbers down and turns -inf into NaN; the kernels use this instead.
inline float next_up(float v) { return detail::float_next_up(v); }
template <class A>
inline xsimd::batch<float, A> next_up(const xsimd::batch<float, A>& v) {
  using F = xsimd::batch<float, A>;
  using I = xsimd::batch<int32_t, A>;
  const I bits = xsimd::bitwise_cast<I>(v);
  const F stepped = select(v > F(0.f), xsimd::bitwise_cast<F>(bits + I(1)), xsimd::bitwise_cast<F>(bits - I(1)));
  const F up = select(v == F(0.f), F(std::numeric_limits<float>::denorm_min()), stepped);
  return select(v < F(std::numeric_limits<float>::infinity()), up, v);  // +inf and NaN unchanged
}

/// A mask with every lane false. Made by a compare: xsimd 8.1 builds
/// batch_bool(false) for AVX-512 from 16 bools in an out-of-line call, which
/// cost a call per rejected sphere in the hot loops.
template <class Lane>
inline MaskOf<Lane> no_lanes() {
  if constexpr (std::is_same_v<Lane, float>) {
    return false;
  } else {
    return Lane(0.f) != Lane(0.f);
  }
}

/// The lanes where m is false. Use this, not !m: xsimd 8.1's operator! is
/// m == batch_bool(false), which on AVX-512 costs that out-of-line call too.
inline bool lanes_not(bool m) { return !m; }
/// (Nor m ^ all-true: xsimd 8.1's AVX-512 mask xor is an or.)
template <class A>
inline xsimd::batch_bool<float, A> lanes_not(const xsimd::batch_bool<float, A>& m) {
  using M = xsimd::batch_bool<float, A>;
  if constexpr (xsimd::batch<float, A>::size == 16) {
    using Bits = typename M::register_type;  // __mmask16
    return M(Bits(~static_cast<Bits>(m)));
  } else {
    using Lane = xsimd::batch<float, A>;
    return m ^ (Lane(0.f) == Lane(0.f));
  }
}

/// acc, with min(acc, v) (max_where: max) in the lanes of m. A lane whose v
/// is NaN keeps acc: min and max pass over NaNs, as x86's minps and maxps
/// do for a NaN first operand. One masked instruction on AVX-512; on AVX2
/// the lanes outside m become NaN (all bits set) and minps passes over them.
inline float min_where(float acc, bool m, float v) { return m ? (v < acc ? v : acc) : acc; }  // minss
inline float max_where(float acc, bool m, float v) { return m ? (v > acc ? v : acc) : acc; }  // maxss
template <class A>
inline xsimd::batch<float, A> min_where(const xsimd::batch<float, A>& acc, const xsimd::batch_bool<float, A>& m,
                                        const xsimd::batch<float, A>& v) {
  if constexpr (xsimd::batch<float, A>::size == 16) {
    return _mm512_mask_min_ps(acc, m, v, acc);
  } else {
    static_assert(xsimd::batch<float, A>::size == 8, "a width without min_where");
    return _mm256_min_ps(_mm256_or_ps(v, lanes_not(m)), acc);
  }
}
template <class A>
inline xsimd::batch<float, A> max_where(const xsimd::batch<float, A>& acc, const xsimd::batch_bool<float, A>& m,
                                        const xsimd::batch<float, A>& v) {
  if constexpr (xsimd::batch<float, A>::size == 16) {
    return _mm512_mask_max_ps(acc, m, v, acc);
  } else {
    static_assert(xsimd::batch<float, A>::size == 8, "a width without max_where");
    return _mm256_max_ps(_mm256_or_ps(v, lanes_not(m)), acc);
  }
}

template <class Lane>
struct Vec3 {
  Lane x, y, z;
};
template <class Lane>
inline Vec3<Lane> operator+(const Vec3<Lane>& a, const Vec3<Lane>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class Lane>
inline Vec3<Lane> operator-(const Vec3<Lane>& a, const Vec3<Lane>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class Lane>
inline Vec3<Lane> operator*(const Vec3<Lane>& a, const Lane& s) { return {a.x * s, a.y * s, a.z * s}; }
template <class Lane>
inline Lane dot(const Vec3<Lane>& a, const Vec3<Lane>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class Lane>
inline Vec3<Lane> select(const MaskOf<Lane>& m, const Vec3<Lane>& a, const Vec3<Lane>& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

}  // namespace raypack::RAYPACK_ISA

namespace raypack::RAYPACK_ISA {

/// Constants of the conservative sphere filters (stable.hpp, intersect.hpp):
/// relative slack 2^-18, absolute floor 2^-100, and the |f|² beyond which no
/// filter rejects (2^100, far from float overflow of any product it forms).
inline constexpr float kFilterSlack = 1.f / 262144.f;
inline constexpr float kFilterFloor = 7.888609052210118e-31f;
inline constexpr float kFilterRange = 1.2676506002282294e30f;

/// a * b + c, fused where the ISA has FMA. Results then differ between paths
/// in the last bit, so this is only for conservative filters whose margin
/// covers that (never for a value a kernel returns).
inline float filter_fma(float a, float b, float c) { return a * b + c; }
template <class A>
inline xsimd::batch<float, A> filter_fma(const xsimd::batch<float, A>& a, const xsimd::batch<float, A>& b,
                                         const xsimd::batch<float, A>& c) {
  return xsimd::fma(a, b, c);
}
template <class Lane>
inline Lane filter_dot(const Vec3<Lane>& a, const Vec3<Lane>& b) {
  return filter_fma(a.x, b.x, filter_fma(a.y, b.y, a.z * b.z));
}

/// Sum of all lanes.
inline float reduce_add(float v) { return v; }
template <class A>
inline float reduce_add(const xsimd::batch<float, A>& v) { return xsimd::hadd(v); }

/// The double-precision companion of a float lane type: `double` for the
/// scalar path, two halves of `batch<double, A>` for a batch.
template <class Lane>
struct DoubleLanes {
  using Type = double;
  static constexpr std::size_t kParts = 1;
};
template <class A>
struct DoubleLanes<xsimd::batch<float, A>> {
  using Type = xsimd::batch<double, A>;
  static constexpr std::size_t kParts = 2;
};

template <class Lane>
using DoubleOf = typename DoubleLanes<Lane>::Type;

/// Part `part` of a lane's floats in double (exact): lanes [part·W/2,
/// (part + 1)·W/2) of a batch, the value itself on the scalar path. In
/// registers: a round trip through memory cost a store-forwarding stall per
/// conversion back (two half-width stores read as one full-width load).
inline double double_part(float v, std::size_t) { return double(v); }
template <class A>
inline xsimd::batch<double, A> double_part(const xsimd::batch<float, A>& v, std::size_t part) {
  using D = xsimd::batch<double, A>;
  if constexpr (xsimd::batch<float, A>::size == 16) {
    const __m512 r = v;
    const __m256 half = part == 0 ? _mm512_castps512_ps256(r)
                                  : _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(r), 1));
    return D(_mm512_cvtps_pd(half));
  } else {
    static_assert(xsimd::batch<float, A>::size == 8, "AVX2 or AVX-512 batches");
    const __m256 r = v;
    return D(_mm256_cvtps_pd(part == 0 ? _mm256_castps256_ps128(r) : _mm256_extractf128_ps(r, 1)));
  }
}

/// The float lanes rounded (once, to nearest) from their parts in double.
inline float from_double_parts(double lo) { return float(lo); }
template <class A>
inline xsimd::batch<float, A> from_double_parts(const xsimd::batch<double, A>& lo, const xsimd::batch<double, A>& hi) {
  using F = xsimd::batch<float, A>;
  if constexpr (F::size == 16) {
    const __m512d base = _mm512_castps_pd(_mm512_castps256_ps512(_mm512_cvtpd_ps(lo)));
    return F(_mm512_castpd_ps(_mm512_insertf64x4(base, _mm256_castps_pd(_mm512_cvtpd_ps(hi)), 1)));
  } else {
    return F(_mm256_insertf128_ps(_mm256_castps128_ps256(_mm256_cvtpd_ps(lo)), _mm256_cvtpd_ps(hi), 1));
  }
}

/// from_double_parts over the parts in an array (one on the scalar path, two for a batch).
template <class Lane>
inline Lane from_double_parts(const DoubleOf<Lane> (&parts)[DoubleLanes<Lane>::kParts]) {
  if constexpr (DoubleLanes<Lane>::kParts == 1) {
    return from_double_parts(parts[0]);
  } else {
    return from_double_parts(parts[0], parts[1]);
  }
}

/// Bit c set where lane c of the mask is set.
inline uint32_t mask_bits(bool m) { return m ? 1u : 0u; }
template <class A>
inline uint32_t mask_bits(const xsimd::batch_bool<float, A>& m) {
  constexpr std::size_t kLanes = xsimd::batch<float, A>::size;
  static_assert(kLanes == 8 || kLanes == 16, "8 lanes (AVX2) or 16 (AVX-512)");
  if constexpr (kLanes == 8) {
    return uint32_t(_mm256_movemask_ps(m));
  } else {
    return uint32_t(static_cast<uint16_t>(m));  // an AVX-512 mask register (__mmask16) is the bits
  }
}

}  // namespace raypack::RAYPACK_ISA
