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
#include "bvh/tile_scene.hpp"
#include "lanes.hpp"
#include "raypack/raypack.hpp"
#include "tile_cull.hpp"

namespace raypack::RAYPACK_ISA {

/// Rays a group holds: enough to amortise one tree walk and the list's
/// per-sphere constants, few enough that the pyramid stays narrow.
inline constexpr std::size_t kStreamGroupRays = 64;

/// Longest list a group takes; beyond it the group joins the walk. Longer
/// than a render tile's (kTileSceneMax): brute force over a list costs a
/// group's packets less than a walk of the tree at every length up to it.
inline constexpr std::size_t kStreamGroupSpheres = 384;
/// A group's spheres as a small brute-force scene (bvh/tile_scene.hpp).
using GroupScene = TileSceneOf<kStreamGroupSpheres>;

/// Consecutive rays [begin, end) of a group.
struct RayRun {
  std::size_t begin, end;
};

/// A group: up to kMaxRuns runs of rays (rows of a patch, or one run).
struct RayGroup {
  static constexpr std::size_t kMaxRuns = 4;
  RayRun runs[kMaxRuns];
  std::size_t count = 0;
};

/// The pyramid from the rays' shared origin around the directions of the
/// group's rays: four planes through the origin, inward normals, each ray's
/// direction inside all four. Not valid (the group is traced packet by
/// packet) when a direction lies some 75 degrees or more off the axis (the
/// group's first and last ray's directions added), when a ray's t range starts
/// before the origin (tnear < 0: the ray reaches behind it), or for values
/// out of range. The slopes across the axis are bounded in float, a packet
/// at a time, and widened by 2^-18 of their size, past their rounding; the
/// float directions the methods trace stray from the caller's by a few
/// 2^-24, and the slack (tile_planes') covers that and the normals'
/// rounding.
template <class Method, class Lane>
inline TilePlanes group_planes(const RayStream& rays, const RayGroup& group) {
  constexpr std::size_t W = kWidth<Lane>;
  TilePlanes p;
  p.valid = false;
  p.slack = float(2.0 * double(BvhMargin<Method>::kRelative) + 0x1p-18);
  // The axis and an orthonormal pair u, v across it, in double.
  double a[3];
  {
    const std::size_t first = group.runs[0].begin, last = group.runs[group.count - 1].end - 1;
    const double d0[3] = {rays.dir_x[first], rays.dir_y[first], rays.dir_z[first]};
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
  for (std::size_t r = 0; r < group.count; ++r) {
    for (std::size_t i = group.runs[r].begin, end = group.runs[r].end; i < end; i += W) {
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

/// Columns of a patch: a packet of AVX-512 lanes, so a patch's four rows
/// are four runs of whole packets.
inline constexpr std::size_t kPatchCols = kStreamGroupRays / RayGroup::kMaxRuns;

/// Rows of rays in a stream: an embedder's camera rays, row-major, come in
/// rows of `stride` rays, of which the first whole one in a chunk starts at
/// `first`. stride 0: no rows found.
struct RayRows {
  std::size_t stride = 0, first = 0;
};

/// |d[i + 1] - d[i]|², the direction's step from ray i to the next.
inline float direction_step2(const RayStream& rays, std::size_t i) {
  const float x = rays.dir_x[i + 1] - rays.dir_x[i], y = rays.dir_y[i + 1] - rays.dir_y[i];
  const float z = rays.dir_z[i + 1] - rays.dir_z[i];
  return x * x + y * y + z * z;
}

/// The rows of rays [begin, end), from the directions: along a row they
/// step little from ray to ray, and at a row's end they jump back. The
/// first two jumps (steps over 8 times the least of the first ones) give
/// the stride, at least kPatchCols rays, and a row's first ray and the one
/// a stride later must lie about a step apart (square pixels). Looks at
/// the first rays only; what it finds shapes the groups, never an answer.
template <class Lane>
inline RayRows find_rows(const RayStream& rays, std::size_t begin, std::size_t end) {
  constexpr std::size_t W = kWidth<Lane>;
  RayRows rows;
  constexpr std::size_t kLongestRow = 8192;
  const std::size_t n = end - begin;
  if (n < RayGroup::kMaxRuns * kPatchCols) return rows;
  float base = std::numeric_limits<float>::infinity();
  for (std::size_t i = begin; i < begin + 8; ++i) base = std::min(base, direction_step2(rays, i));
  if (!(base > 0.f && base < 1e-2f)) return rows;
  const float jump = 64.f * base;
  std::size_t at[2] = {0, 0};
  std::size_t found = 0;
  const std::size_t last = std::min(end - 1, begin + 2 * kLongestRow);  // steps i -> i + 1 for i < last
  std::size_t i = begin;
  for (; i + W <= last && found < 2; i += W) {
    const Vec3<Lane> d0 = {load<Lane>(rays.dir_x + i), load<Lane>(rays.dir_y + i), load<Lane>(rays.dir_z + i)};
    const Vec3<Lane> d1 = {load<Lane>(rays.dir_x + i + 1), load<Lane>(rays.dir_y + i + 1),
                           load<Lane>(rays.dir_z + i + 1)};
    const Vec3<Lane> step = d1 - d0;
    for (uint32_t bits = mask_bits(lanes_not(dot(step, step) <= Lane(jump))); bits != 0 && found < 2; bits &= bits - 1)
      at[found++] = i + std::size_t(__builtin_ctz(bits));
  }
  for (; i < last && found < 2; ++i)
    if (!(direction_step2(rays, i) <= jump)) at[found++] = i;
  if (found < 2 || at[1] - at[0] < kPatchCols) return rows;
  const std::size_t stride = at[1] - at[0], start = at[0] + 1;
  if (start + stride < end) {
    const std::size_t j = start + stride;
    const float x = rays.dir_x[j] - rays.dir_x[start], y = rays.dir_y[j] - rays.dir_y[start];
    const float z = rays.dir_z[j] - rays.dir_z[start];
    if (!(x * x + y * y + z * z <= jump)) return rows;
  }
  rows.stride = stride;
  rows.first = start - (start - begin) / stride * stride;
  return rows;
}

/// Calls f(group) for the groups of rays [begin, end), in order. With rows,
/// patches of RayGroup::kMaxRuns rows by kPatchCols rays (the last of a row
/// narrower), and runs of kStreamGroupRays before the first whole row and
/// after the last whole patch row; without rows, runs of kStreamGroupRays.
/// A row's 64 rays in one run are a strip a pixel high, whose pyramid
/// reaches several times the spheres of a patch of as many rays.
template <class F>
inline void for_each_group(const RayRows& rows, std::size_t begin, std::size_t end, F&& f) {
  auto runs = [&](std::size_t from, std::size_t to) {
    for (std::size_t g = from; g < to; g += kStreamGroupRays) {
      RayGroup group;
      group.runs[0] = {g, std::min(to, g + kStreamGroupRays)};
      group.count = 1;
      f(group);
    }
  };
  if (rows.stride == 0) return runs(begin, end);
  const std::size_t stride = rows.stride, band = RayGroup::kMaxRuns * stride;
  runs(begin, rows.first);
  std::size_t s = rows.first;
  for (; s + band <= end; s += band)
    for (std::size_t c = 0; c < stride; c += kPatchCols) {
      RayGroup group;
      for (std::size_t r = 0; r < RayGroup::kMaxRuns; ++r)
        group.runs[r] = {s + r * stride + c, s + r * stride + std::min(stride, c + kPatchCols)};
      group.count = RayGroup::kMaxRuns;
      f(group);
    }
  runs(s, end);
}

}  // namespace raypack::RAYPACK_ISA
