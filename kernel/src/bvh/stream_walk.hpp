// Incoherent stream rays through the BVH together, node by node: the rays
// of a stream chunk that do not form a tight beam (bounces, ambient
// occlusion, any scattered stream) walk the tree as one list. At a node,
// every ray of the list is tested against every child box, a SIMD packet of
// rays against one box at a time, and each child then gets the list of the
// rays that enter it, in the order the chunk's mean direction meets the
// children. The node work so runs over full packets of rays with few
// branches, where a ray walking alone (single.hpp) pays a mispredicted
// branch at most of its steps. Lists shorter than kWalkMinRays finish their
// subtree ray by ray.
//
// Every ray gets exactly the nearest hit brute force gives it: a box is
// entered under the test of single.hpp (the same widening, up to and
// including the ray's t at the test), and leaf spheres are tested with the
// method and tie rule of bvh_nearest. A ray whose t went down after its
// box tests may still enter the children it passed; it then meets their
// boxes, or spheres, under its new t.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <new>

#include "../hit_epilog.hpp"
#include "../packet.hpp"
#include "../records.hpp"
#include "../stream/chunks.hpp"
#include "bvh.hpp"
#include "single.hpp"
#include "traverse.hpp"

namespace raypack::RAYPACK_ISA {

/// Rays of one walk: at most a stream chunk.
inline constexpr std::size_t kWalkMaxRays = detail::kStreamChunkRays;
/// Shorter lists finish their subtree ray by ray.
inline constexpr std::size_t kWalkMinRays = 16;
/// Node levels the walk keeps lists for; deeper subtrees go ray by ray.
inline constexpr std::size_t kWalkMaxDepth = 16;

/// The fields of a walk ray's record (records.hpp): first the 11 a box test
/// reads, then the rest a leaf reads. kT and kId hold the nearest hit so far
/// (the id as int32 bits).
enum WalkField : std::size_t { kOx, kOy, kOz, kIx, kIy, kIz, kWx, kWy, kWz, kTmin, kT, kId, kDx, kDy, kDz, kTmax };
/// Fields a box test reads: kOx .. kT.
inline constexpr std::size_t kBoxFields = kT + 1;

/// The walk's scratch, one per thread, allocated once: each ray's record by
/// its place in the chunk (one cache line, which a packet reads with one load
/// a lane), the list of those that walk, and for each node level a ray list
/// and which rays enter which child. About 68 bytes a ray, plus 8 a level
/// (docs/streams.md states the total).
struct WalkScratch {
  static constexpr std::size_t kRows = kWalkMaxRays + 16;  ///< a packet of slack
  alignas(64) Record rays[kRows];
  struct Level {
    alignas(64) int32_t list[kRows];
    /// The lanes of each packet of the list that enter each child: packet
    /// k's for child c at enters[k * kBvhWidth + c] (packets of 8 or more
    /// lanes: kRows entries are enough).
    uint32_t enters[kRows];
  } levels[kWalkMaxDepth];
  alignas(64) int32_t walking[kRows];  ///< the rows that walk
};

/// This thread's scratch, or null when it cannot be allocated (the caller
/// then traces packet by packet).
inline WalkScratch* walk_scratch() {
  thread_local std::unique_ptr<WalkScratch> scratch;
  if (!scratch) scratch.reset(new (std::nothrow) WalkScratch);
  return scratch.get();
}

/// Whether a packet goes through the tree as a packet (bvh_nearest) rather
/// than joining the walk: a tight beam, or one with per-box margins.
template <class Method, class Lane>
inline bool walks_as_packet(const detail::Bvh& bvh, const RayPacket<Lane>& r, BoxFrame<Lane>* frame) {
  *frame = box_frame<Method>(bvh, r);
  if (frame->local) return true;
  const Beam beam = make_beam(frame->org, frame->inv, carried_widening(*frame), false, r.tmin, active(r));
  return beam_is_tight<Lane>(bvh, beam);
}

/// Rows p to p + n - 1, a packet's first n lanes, take the nearest hit it
/// found on its own. Rows past them are left alone: in a chunk whose groups
/// are patches of image rows (stream_groups.hpp), they can be rays of the
/// next row that another packet put there.
template <class Lane>
inline void keep_packet_hit(WalkScratch& s, std::size_t p, std::size_t n, const HitPacket<Lane>& hit) {
  alignas(64) float t[kWidth<Lane>], id[kWidth<Lane>];
  store(hit.t, t), store(hit.id, id);
  for (std::size_t k = 0; k < n; ++k) s.rays[p + k][kT] = t[k], s.rays[p + k][kId] = id[k];
}

/// The nearest hit that rows p to p + n - 1 of the walk ended with; lanes
/// past n are misses (their rows hold no ray of this packet: whatever an
/// earlier chunk or call left there).
template <class Lane>
inline HitPacket<Lane> walked_hit(const WalkScratch& s, std::size_t p, std::size_t n) {
  const Lane id = record_field<Lane>(s.rays, p, kId);
  return {record_field<Lane>(s.rays, p, kT), select(first_lanes<Lane>(n), id, Lane(id_bits(-1)))};
}

/// Puts a packet's first n lanes at rows p to p + n - 1 of the walk (as
/// keep_packet_hit, no row past them), with the nearest hit they have so
/// far; the `live` ones (n at most) join the walk's list (its `count`
/// entries so far).
template <class Lane>
inline void add_walk_rays(WalkScratch& s, std::size_t p, std::size_t n, const RayPacket<Lane>& r,
                          const BoxFrame<Lane>& f, const HitPacket<Lane>& hit, MaskOf<Lane> live, std::size_t& count) {
  const Lane fields[kRecordFloats] = {r.org.x, r.org.y, r.org.z, f.inv.x,   f.inv.y, f.inv.z, f.widen.x, f.widen.y,
                                      f.widen.z, r.tmin,  hit.t,   hit.id,    r.dir.x, r.dir.y, r.dir.z,   r.tmax};
  if (n == kWidth<Lane>) {
    store_records(fields, s.rays + p);
  } else {
    alignas(64) Record part[kWidth<Lane>];
    store_records(fields, part);
    std::copy(&part[0][0], &part[0][0] + n * kRecordFloats, &s.rays[p][0]);
  }
  alignas(64) int32_t rows[kWidth<Lane>];
  for (std::size_t k = 0; k < kWidth<Lane>; ++k) rows[k] = int32_t(p + k);
  count += compress_indices<Lane>(mask_bits(live), rows, s.walking + count);
}

/// The walk of the `count` rows listed in WalkScratch::walking through the
/// tree. Nearest hit: their t and id rows end as their nearest hits. Any hit
/// (kAnyHit): the t row is each ray's tmax, and -inf once some sphere blocks
/// the ray, which then enters no box.
template <class Method, class Lane, bool kAnyHit>
class StreamWalk {
 public:
  StreamWalk(const detail::Bvh& bvh, WalkScratch& s) : bvh_(bvh), s_(s) {}

