// Primary ray packets from the pinhole camera: a packet covers a small block
// of pixels (4x4 at 16 lanes, 4x2 at 8, one pixel at 1) for coherence.
#pragma once

#include <limits>

#include "packet.hpp"
#include "camera_frame.hpp"

namespace raypack::RAYPACK_ISA {

template <class Lane>
struct PacketBlock {
  static constexpr uint32_t kCols = kWidth<Lane> >= 4 ? 4 : uint32_t(kWidth<Lane>);
  static constexpr uint32_t kRows = uint32_t(kWidth<Lane>) / kCols;
};

/// Pixel-centre offsets of each lane inside its block.
template <class Lane>
struct BlockOffsets {
  Lane dx, dy;
  BlockOffsets() {
    constexpr std::size_t W = kWidth<Lane>;
    alignas(64) float x[W], y[W];
    for (std::size_t k = 0; k < W; ++k) {
      x[k] = float(k % PacketBlock<Lane>::kCols) + 0.5f;
      y[k] = float(k / PacketBlock<Lane>::kCols) + 0.5f;
    }
    dx = load<Lane>(x);
    dy = load<Lane>(y);
  }
};

/// Rays through the pixels of the block at (x, y); lanes outside [x1, y1) are inactive.
template <class Lane>
inline RayPacket<Lane> primary_rays(const detail::CameraFrame& cam, const BlockOffsets<Lane>& offsets,
                                    uint32_t x, uint32_t y, uint32_t x1, uint32_t y1) {
  using xsimd::sqrt;
  const Lane px = Lane(float(x)) + offsets.dx;
  const Lane py = Lane(float(y)) + offsets.dy;
  const Vec3<Lane> corner = {Lane(cam.corner[0]), Lane(cam.corner[1]), Lane(cam.corner[2])};
  const Vec3<Lane> right = {Lane(cam.right[0]), Lane(cam.right[1]), Lane(cam.right[2])};
  const Vec3<Lane> down = {Lane(cam.down[0]), Lane(cam.down[1]), Lane(cam.down[2])};
  const Vec3<Lane> dir = corner + right * px + down * py;
  // One division and three products (not three divisions): the direction is
  // unit to a few ulps either way, and every path rounds the same.
  const Lane inv_len = Lane(1.f) / sqrt(dot(dir, dir));
  const Lane inf(std::numeric_limits<float>::infinity());
  const MaskOf<Lane> inside = (px < Lane(float(x1))) && (py < Lane(float(y1)));
  return {{Lane(cam.origin[0]), Lane(cam.origin[1]), Lane(cam.origin[2])},
          {dir.x * inv_len, dir.y * inv_len, dir.z * inv_len},
          select(inside, Lane(0.f), inf),
          select(inside, inf, -inf)};
}

}  // namespace raypack::RAYPACK_ISA
