// A SIMD packet's colours into the interleaved RGB framebuffer: each block
// row's 4 pixels (12 floats, r g b r g b ...) are put together in a register
// by permutes and written with one or two stores, instead of going through
// three stack arrays and 12 scalar loads and stores a row. The same floats
// reach the same addresses (permutes move bits, NaNs included), so images
// are bit-identical to the scalar copy (render_tile.hpp's store_block, which
// edge blocks still take).
#pragma once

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
      // then b at 3c + 2.
      const __m512i rg = _mm512_setr_epi32(l, 16 + l, 0, l + 1, 17 + l, 0, l + 2, 18 + l, 0, l + 3, 19 + l, 0, 0, 0, 0, 0);
      const __m512i bi = _mm512_setr_epi32(0, 0, l, 0, 0, l + 1, 0, 0, l + 2, 0, 0, l + 3, 0, 0, 0, 0);
      __m512 out = _mm512_permutex2var_ps(r, rg, g);
      out = _mm512_mask_permutexvar_ps(out, __mmask16(0x0924), bi, b);
      _mm512_mask_storeu_ps(rgb + (std::size_t(y + row) * cam.width + x) * 3, __mmask16(0x0fff), out);
    }
    return true;
  } else if constexpr (kWidth<Lane> == 8) {
    const __m256 r = color.x, g = color.y, b = color.z;
    for (uint32_t row = 0; row < Block::kRows; ++row) {
      const int l = int(row) * 4;
      // Floats 0..7 of the row: r0 g0 b0 r1 g1 b1 r2 g2; floats 8..11: b2 r3 g3 b3.
      const __m256 lo_r = _mm256_permutevar8x32_ps(r, _mm256_setr_epi32(l, 0, 0, l + 1, 0, 0, l + 2, 0));
      const __m256 lo_g = _mm256_permutevar8x32_ps(g, _mm256_setr_epi32(0, l, 0, 0, l + 1, 0, 0, l + 2));
      const __m256 lo_b = _mm256_permutevar8x32_ps(b, _mm256_setr_epi32(0, 0, l, 0, 0, l + 1, 0, 0));
      const __m256 lo = _mm256_blend_ps(_mm256_blend_ps(lo_r, lo_g, 0x92), lo_b, 0x24);
      const __m256 hi_r = _mm256_permutevar8x32_ps(r, _mm256_setr_epi32(0, l + 3, 0, 0, 0, 0, 0, 0));
      const __m256 hi_g = _mm256_permutevar8x32_ps(g, _mm256_setr_epi32(0, 0, l + 3, 0, 0, 0, 0, 0));
      const __m256 hi_b = _mm256_permutevar8x32_ps(b, _mm256_setr_epi32(l + 2, 0, 0, l + 3, 0, 0, 0, 0));
      const __m256 hi = _mm256_blend_ps(_mm256_blend_ps(hi_b, hi_r, 0x02), hi_g, 0x04);
      float* out = rgb + (std::size_t(y + row) * cam.width + x) * 3;
      _mm256_storeu_ps(out, lo);
      _mm_storeu_ps(out + 8, _mm256_castps256_ps128(hi));
    }
    return true;
  } else {
    return false;
  }
}

}  // namespace raypack::RAYPACK_ISA
