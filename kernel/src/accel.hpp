// The one place the kernels choose brute force, the BVH or a shadow grid: the
// scene view carries the BVH (and the lights' shadow grids) when the scene's
// acceleration choice is the BVH; shadow packets along a light take its grid.
#pragma once

#include "bvh/traverse.hpp"
#include "intersect.hpp"
#include "shadow/occluded.hpp"
#include "shadow/parallel.hpp"

namespace raypack::RAYPACK_ISA {

/// Nearest hit, same contract as brute_nearest.
template <class Method, class Lane>
inline void scene_nearest(const detail::SceneView& s, const RayPacket<Lane>& r, HitPacket<Lane>& hit) {
  if (s.bvh != nullptr) {
    bvh_nearest<Method>(*s.bvh, r, hit);
  } else {
    brute_nearest<Method>(s, r, hit);
  }
}

/// Nearest hit of camera packets: the brute-force path uses the renderer's
/// shared-origin sphere constants (shared_origin_nearest).
template <class Method, class Lane>
inline void scene_shared_origin_nearest(const detail::SceneView& s, const detail::SharedOriginSpheres& shared,
                                 const RayPacket<Lane>& r, HitPacket<Lane>& hit) {
  if (s.bvh != nullptr) {
    bvh_nearest<Method>(*s.bvh, r, hit);
  } else {
    shared_origin_nearest<Method>(s, shared, r, hit);
  }
}

/// scene_shared_origin_nearest over the spheres list[0, count) (ascending) of a
/// brute-force scene: the spheres a tile's rays can reach (tile_cull.hpp).
template <class Method, class Lane>
inline void listed_shared_origin_nearest(const detail::SceneView& s, const detail::SharedOriginSpheres& shared,
                                 const uint32_t* list, uint32_t count, const RayPacket<Lane>& r, HitPacket<Lane>& hit) {
  shared_origin_nearest<Method>(s, shared, r, hit, [list](std::size_t k) { return std::size_t(list[k]); },
                                          count);
}

/// Any hit, same contract as brute_occluded. `skip` (-1: none) is a sphere
/// every ray of the packet leaves outward from its surface, towards a light on
/// the side its normal faces (N·L > 0): a sphere is convex, so such a ray
/// cannot meet it again, and it is not tested. The occlusion origin's offset
/// (shade.hpp) already makes the exact test say so, which the acne tests
/// check, so skipping it changes no result; it saves one exact test per
/// shadow packet, the one a sphere-filling packet always reached.
template <class Method, class Lane>
inline MaskOf<Lane> scene_occluded(const detail::SceneView& s, const RayPacket<Lane>& r, int32_t skip = -1) {
  if (s.bvh != nullptr) {
    // Rays towards a light go through its shadow grid when it serves them.
    const MaskOf<Lane> live = active(r);
    if (const detail::ShadowGrid* g = shadow_grid_for<Method>(s, r, live))
      return grid_occluded<Method>(*g, s, r, live, skip);
    return bvh_occluded<Method>(*s.bvh, r, skip);
  }
  return brute_occluded<Method>(s, r, skip);
}

/// scene_occluded for a packet whose rays all go along `dir` (the shadow
/// rays towards one distant light): brute force culls the spheres with the
/// packet's beam first (shadow/parallel.hpp).
template <class Method, class Lane>
inline MaskOf<Lane> scene_parallel_occluded(const detail::SceneView& s, const RayPacket<Lane>& r, const float (&dir)[3],
                                         int32_t skip = -1) {
  if (s.bvh != nullptr) return scene_occluded<Method>(s, r, skip);
  return parallel_occluded<Method>(s, r, dir, skip);
}

}  // namespace raypack::RAYPACK_ISA
