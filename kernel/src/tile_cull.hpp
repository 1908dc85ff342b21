// The spheres a tile's camera rays can reach: every primary ray of a tile
// lies in the pyramid spanned by the rays through its corner pixel centres
// (the un-normalised direction is affine in the pixel position), so a sphere
// wholly outside one of the pyramid's four side planes is hit by none of
// them. Brute force lists the scene's spheres the pyramid keeps (here); the
// BVH walks its tree with the same planes (bvh/tile_scene.hpp). The tile's
// packets then test only those spheres, and a tile with none (sky) is
// filled with the background without tracing a ray.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "beam.hpp"
#include "bvh/margin.hpp"
#include "camera_frame.hpp"
#include "tile_rect.hpp"
#include "scene.hpp"

namespace raypack::RAYPACK_ISA {

/// Brute-force scenes with more spheres than this are not culled per tile
/// (the list lives on the stack).
inline constexpr std::size_t kTileCullMax = 1024;

/// Images wider or taller than this are not culled per tile: the quarter
/// pixel that covers the rays' rounding (tile_planes) shrinks with the pixel.
inline constexpr uint32_t kTileCullMaxPixels = 65536;

/// The four side planes of a tile's pyramid: unit inward normals through the
/// camera origin, and the slack a sphere's distance outside one may reach
/// (relative to |c - o|_1 + r) before it is culled. Not `valid`: no culling.
struct TilePlanes {
  float nx[4], ny[4], nz[4];
  float slack;
  bool valid;
};

/// The planes of the pixels [x0, x1) x [y0, y1), widened by a quarter pixel
/// on each side (a one-pixel tile keeps four proper planes). What covers
/// what:
/// - The rays' float directions (corner + right·x + down·y, normalised)
///   stray from the exact ones by a few 2^-24 of |corner| + |right·x| +
///   |down·y|. With a wide field of view that is below a tenth of the
///   quarter pixel for images up to kTileCullMaxPixels a side (the pixel
///   positions x + 0.5 are exact floats there too); with a narrow one it is
///   a few 2^-24 of the direction, which the slack covers 16 times over.
/// - The slack, 2^-18 of |c - o|_1 + r, also covers the rounding of the
///   normals (each plane is spanned by a corner ray and the camera's right
///   or down vector, which never cancel) and of the test, and twice the
///   method's reach past the surface is added (bvh/margin.hpp).
template <class Method>
inline TilePlanes tile_planes(const detail::CameraFrame& cam, const detail::TileRect& tile) {
  TilePlanes p;
  p.valid = cam.width <= kTileCullMaxPixels && cam.height <= kTileCullMaxPixels;
  const double xs[2] = {double(tile.x0) + 0.25, double(tile.x1) - 0.25};
  const double ys[2] = {double(tile.y0) + 0.25, double(tile.y1) - 0.25};
  auto ray = [&](int cx, int cy, double (&d)[3]) {
    for (int k = 0; k < 3; ++k)
      d[k] = double(cam.corner[k]) + double(cam.right[k]) * xs[cx] + double(cam.down[k]) * ys[cy];
  };
  double top_left[3], top_right[3], bottom_right[3], bottom_left[3];
  ray(0, 0, top_left), ray(1, 0, top_right), ray(1, 1, bottom_right), ray(0, 1, bottom_left);
  double mid[3];
  for (int k = 0; k < 3; ++k) mid[k] = (top_left[k] + top_right[k] + bottom_right[k] + bottom_left[k]) * 0.25;
  const double right[3] = {cam.right[0], cam.right[1], cam.right[2]};
  const double down[3] = {cam.down[0], cam.down[1], cam.down[2]};
  // Top and bottom edges run along `right`, left and right edges along `down`.
  const double* spans[4][2] = {{top_left, right}, {top_right, down}, {bottom_right, right}, {bottom_left, down}};
  for (int j = 0; j < 4; ++j) {
    const double* a = spans[j][0];
    const double* b = spans[j][1];
    const double n[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 0.0 && len < std::numeric_limits<double>::infinity())) p.valid = false;
    const double sign = (n[0] * mid[0] + n[1] * mid[1] + n[2] * mid[2]) < 0.0 ? -1.0 : 1.0;
    p.nx[j] = float(sign * n[0] / len), p.ny[j] = float(sign * n[1] / len), p.nz[j] = float(sign * n[2] / len);
    if (!(std::isfinite(p.nx[j]) && std::isfinite(p.ny[j]) && std::isfinite(p.nz[j]))) p.valid = false;
  }
  p.slack = float(2.0 * double(BvhMargin<Method>::kRelative) + 0x1p-18);
  return p;
}

/// Writes the indices (ascending) of the spheres the tile's rays may reach
/// into `list` (room for sphere_count) and returns how many. `shared` holds
/// f = origin - centre of every sphere (padded rows). A sphere is kept
/// unless, for some plane, n·(c - o) < -(r + slack·(|c - o|_1 + r)).
template <class Lane>
inline uint32_t tile_spheres(const detail::SceneView& s, const detail::SharedOriginSpheres& shared,
                             const TilePlanes& p, uint32_t* list) {
  constexpr std::size_t W = kWidth<Lane>;
  using xsimd::abs;
  uint32_t count = 0;
  for (std::size_t i = 0; i < s.sphere_count; i += W) {
    const Lane fx = load<Lane>(shared.fx + i), fy = load<Lane>(shared.fy + i), fz = load<Lane>(shared.fz + i);
    const Lane r = load<Lane>(s.radius + i);
    // n·f = -n·(c - o); kept where n·f <= r + slack·(|f|_1 + r) for all four.
    const Lane reach = r + Lane(p.slack) * (((abs(fx) + abs(fy)) + abs(fz)) + r);
    MaskOf<Lane> keep = (Lane(p.nx[0]) * fx + Lane(p.ny[0]) * fy + Lane(p.nz[0]) * fz) <= reach;
    for (int j = 1; j < 4; ++j)
      keep = keep && ((Lane(p.nx[j]) * fx + Lane(p.ny[j]) * fy + Lane(p.nz[j]) * fz) <= reach);
    uint32_t bits = mask_bits(keep);
    if (s.sphere_count - i < W) bits &= (1u << (s.sphere_count - i)) - 1u;
    for (; bits != 0; bits &= bits - 1) list[count++] = uint32_t(i) + uint32_t(__builtin_ctz(bits));
  }
  return count;
}

}  // namespace raypack::RAYPACK_ISA
