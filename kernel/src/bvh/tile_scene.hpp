// A tile's spheres through the BVH: the tree is walked once per 16x16 tile
// with the tile's pyramid (tile_cull.hpp), and the spheres it can reach,
// sorted by scene index, become a small brute-force scene with its own
// shared-origin constants. The tile's packets then run the brute-force loop
// over them, which for a few dozen spheres costs less than each packet
// walking the tree; a tile whose list would be longer walks the tree per
// packet as before. Brute force over the spheres the rays can reach, in
// index order, gives brute force's hits exactly.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "../intersect.hpp"
#include "../render_settings.hpp"
#include "../scene.hpp"
#include "../tile_cull.hpp"
#include "bvh.hpp"
#include "interval.hpp"

namespace raypack::RAYPACK_ISA {

/// Longest list a render tile takes (256 rays); beyond it the packets walk
/// the tree one by one, which costs less than brute force over more.
inline constexpr std::size_t kTileSceneMax = 192;

/// A tile scene of at most kCapacity spheres (a render tile's: TileScene).
template <std::size_t kCapacity>
struct TileSceneOf {
  static constexpr std::size_t kMax = kCapacity;
  static constexpr std::size_t kRows = kMax + detail::kSpherePadding;
  alignas(64) float cx[kRows], cy[kRows], cz[kRows], radius[kRows], radius2[kRows];
  alignas(64) float fx[kRows], fy[kRows], fz[kRows], f2[kRows], disc_bound[kRows];
  alignas(64) float id_bits[kRows];  ///< scene index of each row, as int32 bits (the form HitPacket::id has)
  double precise[kMax * detail::SharedOriginSpheres::kDoublesPerSphere];
  std::size_t count = 0;
  detail::SceneView view;  ///< the rows as a brute-force scene (intersection fields only)
  detail::SharedOriginSpheres shared;
};
using TileScene = TileSceneOf<kTileSceneMax>;

/// Fills `out` with the spheres of `bvh` the tile's rays (pyramid `p` from
/// the camera origin) can reach; false when there are more than it holds.
/// The slack of tile_planes is taken relative to each box's L1 reach from
/// the origin, which bounds |c - o|_1 + r for every sphere inside, and to
/// each sphere's own |c - o|_1 + r (as tile_spheres does).
template <class Method, class Lane, std::size_t kCapacity>
inline bool bvh_tile_scene(const detail::Bvh& bvh, const float (&o)[3], const TilePlanes& p,
                           TileSceneOf<kCapacity>& out) {
  using C = ChildLane<Lane>;
  constexpr uint32_t CW = uint32_t(kWidth<C>);
  // Rows picking, per plane and axis, the box corner farthest along the normal.
  uint32_t far_row[4][3];
  for (int j = 0; j < 4; ++j) {
    const float n[3] = {p.nx[j], p.ny[j], p.nz[j]};
    for (int k = 0; k < 3; ++k) far_row[j][k] = uint32_t(2 * k) + (n[k] >= 0.f ? 1u : 0u);
  }
  uint32_t pos[kCapacity];
  std::size_t count = 0;
  uint32_t stack[detail::kBvhMaxDepth * (detail::kBvhWidth - 1) + 1];
  std::size_t top = 0;
  if (bvh.nodes.empty()) return false;
  stack[top++] = 0;
  while (top != 0) {
    const uint32_t ref = stack[--top];
    if (detail::BvhRef::is_leaf(ref)) {
      const uint32_t first = detail::BvhRef::first(ref), n = detail::BvhRef::count(ref);
      for (uint32_t c = 0; c < n; c += CW) {
        const uint32_t at = first + c;
        using xsimd::abs;
        const C fx = C(o[0]) - load<C>(bvh.spheres.cx.data() + at);
        const C fy = C(o[1]) - load<C>(bvh.spheres.cy.data() + at);
        const C fz = C(o[2]) - load<C>(bvh.spheres.cz.data() + at);
        const C r = load<C>(bvh.spheres.radius.data() + at);
        const C keep_within = r + C(p.slack) * (((abs(fx) + abs(fy)) + abs(fz)) + r);
        MaskOf<C> keep = (C(p.nx[0]) * fx + C(p.ny[0]) * fy + C(p.nz[0]) * fz) <= keep_within;
        for (int j = 1; j < 4; ++j)
          keep = keep && ((C(p.nx[j]) * fx + C(p.ny[j]) * fy + C(p.nz[j]) * fz) <= keep_within);
        uint32_t bits = mask_bits(keep);
        if (n - c < CW) bits &= (1u << (n - c)) - 1u;
        for (; bits != 0; bits &= bits - 1) {
          if (count == kCapacity) return false;
          pos[count++] = at + uint32_t(__builtin_ctz(bits));
        }
      }
      continue;
    }
    const detail::BvhNode& node = bvh.nodes[ref];
    const float* rows = node.lo_x;
    for (uint32_t c = 0; c < node.count; c += CW) {
      using xsimd::max;
      // The box's L1 reach from the origin, which bounds |c - o|_1 + r for
      // every sphere inside: the slack scales with it.
      C reach(0.f);
      for (int k = 0; k < 3; ++k) {
        const C lo = load<C>(rows + uint32_t(2 * k) * detail::kBvhWidth + c);
        const C hi = load<C>(rows + uint32_t(2 * k + 1) * detail::kBvhWidth + c);
        reach = reach + max(hi - C(o[k]), C(o[k]) - lo);
      }
      const C slack = C(p.slack) * reach;
      MaskOf<C> keep = C(0.f) == C(0.f);
      for (int j = 0; j < 4; ++j) {
        // n·(corner - o) >= -slack at the corner farthest along n.
        const C dx = load<C>(rows + far_row[j][0] * detail::kBvhWidth + c) - C(o[0]);
        const C dy = load<C>(rows + far_row[j][1] * detail::kBvhWidth + c) - C(o[1]);
        const C dz = load<C>(rows + far_row[j][2] * detail::kBvhWidth + c) - C(o[2]);
        keep = keep && ((C(p.nx[j]) * dx + C(p.ny[j]) * dy + C(p.nz[j]) * dz) >= negate(slack));
      }
      uint32_t bits = mask_bits(keep);
      if (node.count - c < CW) bits &= (1u << (node.count - c)) - 1u;
      for (; bits != 0; bits &= bits - 1) stack[top++] = node.child[c + uint32_t(__builtin_ctz(bits))];
    }
  }
  // The huge spheres, which no node holds, by tile_spheres' own test
  // (tile_cull.hpp): the slack relative to this sphere's reach.
  for (std::size_t at = bvh.tree_count; at < bvh.tree_count + bvh.huge_count; ++at) {
    const float fx = o[0] - bvh.spheres.cx[at], fy = o[1] - bvh.spheres.cy[at], fz = o[2] - bvh.spheres.cz[at];
    const float r = bvh.spheres.radius[at];
    const float within = r + p.slack * (((std::fabs(fx) + std::fabs(fy)) + std::fabs(fz)) + r);
    bool keep = true;
    for (int j = 0; j < 4; ++j) keep = keep && (p.nx[j] * fx + p.ny[j] * fy + p.nz[j] * fz) <= within;
    if (!keep) continue;
    if (count == kCapacity) return false;
    pos[count++] = uint32_t(at);
  }
  // Scene index order (the brute-force tie rule), then the rows.
  std::sort(pos, pos + count, [&](uint32_t a, uint32_t b) { return bvh.spheres.id[a] < bvh.spheres.id[b]; });
  const bool precise = std::is_same_v<Method, PreciseMethod>;
  for (std::size_t i = 0; i < count; ++i) {
    const uint32_t at = pos[i];
    out.cx[i] = bvh.spheres.cx[at], out.cy[i] = bvh.spheres.cy[at], out.cz[i] = bvh.spheres.cz[at];
    out.radius[i] = bvh.spheres.radius[at], out.radius2[i] = bvh.spheres.radius2[at];
    out.id_bits[i] = id_bits(bvh.spheres.id[at]);
    detail::shared_origin_sphere(o, out.cx[i], out.cy[i], out.cz[i], out.radius[i], out.radius2[i], &out.fx[i],
                                 &out.fy[i], &out.fz[i], &out.f2[i], &out.disc_bound[i],
                                 precise ? out.precise + i * detail::SharedOriginSpheres::kDoublesPerSphere : nullptr);
  }
  // Padding rows: no ray hits them (r² = -1), as the scene's own.
  const std::size_t padded = (count + detail::kSpherePadding - 1) / detail::kSpherePadding * detail::kSpherePadding;
  for (std::size_t i = count; i < padded; ++i) {
    out.cx[i] = out.cy[i] = out.cz[i] = 0.f, out.radius[i] = 0.f, out.radius2[i] = -1.f;
    out.fx[i] = out.fy[i] = out.fz[i] = out.f2[i] = out.disc_bound[i] = 0.f, out.id_bits[i] = id_bits(-1);
  }
  out.count = count;
  out.view = {};
  out.view.sphere_count = count, out.view.padded_count = padded;
  out.view.cx = out.cx, out.view.cy = out.cy, out.view.cz = out.cz;
  out.view.radius = out.radius, out.view.radius2 = out.radius2;
  out.shared = {out.fx, out.fy, out.fz, out.f2, out.disc_bound, precise ? out.precise : nullptr};
  return true;
}

/// Nearest hit of a camera packet over a tile scene: brute force over its
/// rows, then each hit lane's row becomes its scene index.
template <class Method, class Lane, std::size_t kCapacity>
inline void tile_scene_nearest(const TileSceneOf<kCapacity>& ts, const RayPacket<Lane>& r, HitPacket<Lane>& hit) {
  shared_origin_nearest<Method>(ts.view, ts.shared, r, hit);
  const MaskOf<Lane> hit_mask = is_hit(hit);
  if (any(hit_mask)) hit.id = select(hit_mask, gather(ts.id_bits, select(hit_mask, hit.id, Lane(id_bits(0)))), hit.id);
}

}  // namespace raypack::RAYPACK_ISA
