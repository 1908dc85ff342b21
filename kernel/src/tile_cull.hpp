// The spheres a tile's camera rays can reach (brute force): every primary ray
// of a tile lies in the pyramid spanned by the rays through its corner pixel
// centres (the un-normalised direction is affine in the pixel position), so a
// sphere wholly outside one of the pyramid's four side planes is hit by none
// of them. The tile's packets then test only the listed spheres, and a tile
// with none (sky) is filled with the background without tracing a ray.
#pragma once

#include <cmath>
#include <cstdint>

#include "bvh/interval.hpp"
#include "bvh/margin.hpp"
#include "render_settings.hpp"
#include "scene.hpp"

namespace raypack::RAYPACK_ISA {

/// Scenes with more spheres than this are not culled per tile (the list
/// lives on the stack; the BVH serves such scenes anyway).
inline constexpr std::size_t kTileCullMax = 1024;

/// The four side planes of a tile's pyramid: unit inward normals through the
/// camera origin, and the slack a sphere's distance outside one may reach
/// (relative to |c - o|_1 + r) before it is culled.
struct TilePlanes {
  float nx[4], ny[4], nz[4];
  float slack;
};

/// The planes of the pixels [x0, x1) x [y0, y1), widened by a quarter pixel
/// on each side (a one-pixel tile keeps four proper planes). The slack
/// covers the float rounding of the rays' directions (the sum
/// corner + right·x + down·y and its normalisation stay within about
/// 2^-20 of the exact direction), of the normals and of the test, with 4x
/// to spare (2^-18 of |c - o|_1 + r), and twice the method's reach past the
/// surface (bvh/margin.hpp).
template <class Method>
inline TilePlanes tile_planes(const detail::CameraFrame& cam, const detail::TileRect& tile) {
  const double xs[2] = {double(tile.x0) + 0.25, double(tile.x1) - 0.25};
  const double ys[2] = {double(tile.y0) + 0.25, double(tile.y1) - 0.25};
  double d[4][3];  // corners in order around the rectangle
  const int corner_x[4] = {0, 1, 1, 0}, corner_y[4] = {0, 0, 1, 1};
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 3; ++k)
      d[c][k] = double(cam.corner[k]) + double(cam.right[k]) * xs[corner_x[c]] + double(cam.down[k]) * ys[corner_y[c]];
  double mid[3];
  for (int k = 0; k < 3; ++k) mid[k] = (d[0][k] + d[1][k] + d[2][k] + d[3][k]) * 0.25;
  TilePlanes p;
  for (int j = 0; j < 4; ++j) {
    const double* a = d[j];
    const double* b = d[(j + 1) % 4];
    double n[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    const double sign = (n[0] * mid[0] + n[1] * mid[1] + n[2] * mid[2]) < 0.0 ? -1.0 : 1.0;
    p.nx[j] = float(sign * n[0] / len), p.ny[j] = float(sign * n[1] / len), p.nz[j] = float(sign * n[2] / len);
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
