// A SIMD packet's colours into the interleaved RGB framebuffer: each block
// row's 4 pixels (12 floats, r g b r g b ...) are put together in registers
// by permutes and written with two stores, instead of going through three
// stack arrays and 12 scalar loads and stores a row. The same floats
// reach the same addresses (permutes move bits, NaNs included), so images
// are bit-identical to the scalar copy (render_tile.hpp's store_block, which
// edge blocks still take).
#pragma once

#include <cstring>

#include "camera_rays.hpp"
#include "tile_rect.hpp"

namespace raypack::RAYPACK_ISA {

/// AVX-512 (a 4x4 block, row j = lanes 4j..4j+3) and AVX2 (4x2): full blocks
/// by permutes; clipped edge blocks by the plain copy.
template <class A>
inline bool store_block_vector(const Vec3<xsimd::batch<float, A>>& color, const detail::CameraFrame& cam,
                               const detail::TileRect& tile, uint32_t x, uint32_t y, float* rgb) {
  using Lane = xsimd::batch<float, A>;
  using Block = PacketBlock<Lane>;
  if (tile.x1 - x < Block::kCols || tile.y1 - y < Block::kRows) return false;
  if constexpr (kWidth<Lane> == 16) {
    const __m512 r = color.x, g = color.y, b = color.z;
    for (uint32_t row = 0; row < Block::kRows; ++row) {
      const int l = int(row) * 4;
      // r and g of the row's pixels at 3c and 3c + 1 (g is source 16 + lane),
      // then b at 3c + 2; written as 8 and 4 floats (plain stores, which
      // cost less than one masked store).
      const __m512i rg = _mm512_setr_epi32(l, 16 + l, 0, l + 1, 17 + l, 0, l + 2, 18 + l, 0, l + 3, 19 + l, 0, 0, 0, 0, 0);
      const __m512i bi = _mm512_setr_epi32(0, 0, l, 0, 0, l + 1, 0, 0, l + 2, 0, 0, l + 3, 0, 0, 0, 0);
      __m512 out = _mm512_permutex2var_ps(r, rg, g);
      out = _mm512_mask_permutexvar_ps(out, __mmask16(0x0924), bi, b);
      float* at = rgb + (std::size_t(y + row) * cam.width + x) * 3;
      _mm256_storeu_ps(at, _mm512_castps512_ps256(out));
      _mm_storeu_ps(at + 8, _mm512_extractf32x4_ps(out, 2));
    }
    return true;
  } else if constexpr (kWidth<Lane> == 8) {
    // Each 128-bit half is a block row (r0 r1 r2 r3), so both rows go
    // together by in-lane permutes and blends, which are cheaper than
    // cross-lane permutes of single floats: rotated as R = r0 r3 r2 r1,
    // G = g1 g0 g3 g2 and B = b2 b1 b0 b3, the row's three quads
    // r0 g0 b0 r1, g1 b1 r2 g2 and b2 r3 g3 b3 each take one float from one
    // of them in every position. Whole halves then move to their rows.
    static_assert(Block::kCols == 4 && Block::kRows == 2, "AVX2 packets are 4x2 blocks");
    const __m256 r = _mm256_permute_ps(__m256(color.x), _MM_SHUFFLE(1, 2, 3, 0));
    const __m256 g = _mm256_permute_ps(__m256(color.y), _MM_SHUFFLE(2, 3, 0, 1));
    const __m256 b = _mm256_permute_ps(__m256(color.z), _MM_SHUFFLE(3, 0, 1, 2));
    const __m256 q0 = _mm256_blend_ps(_mm256_blend_ps(r, g, 0x22), b, 0x44);
    const __m256 q1 = _mm256_blend_ps(_mm256_blend_ps(g, b, 0x22), r, 0x44);
    const __m256 q2 = _mm256_blend_ps(_mm256_blend_ps(b, r, 0x22), g, 0x44);
    float* row0 = rgb + (std::size_t(y) * cam.width + x) * 3;
    float* row1 = row0 + std::size_t(cam.width) * 3;
    _mm256_storeu_ps(row0, _mm256_permute2f128_ps(q0, q1, 0x20));
    _mm_storeu_ps(row0 + 8, _mm256_castps256_ps128(q2));
    _mm256_storeu_ps(row1, _mm256_permute2f128_ps(q0, q1, 0x31));
    _mm_storeu_ps(row1 + 8, _mm256_extractf128_ps(q2, 1));
    return true;
  } else {
    return false;
  }
}

/// IsaKernels::fill_background: 16 pixels (48 floats, r g b r g b ...) from
/// registers at a time, the rest of a row pixel by pixel.
template <class Lane>
void fill_background(float* rgb, uint32_t width, const detail::TileRect& rect, const float background[3]) {
  constexpr std::size_t kRun = 16 * 3;
  alignas(64) float pattern[kRun];
  for (std::size_t k = 0; k < kRun; ++k) pattern[k] = background[k % 3];
  const uint32_t runs = (rect.x1 - rect.x0) / 16;
  for (uint32_t y = rect.y0; y < rect.y1; ++y) {
    float* out = rgb + (std::size_t(y) * width + rect.x0) * 3;
    if constexpr (kWidth<Lane> > 1) {
      constexpr std::size_t kLanes = kRun / kWidth<Lane>;
      static_assert(kRun % kWidth<Lane> == 0, "16 pixels are whole vectors");
      Lane p[kLanes];
      for (std::size_t j = 0; j < kLanes; ++j) p[j] = Lane::load_aligned(pattern + j * kWidth<Lane>);
      for (uint32_t i = 0; i < runs; ++i, out += kRun)
        for (std::size_t j = 0; j < kLanes; ++j) p[j].store_unaligned(out + j * kWidth<Lane>);
    } else {
      for (uint32_t i = 0; i < runs; ++i, out += kRun) std::memcpy(out, pattern, sizeof(pattern));
    }
    for (uint32_t x = rect.x0 + runs * 16; x < rect.x1; ++x, out += 3)
      out[0] = background[0], out[1] = background[1], out[2] = background[2];
  }
}

}  // namespace raypack::RAYPACK_ISA