  void run(std::size_t count) {
    if (count == 0) return;
    // Children are taken in the order the mean direction meets them.
    float sum[3] = {0.f, 0.f, 0.f};
    for (std::size_t k = 0; k < count; ++k) {
      const float* ray = s_.rays[s_.walking[k]];
      sum[0] += ray[kDx], sum[1] += ray[kDy], sum[2] += ray[kDz];
    }
    for (int k = 0; k < 3; ++k) sign_[k] = sum[k] < 0.f ? -1.f : 1.f;
    pad(s_.walking, count);
    walk(0, s_.walking, count, 0);
  }

 private:
  static constexpr std::size_t W = kWidth<Lane>;
  static_assert(W >= detail::kBvhWidth, "Level::enters holds a word per child per packet of the list");

  /// Lanes past a list's end read a listed row (masked off).
  static void pad(int32_t* list, std::size_t n) {
    for (std::size_t k = 0; k < W; ++k) list[n + k] = list[0];
  }

  void walk(uint32_t ref, const int32_t* list, std::size_t n, std::size_t depth) {
    if (n < kWalkMinRays || depth == kWalkMaxDepth) return one_by_one(ref, list, n);
    if (detail::BvhRef::is_leaf(ref)) return leaf(ref, list, n);
    const detail::BvhNode& node = bvh_.nodes[ref];
    const std::size_t children = node.count;
    WalkScratch::Level& level = s_.levels[depth];
    using xsimd::max;
    using xsimd::min;
    for (std::size_t g = 0; g < n; g += W) {
      Lane f[kBoxFields];
      load_records(s_.rays, list + g, f);
      const Lane &ox = f[kOx], &oy = f[kOy], &oz = f[kOz], &ix = f[kIx], &iy = f[kIy], &iz = f[kIz];
      const Lane &wx = f[kWx], &wy = f[kWy], &wz = f[kWz], &tmin = f[kTmin], &t = f[kT];
      const MaskOf<Lane> live = first_lanes<Lane>(n - g);
      uint32_t* enters = level.enters + (g / W) * detail::kBvhWidth;
      for (std::size_t c = 0; c < children; ++c) {
        // The box test of single_children for each lane's ray.
        const Lane x0 = (Lane(node.lo_x[c]) - ox) * ix, x1 = (Lane(node.hi_x[c]) - ox) * ix;
        const Lane y0 = (Lane(node.lo_y[c]) - oy) * iy, y1 = (Lane(node.hi_y[c]) - oy) * iy;
        const Lane z0 = (Lane(node.lo_z[c]) - oz) * iz, z1 = (Lane(node.hi_z[c]) - oz) * iz;
        const Lane tnear = max(max(min(x0, x1) - wx, min(y0, y1) - wy), max(min(z0, z1) - wz, tmin));
        const Lane tfar = min(min(max(x0, x1) + wx, max(y0, y1) + wy), min(max(z0, z1) + wz, t));
        enters[c] = mask_bits(live && (tnear <= tfar));
      }
    }
    // Children in the order the mean direction meets their centres.
    unsigned order[detail::kBvhWidth];
    float key[detail::kBvhWidth];
    for (std::size_t c = 0; c < children; ++c) {
      const float k = sign_[0] * (node.lo_x[c] + node.hi_x[c]) + sign_[1] * (node.lo_y[c] + node.hi_y[c]) +
                      sign_[2] * (node.lo_z[c] + node.hi_z[c]);
      std::size_t j = c;
      for (; j > 0 && key[j - 1] > k; --j) key[j] = key[j - 1], order[j] = order[j - 1];
      key[j] = k, order[j] = unsigned(c);
    }
    for (std::size_t j = 0; j < children; ++j) {
      const unsigned c = order[j];
      std::size_t m = 0;
      for (std::size_t g = 0; g < n; g += W)
        m += compress_indices<Lane>(level.enters[(g / W) * detail::kBvhWidth + c], list + g, level.list + m);
      if (m == 0) continue;
      pad(level.list, m);
      walk(node.child[c], level.list, m, depth + 1);
    }
  }

