// The per-ISA tile kernel: primary packets for each pixel block of a tile,
// nearest hit, shading (with occlusion rays), written into the framebuffer.
#pragma once

#include "camera_rays.hpp"
#include "intersect.hpp"
#include "shade.hpp"

namespace raypack::RAYPACK_ISA {

template <class Method, class Lane>
inline void render_tile(const detail::SceneView& scene, const detail::CameraFrame& cam,
                        const detail::RenderSettings& settings, const detail::TileRect& tile,
                        float* rgb, uint64_t* shadow_rays) {
  constexpr std::size_t W = kWidth<Lane>;
  using Block = PacketBlock<Lane>;
  const BlockOffsets<Lane> offsets;
  double shadow_count = 0.0;
  alignas(64) float r[W], g[W], b[W];
  for (uint32_t y = tile.y0; y < tile.y1; y += Block::kRows) {
    for (uint32_t x = tile.x0; x < tile.x1; x += Block::kCols) {
      const RayPacket<Lane> ray = primary_rays(cam, offsets, x, y, tile.x1, tile.y1);
      HitPacket<Lane> hit = no_hit(ray);
      intersect_nearest_shared_origin<Method>(scene, cam.spheres, ray, hit);
      Lane packet_shadow_rays(0.f);
      const Vec3<Lane> color = shade<Method>(scene, settings, ray, hit, packet_shadow_rays);
      shadow_count += reduce_add(packet_shadow_rays);
      store(color.x, r), store(color.y, g), store(color.z, b);
      for (std::size_t k = 0; k < W; ++k) {
        const uint32_t px = x + uint32_t(k % Block::kCols), py = y + uint32_t(k / Block::kCols);
        if (px >= tile.x1 || py >= tile.y1) continue;
        float* out = rgb + (std::size_t(py) * cam.width + px) * 3;
        out[0] = r[k], out[1] = g[k], out[2] = b[k];
      }
    }
  }
  *shadow_rays += uint64_t(shadow_count);
}

}  // namespace raypack::RAYPACK_ISA
