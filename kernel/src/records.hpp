// Records of 16 floats (one 64-byte cache line each) to and from SIMD lanes
// by transposes: a packet reads its lanes' records with one load each,
// where a gather per field would touch one cache line per field and lane.
// The walk of incoherent stream rays keeps its rays so (bvh/stream_walk.hpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "lanes.hpp"

namespace raypack::RAYPACK_ISA {

/// Floats in a record.
inline constexpr std::size_t kRecordFloats = 16;
using Record = float[kRecordFloats];

/// v[k][f] becomes v[f][k], 8 x 8 floats.
RAYPACK_HOT_INLINE void transpose8x8(__m256 (&v)[8]) {
  __m256 a[8], b[8];
  for (int i = 0; i < 4; ++i) {
    a[2 * i] = _mm256_unpacklo_ps(v[2 * i], v[2 * i + 1]);
    a[2 * i + 1] = _mm256_unpackhi_ps(v[2 * i], v[2 * i + 1]);
  }
  for (int i = 0; i < 2; ++i) {
    b[4 * i + 0] = _mm256_shuffle_ps(a[4 * i], a[4 * i + 2], 0x44);
    b[4 * i + 1] = _mm256_shuffle_ps(a[4 * i], a[4 * i + 2], 0xee);
    b[4 * i + 2] = _mm256_shuffle_ps(a[4 * i + 1], a[4 * i + 3], 0x44);
    b[4 * i + 3] = _mm256_shuffle_ps(a[4 * i + 1], a[4 * i + 3], 0xee);
  }
  for (int f = 0; f < 4; ++f) {
    v[f] = _mm256_permute2f128_ps(b[f], b[4 + f], 0x20);
    v[4 + f] = _mm256_permute2f128_ps(b[f], b[4 + f], 0x31);
  }
}

/// v[k][f] becomes v[f][k], 16 x 16 floats (AVX-512 units only).
template <class V>
RAYPACK_HOT_INLINE void transpose16x16(V (&v)[16]) {
  V a[16], b[16];
  for (int i = 0; i < 8; ++i) {
    a[2 * i] = _mm512_unpacklo_ps(v[2 * i], v[2 * i + 1]);
    a[2 * i + 1] = _mm512_unpackhi_ps(v[2 * i], v[2 * i + 1]);
  }
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j) {
      const __m512d x = _mm512_castps_pd(a[4 * i + j]), y = _mm512_castps_pd(a[4 * i + 2 + j]);
      b[4 * i + 2 * j] = _mm512_castpd_ps(_mm512_unpacklo_pd(x, y));
      b[4 * i + 2 * j + 1] = _mm512_castpd_ps(_mm512_unpackhi_pd(x, y));
    }
  // b[4i + m] holds field m (mod 4) of records 4i .. 4i + 3, one 128-bit
  // block per 4-field group; two block shuffles gather the groups.
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 4; ++j) {
      a[8 * i + 2 * j] = _mm512_shuffle_f32x4(b[8 * i + j], b[8 * i + 4 + j], 0x88);
      a[8 * i + 2 * j + 1] = _mm512_shuffle_f32x4(b[8 * i + j], b[8 * i + 4 + j], 0xdd);
    }
  // a[2j + s] holds fields 4s + j and 8 + 4s + j of records 0 .. 7, a[8 + 2j + s] of 8 .. 15.
  for (int j = 0; j < 8; ++j) {
    v[4 * (j & 1) + (j >> 1)] = _mm512_shuffle_f32x4(a[j], a[8 + j], 0x88);
    v[8 + 4 * (j & 1) + (j >> 1)] = _mm512_shuffle_f32x4(a[j], a[8 + j], 0xdd);
  }
}

/// Lane k of field[f] takes records[index[k]][f], for the first kFields
/// fields (records 64-byte aligned).
template <std::size_t kFields, class Lane>
RAYPACK_HOT_INLINE void load_records(const Record* records, const int32_t* index, Lane (&field)[kFields]) {
  static_assert(kFields <= kRecordFloats, "a record holds 16 fields");
  if constexpr (kWidth<Lane> == 16) {
    __m512 v[16];
    for (int k = 0; k < 16; ++k) v[k] = _mm512_load_ps(records[index[k]]);
    transpose16x16(v);
    for (std::size_t f = 0; f < kFields; ++f) field[f] = v[f];
  } else {
    static_assert(kWidth<Lane> == 8, "a width without a record transpose");
    for (std::size_t half = 0; half * 8 < kFields; ++half) {
      __m256 v[8];
      for (int k = 0; k < 8; ++k) v[k] = _mm256_load_ps(records[index[k]] + 8 * half);
      transpose8x8(v);
      for (std::size_t f = 8 * half; f < kFields && f < 8 * half + 8; ++f) field[f] = v[f - 8 * half];
    }
  }
}

/// Record k (of kWidth<Lane> consecutive ones from `records`) takes lane k
/// of every field.
template <class Lane>
RAYPACK_HOT_INLINE void store_records(const Lane (&field)[kRecordFloats], Record* records) {
  if constexpr (kWidth<Lane> == 16) {
    __m512 v[16];
    for (int f = 0; f < 16; ++f) v[f] = field[f];
    transpose16x16(v);
    for (int k = 0; k < 16; ++k) _mm512_store_ps(records[k], v[k]);
  } else {
    static_assert(kWidth<Lane> == 8, "a width without a record transpose");
    for (int half = 0; half < 2; ++half) {
      __m256 v[8];
      for (int f = 0; f < 8; ++f) v[f] = field[8 * half + f];
      transpose8x8(v);
      for (int k = 0; k < 8; ++k) _mm256_store_ps(records[k] + 8 * half, v[k]);
    }
  }
}

/// Lane k takes records[first + k][f].
template <class Lane>
inline Lane record_field(const Record* records, std::size_t first, std::size_t f) {
  alignas(64) float v[kWidth<Lane>];
  for (std::size_t k = 0; k < kWidth<Lane>; ++k) v[k] = records[first + k][f];
  return load<Lane>(v);
}

}  // namespace raypack::RAYPACK_ISA
