// The nearest-hit and any-hit kernels of caller ray streams: each packet of
// the stream (stream_packet.hpp) goes through the same scene kernels as the
// renderer's rays; `stable` then refines its hits' t (refine.hpp) and
// `precise` rounds its t correctly (methods/precise_rounding.hpp).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "accel.hpp"
#include "bvh/stream_walk.hpp"
#include "bvh/tile_scene.hpp"
#include "methods/precise_rounding.hpp"
#include "refine.hpp"
#include "shared_origin.hpp"
#include "stream_groups.hpp"

namespace raypack::RAYPACK_ISA {

/// Lanes [0, n) of `blocked` as 0/1 flags.
template <class Lane>
inline void store_flags(const MaskOf<Lane>& blocked, uint8_t* out, std::size_t n) {
  alignas(64) float flags[kWidth<Lane>];
  store(select(blocked, Lane(1.f), Lane(0.f)), flags);
  for (std::size_t k = 0; k < n; ++k) out[k] = flags[k] != 0.f;
}

/// Rays [begin, end), packet by packet: find(i, packet, caller, ray, hit)
/// sets the nearest hit of the packet at ray i, traced as `ray`; the rest
/// reports it. Methods with kTracesCallerRay trace the caller packet and
/// report its correctly rounded t; the others trace the unit packet, and
/// those with kRefinesInDouble then refine their hits' t on the caller's ray.
template <class Method, class Lane, class Find>
inline void nearest_packets_with(const detail::SceneView& scene, std::size_t begin, std::size_t end,
                                 const RayStream& rays, const HitStream& hits, Find&& find) {
  constexpr std::size_t W = kWidth<Lane>;
  constexpr bool kCaller = Method::kTracesCallerRay;
  const Lane inf(std::numeric_limits<float>::infinity());
  for (std::size_t i = begin; i < end; i += W) {
    const std::size_t n = std::min(W, end - i);
    const StreamPacket<Lane> packet = load_stream_packet<Lane>(rays, i, n);
    CallerPacket<Lane> caller;
    if constexpr (kCaller) caller = caller_packet(packet);
    const RayPacket<Lane>& ray = kCaller ? caller.ray : packet.unit;
    HitPacket<Lane> hit = no_hit(ray);
    find(i, packet, caller, ray, hit);
    const MaskOf<Lane> hit_mask = is_hit(hit);
    const bool wants_spheres = any(hit_mask) && (kCaller || Method::kRefinesInDouble || hits.ng_x != nullptr);
    // The hit lanes' spheres, read once for the refinement and the normals.
    const HitSpheres<Lane> hit_data = wants_spheres ? hit_spheres(scene, hit, hit_mask) : HitSpheres<Lane>{};
    // t in the caller's units, and in the traced packet's (for the normal).
    Lane t, ray_t = hit.t;
    if constexpr (kCaller) {
      if (wants_spheres) round_nearest_correctly(caller.ray, hit_data.sphere, hit_mask, ray_t);
      t = ray_t * caller.scale;
    } else {
      t = hit.t / packet.length;
      if constexpr (Method::kRefinesInDouble) {
        if (wants_spheres) {
          t = refine_stream_t(packet, hit_data.sphere, hit_mask, hit.t, t);
          ray_t = t * packet.length;
        }
      }
    }
    store_stream(select(hit_mask, clamp_to_range(t, packet), inf), hits.t, i, n);
    alignas(64) float ids[W];
    store(hit.id, ids);
    for (std::size_t k = 0; k < n; ++k) hits.sphere[i + k] = bits_id(ids[k]);
    if (hits.ng_x != nullptr) {
      Vec3<Lane> ng = {Lane(0.f), Lane(0.f), Lane(0.f)};
      if (any(hit_mask)) ng = select(hit_mask, Method::normal(ray, hit_data.sphere, ray_t), ng);
      store_stream(ng.x, hits.ng_x, i, n);
      store_stream(ng.y, hits.ng_y, i, n);
      store_stream(ng.z, hits.ng_z, i, n);
    }
  }
}

/// Rays [begin, end), packet by packet. `tile` is null or the spheres all
/// these rays can reach from their one origin (stream_groups.hpp), `shared`
/// null or the spheres seen from the origin every ray of the stream starts
/// at (brute force then skips spheres as for camera rays).
template <class Method, class Lane>
inline void stream_nearest_packets(const detail::SceneView& scene, const GroupScene* tile,
                                   const detail::SharedOriginSpheres* shared, std::size_t begin, std::size_t end,
                                   const RayStream& rays, const HitStream& hits) {
  nearest_packets_with<Method, Lane>(
      scene, begin, end, rays, hits,
      [&](std::size_t, const StreamPacket<Lane>& packet, const CallerPacket<Lane>& caller,
          const RayPacket<Lane>& ray, HitPacket<Lane>& hit) {
        // The shared-origin filters assume unit directions (intersect.hpp);
        // checked only where one of them would run.
        const bool filtered = (tile != nullptr || shared != nullptr) &&
                              (!Method::kTracesCallerRay || caller_directions_unit(packet, caller));
        if (filtered && tile != nullptr) {
          tile_scene_nearest<Method>(*tile, ray, hit);
        } else if (filtered) {
          scene_shared_origin_nearest<Method>(scene, *shared, ray, hit);
        } else {
          scene_nearest<Method>(scene, ray, hit);
        }
      });
}

/// Whether rays [begin, end) go through the BVH's walk (bvh/stream_walk.hpp):
/// a tree with nodes, at least a walk's shortest list of rays (fewer would
/// go ray by ray anyway), and no more than its scratch holds (one chunk).
inline bool takes_walk(const detail::SceneView& scene, std::size_t begin, std::size_t end) {
  return scene.bvh != nullptr && !scene.bvh->nodes.empty() && end - begin >= kWalkMinRays &&
         end - begin <= kWalkMaxRays;
}

/// Packet i of the stream (n rays) at rows i - begin of the walk: with the
/// nearest hit of the huge spheres, its live rays join the walk's list. A
/// packet with no live ray or with per-box margins, or (`tight_as_packet`)
/// a tight beam, goes through the tree as a packet instead and keeps its hit.
template <class Method, class Lane>
inline void join_walk(const detail::SceneView& scene, const RayStream& rays, std::size_t i, std::size_t n,
                      std::size_t begin, bool tight_as_packet, WalkScratch& s, std::size_t& walking) {
  constexpr bool kCaller = Method::kTracesCallerRay;
  const detail::Bvh& bvh = *scene.bvh;
  const StreamPacket<Lane> packet = load_stream_packet<Lane>(rays, i, n);
  CallerPacket<Lane> caller;
  if constexpr (kCaller) caller = caller_packet(packet);
  const RayPacket<Lane>& ray = kCaller ? caller.ray : packet.unit;
  HitPacket<Lane> hit = no_hit(ray);
  const MaskOf<Lane> live = active(ray) && first_lanes<Lane>(n);
  BoxFrame<Lane> frame;
  bool as_packet = !any(live);
  if (!as_packet && tight_as_packet) {
    as_packet = walks_as_packet<Method>(bvh, ray, &frame);
  } else if (!as_packet) {
    frame = box_frame<Method>(bvh, ray);
    as_packet = frame.local;
  }
  if (as_packet) {
    scene_nearest<Method>(scene, ray, hit);
    keep_packet_hit(s, i - begin, n, hit);
    return;
  }
  if (bvh.huge_count != 0) huge_nearest<Method>(bvh, ray, hit);
  add_walk_rays(s, i - begin, n, ray, frame, hit, live, walking);
}

/// Rays [from, to) of a walk over rays from `begin` take the hits it found.
template <class Method, class Lane>
inline void finish_walked(const detail::SceneView& scene, const WalkScratch& s, std::size_t begin, std::size_t from,
                          std::size_t to, const RayStream& rays, const HitStream& hits) {
  nearest_packets_with<Method, Lane>(scene, from, to, rays, hits,
                                     [&](std::size_t i, const StreamPacket<Lane>&, const CallerPacket<Lane>&,
                                         const RayPacket<Lane>&, HitPacket<Lane>& hit) {
                                       hit = walked_hit<Lane>(s, i - begin, std::min(kWidth<Lane>, to - i));
                                     });
}

/// Rays [begin, end) through the BVH: tight beams packet by packet, the
/// others in one walk of the tree together (bvh/stream_walk.hpp). Out of
/// line, as the walk's loops are large.
template <class Method, class Lane>
__attribute__((noinline)) void stream_nearest_walked(const detail::SceneView& scene, std::size_t begin,
                                                     std::size_t end, const RayStream& rays, const HitStream& hits) {
  constexpr std::size_t W = kWidth<Lane>;
  WalkScratch* s = walk_scratch();
  if (s == nullptr) return stream_nearest_packets<Method, Lane>(scene, nullptr, nullptr, begin, end, rays, hits);
  std::size_t walking = 0;
  for (std::size_t i = begin; i < end; i += W)
    join_walk<Method, Lane>(scene, rays, i, std::min(W, end - i), begin, true, *s, walking);
  StreamWalk<Method, Lane, false>(*scene.bvh, *s).run(walking);
  finish_walked<Method, Lane>(scene, *s, begin, begin, end, rays, hits);
}

/// Rays [begin, end), all from ray `begin`'s origin, through the BVH in
/// groups, each over the spheres its pyramid reaches (stream_groups.hpp):
/// patches of rows where the rays come in image rows, runs of consecutive
/// rays otherwise. The groups whose pyramid is too wide or lists too many
/// go through the tree in one walk together (bvh/stream_walk.hpp), or
/// packet by packet where the range is no walk's. Out of line: its sphere
/// list stays off the stack of the other streams.
template <class Method, class Lane>
__attribute__((noinline)) void stream_nearest_groups(const detail::SceneView& scene, std::size_t begin,
                                                     std::size_t end, const RayStream& rays, const HitStream& hits) {
  constexpr std::size_t W = kWidth<Lane>;
  static_assert(kPatchCols % W == 0, "groups of whole packets");
  const float origin[3] = {rays.org_x[begin], rays.org_y[begin], rays.org_z[begin]};
  const detail::Bvh& bvh = *scene.bvh;
  WalkScratch* s = nullptr;
  if constexpr (W > 1) {
    if (takes_walk(scene, begin, end)) s = walk_scratch();
  }
  const RayRows rows = find_rows<Lane>(rays, begin, end);
  GroupScene tile;
  std::size_t walking = 0, group_index = 0;
  // Which groups joined the walk: there is at most one group per 32 rays
  // (a band of rows kPatchCols + 1 rays long), and two partial ones.
  bool walked[kWalkMaxRays / 32 + 2] = {};
  // After m groups in a row found no list, the next 2^m - 1 join the walk
  // without a try: where lists overflow they overflow over whole regions.
  constexpr std::size_t kMaxBackoff = 4;
  std::size_t misses = 0, skip = 0;
  for_each_group(rows, begin, end, [&](const RayGroup& group) {
    const std::size_t index = group_index++;
    bool listed = false;
    if (skip == 0) {
      const TilePlanes planes = group_planes<Method, Lane>(rays, group);
      listed = planes.valid && bvh_tile_scene<Method, Lane>(bvh, origin, planes, tile);
      misses = listed ? 0 : misses + 1;
      if (s != nullptr && !listed) skip = (std::size_t(1) << std::min<std::size_t>(misses, kMaxBackoff)) - 1;
    } else {
      --skip;
    }
    if (listed || s == nullptr) {
      for (std::size_t r = 0; r < group.count; ++r)
        stream_nearest_packets<Method, Lane>(scene, listed ? &tile : nullptr, nullptr, group.runs[r].begin,
                                             group.runs[r].end, rays, hits);
      return;
    }
    // The group joins the walk, every packet of it: rays from one origin
    // share the walk's lists far down the tree.
    if constexpr (W > 1) {
      for (std::size_t r = 0; r < group.count; ++r)
        for (std::size_t i = group.runs[r].begin; i < group.runs[r].end; i += W)
          join_walk<Method, Lane>(scene, rays, i, std::min(W, group.runs[r].end - i), begin, false, *s, walking);
      walked[index] = true;
    }
  });
  if constexpr (W > 1) {
    if (s == nullptr) return;
    StreamWalk<Method, Lane, false>(bvh, *s).run(walking);
    group_index = 0;
    for_each_group(rows, begin, end, [&](const RayGroup& group) {
      if (!walked[group_index++]) return;
      for (std::size_t r = 0; r < group.count; ++r)
        finish_walked<Method, Lane>(scene, *s, begin, group.runs[r].begin, group.runs[r].end, rays, hits);
    });
  }
}

/// Nearest hits of rays [begin, end). `one_origin`: every ray of the stream
/// starts at one origin (through the BVH: stream_nearest_groups). `shared`:
/// as for stream_nearest_packets.
template <class Method, class Lane>
inline void stream_nearest(const detail::SceneView& scene, bool one_origin, const detail::SharedOriginSpheres* shared,
                           std::size_t begin, std::size_t end, const RayStream& rays, const HitStream& hits) {
  if (one_origin && scene.bvh != nullptr && end - begin >= kStreamGroupRays)
    return stream_nearest_groups<Method, Lane>(scene, begin, end, rays, hits);
  if constexpr (kWidth<Lane> > 1) {
    if (takes_walk(scene, begin, end)) return stream_nearest_walked<Method, Lane>(scene, begin, end, rays, hits);
  }
  stream_nearest_packets<Method, Lane>(scene, nullptr, shared, begin, end, rays, hits);
}

/// Occlusion of rays [begin, end), packet by packet.
template <class Method, class Lane>
inline void stream_occluded_packets(const detail::SceneView& scene, std::size_t begin, std::size_t end,
                                    const RayStream& rays, uint8_t* occluded) {
  constexpr std::size_t W = kWidth<Lane>;
  for (std::size_t i = begin; i < end; i += W) {
    const std::size_t n = std::min(W, end - i);
    const StreamPacket<Lane> packet = load_stream_packet<Lane>(rays, i, n);
    MaskOf<Lane> blocked;
    if constexpr (Method::kTracesCallerRay) {
      blocked = scene_occluded<Method>(scene, caller_packet(packet).ray);
    } else {
      blocked = scene_occluded<Method>(scene, packet.unit);
    }
    store_flags<Lane>(blocked, occluded + i, n);
  }
}

/// Occlusion of rays [begin, end) through the BVH: tight beams and rays a
/// shadow grid serves packet by packet, the others in one walk of the tree
/// (bvh/stream_walk.hpp).
template <class Method, class Lane>
__attribute__((noinline)) void stream_occluded_walked(const detail::SceneView& scene, std::size_t begin,
                                                      std::size_t end, const RayStream& rays, uint8_t* occluded) {
  constexpr std::size_t W = kWidth<Lane>;
  WalkScratch* s = walk_scratch();
  if (s == nullptr) return stream_occluded_packets<Method, Lane>(scene, begin, end, rays, occluded);
  const detail::Bvh& bvh = *scene.bvh;
  std::size_t walking = 0;
  for (std::size_t i = begin; i < end; i += W) {
    const std::size_t n = std::min(W, end - i), p = i - begin;
    const StreamPacket<Lane> packet = load_stream_packet<Lane>(rays, i, n);
    RayPacket<Lane> ray = packet.unit;
    if constexpr (Method::kTracesCallerRay) ray = caller_packet(packet).ray;
    const MaskOf<Lane> live = active(ray) && first_lanes<Lane>(n);
    BoxFrame<Lane> frame;
    if (!any(live) || shadow_grid_for<Method>(scene, ray, live) != nullptr ||
        walks_as_packet<Method>(bvh, ray, &frame)) {
      store_flags<Lane>(scene_occluded<Method>(scene, ray), occluded + i, n);
      continue;
    }
    const MaskOf<Lane> blocked = bvh.huge_count != 0 ? huge_occluded<Method>(bvh, ray, -1) : no_lanes<Lane>();
    store_flags<Lane>(blocked, occluded + i, n);
    add_walk_rays(*s, p, n, ray, frame, HitPacket<Lane>{ray.tmax, Lane(0.f)}, live && lanes_not(blocked), walking);
  }
  StreamWalk<Method, Lane, true>(bvh, *s).run(walking);
  for (std::size_t k = 0; k < walking; ++k) {
    const int32_t p = s->walking[k];
    occluded[begin + std::size_t(p)] = s->rays[p][kT] != s->rays[p][kTmax];
  }
}

/// Occlusion of rays [begin, end). `one_origin`: every ray of the stream
/// starts at one origin (camera-like packets, each a tight beam), which the
/// walk would only hand back packet by packet.
template <class Method, class Lane>
inline void stream_occluded(const detail::SceneView& scene, bool one_origin, std::size_t begin, std::size_t end,
                            const RayStream& rays, uint8_t* occluded) {
  if constexpr (kWidth<Lane> > 1) {
    if (!one_origin && takes_walk(scene, begin, end))
      return stream_occluded_walked<Method, Lane>(scene, begin, end, rays, occluded);
  }
  stream_occluded_packets<Method, Lane>(scene, begin, end, rays, occluded);
}

}  // namespace raypack::RAYPACK_ISA
