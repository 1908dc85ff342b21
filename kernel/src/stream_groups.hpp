// Caller streams whose rays share one origin (camera rays an embedder made)
// through the BVH as the renderer traces its tiles: each group of
// consecutive rays gets the pyramid of its directions (planes like
// tile_cull.hpp's), the tree is walked once for the group (a tile scene,
// bvh/tile_scene.hpp), and the group's packets run brute force over the few
// spheres it lists. Brute force over every sphere the rays can reach, in
// index order, gives brute force's hits exactly, as for tiles.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "basis.hpp"
#include "bvh/margin.hpp"
#include "bvh/reduce.hpp"
#include "lanes.hpp"
#include "raypack/raypack.hpp"
#include "tile_cull.hpp"

namespace raypack::RAYPACK_ISA {

/// Rays a group holds: enough to amortise one tree walk and the list's
/// per-sphere constants, few enough that the pyramid stays narrow.
inline constexpr std::size_t kStreamGroupRays = 64;

/// The pyramid from the rays' shared origin around the directions of rays
/// [begin, end): four planes through the origin, inward normals, each ray's
/// direction inside all four. Not valid (the group is traced packet by
/// packet) when a direction lies some 75 degrees or more off the axis (the
/// first and the last ray's directions added), when a ray's t range starts
/// before the origin (tnear < 0: the ray reaches behind it), or for values
/// out of range. The slopes across the axis are bounded in float, a packet
/// at a time, and widened by 2^-18 of their size, past their rounding; the
/// float directions the methods trace stray from the caller's by a few
/// 2^-24, and the slack (tile_planes') covers that and the normals'
/// rounding.
template <class Method, class Lane>
inline TilePlanes group_planes(const RayStream& rays, std::size_t begin, std::size_t end) {
  constexpr std::size_t W = kWidth<Lane>;
  TilePlanes p;
  p.valid = false;
  p.slack = float(2.0 * double(BvhMargin<Method>::kRelative) + 0x1p-18);
  // The axis and an orthonormal pair u, v across it, in double.
  double a[3];
  {
    const std::size_t last = end - 1;
    const double d0[3] = {rays.dir_x[begin], rays.dir_y[begin], rays.dir_z[begin]};
    const double d1[3] = {rays.dir_x[last], rays.dir_y[last], rays.dir_z[last]};
    const double l0 = std::sqrt(d0[0] * d0[0] + d0[1] * d0[1] + d0[2] * d0[2]);
    const double l1 = std::sqrt(d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2]);
    for (int k = 0; k < 3; ++k) a[k] = d0[k] / l0 + d1[k] / l1;
    const double len = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (!(len > 0.5 && len < std::numeric_limits<double>::infinity())) return p;
    for (double& x : a) x /= len;
  }
  double u[3], v[3];
  detail::basis_across(a, u, v);
  // Each direction's slopes s = w·d / a·d across the axis, bounded a packet
  // at a time (the tail packet's spare lanes take the axis: slope 0).
  const Vec3<Lane> fa = {Lane(float(a[0])), Lane(float(a[1])), Lane(float(a[2]))};
  const Vec3<Lane> fu = {Lane(float(u[0])), Lane(float(u[1])), Lane(float(u[2]))};
  const Vec3<Lane> fv = {Lane(float(v[0])), Lane(float(v[1])), Lane(float(v[2]))};
  const Lane inf(std::numeric_limits<float>::infinity());
  Lane lo0 = inf, lo1 = inf, hi0 = negate(inf), hi1 = negate(inf);
  MaskOf<Lane> ok = fa.x == fa.x;
  for (std::size_t i = begin; i < end; i += W) {
    const std::size_t n = std::min(W, end - i);
    Vec3<Lane> d;
    Lane tnear;
    if (n == W) {
      d = {load<Lane>(rays.dir_x + i), load<Lane>(rays.dir_y + i), load<Lane>(rays.dir_z + i)};
      tnear = load<Lane>(rays.tnear + i);
    } else {
      d = {load_partial<Lane>(rays.dir_x + i, n, float(a[0])), load_partial<Lane>(rays.dir_y + i, n, float(a[1])),
           load_partial<Lane>(rays.dir_z + i, n, float(a[2]))};
      tnear = load_partial<Lane>(rays.tnear + i, n, 0.f);
    }
    const Lane along = dot(fa, d);
    // cos < 1/4 off the axis, or values out of range: no pyramid.
    ok = ok && (tnear >= Lane(0.f)) && (along > Lane(0.f)) && (Lane(16.f) * along * along > dot(d, d));
    const Lane s0 = dot(fu, d) / along, s1 = dot(fv, d) / along;
    lo0 = select(s0 < lo0, s0, lo0), hi0 = select(s0 > hi0, s0, hi0);
    lo1 = select(s1 < lo1, s1, lo1), hi1 = select(s1 > hi1, s1, hi1);
  }
  if (!all(ok)) return p;
  double lo[2] = {reduce_min(lo0), reduce_min(lo1)}, hi[2] = {reduce_max(hi0), reduce_max(hi1)};
  for (int j = 0; j < 2; ++j) {
    if (!(lo[j] <= hi[j] && std::fabs(lo[j]) < 4.0 && std::fabs(hi[j]) < 4.0)) return p;
    lo[j] -= 0x1p-18 * (1.0 + std::fabs(lo[j]));
    hi[j] += 0x1p-18 * (1.0 + std::fabs(hi[j]));
  }
  // Inward normals: a slope within [lo, hi] is w·d - lo·(a·d) >= 0 and
  // hi·(a·d) - w·d >= 0.
  const double* across[2] = {u, v};
  for (int j = 0; j < 2; ++j) {
    const double* w = across[j];
    const double n[2][3] = {{w[0] - lo[j] * a[0], w[1] - lo[j] * a[1], w[2] - lo[j] * a[2]},
                            {hi[j] * a[0] - w[0], hi[j] * a[1] - w[1], hi[j] * a[2] - w[2]}};
    for (int side = 0; side < 2; ++side) {
      const double nl = std::sqrt(n[side][0] * n[side][0] + n[side][1] * n[side][1] + n[side][2] * n[side][2]);
      const int at = 2 * j + side;
      p.nx[at] = float(n[side][0] / nl), p.ny[at] = float(n[side][1] / nl), p.nz[at] = float(n[side][2] / nl);
      if (!(std::isfinite(p.nx[at]) && std::isfinite(p.ny[at]) && std::isfinite(p.nz[at]))) return p;
    }
  }
  p.valid = true;
  return p;
}

}  // namespace raypack::RAYPACK_ISA
