// The tiles the renderer hands out: their size and the pixel rectangle.
#pragma once

#include <cstdint>

namespace raypack::detail {

/// The side of the square tiles the renderer hands out, in pixels: a
/// multiple of every packet block (edge tiles are smaller).
inline constexpr uint32_t kTileSize = 16;

/// A rectangle of pixels [x0, x1) x [y0, y1).
struct TileRect {
  uint32_t x0, y0, x1, y1;
};

}  // namespace raypack::detail