  /// A leaf's spheres against packets of the list's rays.
  void leaf(uint32_t ref, const int32_t* list, std::size_t n) {
    Record* r = s_.rays;
    const detail::BvhLeafSpheres& spheres = bvh_.spheres;
    const uint32_t first = detail::BvhRef::first(ref), count = detail::BvhRef::count(ref);
    for (std::size_t g = 0; g < n; g += W) {
      const int32_t* index = list + g;
      Lane f[kRecordFloats];
      load_records(r, index, f);
      const RayPacket<Lane> ray = {{f[kOx], f[kOy], f[kOz]}, {f[kDx], f[kDy], f[kDz]}, f[kTmin], f[kTmax]};
      const Lane& bound = f[kT];
      bool changed = false;
      alignas(64) float t[W], id[W];
      if constexpr (kAnyHit) {
        const MaskOf<Lane> open = first_lanes<Lane>(n - g) && (bound == ray.tmax);
        if (!any(open)) continue;
        MaskOf<Lane> blocked = no_lanes<Lane>();
        for (uint32_t i = first; i < first + count; ++i) {
          Lane th = ray.tmax;  // set by intersect where it returns a hit
          blocked = blocked || Method::intersect(ray, broadcast_leaf_sphere<Lane>(spheres, i), ray.tmax, th);
          if (all(blocked || lanes_not(open))) break;
        }
        blocked = blocked && open;
        changed = any(blocked);
        const Lane ninf(-std::numeric_limits<float>::infinity());
        store(select(blocked, ninf, bound), t);
      } else {
        const MaskOf<Lane> live = first_lanes<Lane>(n - g);
        HitPacket<Lane> hit = {bound, f[kId]};
        Lane t_bound_with_ties = next_up(hit.t);  // accepts t == hit.t, for the index tie rule
        for (uint32_t i = first; i < first + count; ++i) {
          Lane th = ray.tmax;  // set by intersect where it returns a hit
          const MaskOf<Lane> m =
              Method::intersect(ray, broadcast_leaf_sphere<Lane>(spheres, i), t_bound_with_ties, th) && live;
          if (nearest_epilog_any_order(m, th, spheres.id[i], hit)) {
            t_bound_with_ties = next_up(hit.t);
            changed = true;
          }
        }
        store(hit.t, t), store(hit.id, id);
      }
      if (!changed) continue;
      for (std::size_t k = 0; k < W && g + k < n; ++k) {
        r[index[k]][kT] = t[k];
        if constexpr (!kAnyHit) r[index[k]][kId] = id[k];
      }
    }
  }

  /// The subtree `ref` for each ray of the list alone (single.hpp).
  void one_by_one(uint32_t ref, const int32_t* list, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) {
      float* r = s_.rays[list[k]];
      if constexpr (kAnyHit) {
        if (r[kT] != r[kTmax]) continue;  // blocked already
      }
      const SingleRay s{{{r[kOx], r[kOy], r[kOz]}, {r[kDx], r[kDy], r[kDz]}, r[kTmin], r[kTmax]},
                        {r[kIx], r[kIy], r[kIz]},
                        {r[kWx], r[kWy], r[kWz]},
                        {r[kIx] < 0.f, r[kIy] < 0.f, r[kIz] < 0.f},
                        false};
      if constexpr (kAnyHit) {
        if (single_occluded<Method, ChildLane<Lane>>(bvh_, s, -1, ref)) r[kT] = -std::numeric_limits<float>::infinity();
      } else {
        int32_t id = bits_id(r[kId]);
        single_nearest<Method, ChildLane<Lane>>(bvh_, s, r[kT], id, ref);
        r[kId] = id_bits(id);
      }
    }
  }

  const detail::Bvh& bvh_;
  WalkScratch& s_;
  float sign_[3] = {1.f, 1.f, 1.f};
};

}  // namespace raypack::RAYPACK_ISA
