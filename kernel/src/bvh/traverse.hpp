// Packet traversal of the sphere BVH: nearest hit and any hit, with the same
// contract as brute_nearest / brute_occluded (intersect.hpp), so results are
// bit-identical to brute force.
//
// A packet meets a node as one when it is a tight beam (one direction sign
// per axis, origins close together: camera packets, shadow rays from nearby
// hits): the beam is tested against all 8 child boxes in one go
// (interval.hpp), a leaf it admits is confirmed by an exact per-lane box
// test, and only the leaf's spheres whose own box the beam can enter get the
// method's per-lane test. Other packets go ray by ray (single.hpp).
// Entered children are pushed farthest first, so the nearest is taken next,
// and skipped on pop if they lie beyond every lane's current hit. Lanes that
// are done (hit nearer, or blocked) drop out of the t bound of the packet.
#pragma once

#include <limits>

#include "../hit_epilog.hpp"
#include "../packet.hpp"
#include "bvh.hpp"
#include "interval.hpp"
#include "margin.hpp"
#include "single.hpp"
#include "reduce.hpp"

namespace raypack::RAYPACK_ISA {

/// Per-packet values every box test needs. Boxes are widened by the
/// method's margin times a bound on the distance from the origin to the
/// spheres inside: the reach of the root box from the origin (`widen`, as t
/// per axis), or, when that is large against the scene's small spheres
/// (`local`), each box's own reach (`scale`: t per axis per unit of reach;
/// beam.hpp).
template <class Lane>
struct BoxFrame {
  Vec3<Lane> org, inv, scale, widen;
  bool local;
};

/// Reciprocal directions (a zero component becomes ±1e12, whose error over
/// any t that matters is far inside the margin) and the widenings. The
/// root's reach is the L1 distance to its far corner; a box's own reach is
/// rounded, which the scale's 2^-10 covers. A packet takes per-box margins
/// when the root's margin would exceed half the radius below which an eighth
/// of the tree's spheres lie (Bvh::local_margin_above): a long line, radii
/// over many orders of magnitude, or the wide margins of naive and geometric.
template <class Method, class Lane>
inline BoxFrame<Lane> box_frame(const detail::Bvh& bvh, const RayPacket<Lane>& r) {
  using xsimd::abs;
  using xsimd::max;
  const Lane tiny(1e-12f), zero(0.f);
  auto safe_inv = [&](const Lane& d) {
    const Lane mag = select(abs(d) < tiny, tiny, abs(d));
    return select(d < zero, negate(Lane(1.f) / mag), Lane(1.f) / mag);
  };
  const Vec3<Lane> inv = {safe_inv(r.dir.x), safe_inv(r.dir.y), safe_inv(r.dir.z)};
  auto reach = [&](int k, const Lane& o) {
    return max(abs(Lane(bvh.root_lo[k]) - o), abs(Lane(bvh.root_hi[k]) - o));
  };
  const Lane distance = reach(0, r.org.x) + reach(1, r.org.y) + reach(2, r.org.z);
  const Lane delta = distance * Lane(BvhMargin<Method>::kRelative);
  const Lane rel(BvhMargin<Method>::kRelative * (1.f + 0x1p-10f));
  return {r.org, inv, {rel * abs(inv.x), rel * abs(inv.y), rel * abs(inv.z)},
          {delta * abs(inv.x), delta * abs(inv.y), delta * abs(inv.z)},
          any(active(r) && (delta > Lane(bvh.local_margin_above)))};
}

/// The widening a beam or a single ray carries: per unit of reach when local.
template <class Lane>
inline const Vec3<Lane>& carried_widening(const BoxFrame<Lane>& f) {
  return f.local ? f.scale : f.widen;
}

/// Lanes whose ray enters child c of `node` (widened) within [tmin, tlimit].
/// The beam test is loose where spheres are smaller than the packet's
/// footprint; before a leaf is entered this exact per-lane test confirms it.
template <class Lane>
inline bool lanes_enter(const BoxFrame<Lane>& f, const detail::BvhNode& node, std::size_t c,
                        const Lane& tmin, const Lane& tlimit) {
  using xsimd::max;
  using xsimd::min;
  const Lane lx(node.lo_x[c]), hx(node.hi_x[c]), ly(node.lo_y[c]), hy(node.hi_y[c]);
  const Lane lz(node.lo_z[c]), hz(node.hi_z[c]);
  Vec3<Lane> w = f.widen;
  if (f.local) {
    const Lane reach =
        (max(hx - f.org.x, f.org.x - lx) + max(hy - f.org.y, f.org.y - ly)) + max(hz - f.org.z, f.org.z - lz);
    w = {reach * f.scale.x, reach * f.scale.y, reach * f.scale.z};
  }
  const Lane x0 = (lx - f.org.x) * f.inv.x, x1 = (hx - f.org.x) * f.inv.x;
  const Lane y0 = (ly - f.org.y) * f.inv.y, y1 = (hy - f.org.y) * f.inv.y;
  const Lane z0 = (lz - f.org.z) * f.inv.z, z1 = (hz - f.org.z) * f.inv.z;
  const Lane nx = min(x0, x1) - w.x, ny = min(y0, y1) - w.y, nz = min(z0, z1) - w.z;
  const Lane fx = max(x0, x1) + w.x, fy = max(y0, y1) + w.y, fz = max(z0, z1) + w.z;
  return any(max(max(nx, ny), max(nz, tmin)) <= min(min(fx, fy), min(fz, tlimit)));
}

/// A leaf sphere broadcast to every lane: the same floats broadcast_sphere
/// (methods/sphere_lanes.hpp) reads from the scene, from the leaf's copy.
template <class Lane>
inline SphereLanes<Lane> broadcast_leaf_sphere(const detail::BvhLeafSpheres& l, std::size_t i) {
  return {{Lane(l.cx[i]), Lane(l.cy[i]), Lane(l.cz[i])}, Lane(l.radius[i]), Lane(l.radius2[i])};
}

/// Origins spread less than this fraction of the scene make a tight beam;
/// wider packets (shadow rays from scattered hits) go ray by ray.
inline constexpr float kBeamOriginSpread = 1.f / 64.f;

template <class Lane>
inline bool beam_is_tight(const detail::Bvh& bvh, const Beam& beam) {
  if constexpr (kWidth<Lane> == 1) {
    return true;  // a one-ray beam is exact
  } else {
    float spread = 0.f, extent = 0.f;
    for (int k = 0; k < 3; ++k) spread += beam.ohi[k] - beam.olo[k], extent += bvh.root_hi[k] - bvh.root_lo[k];
    return beam.coherent && spread <= extent * kBeamOriginSpread;
  }
}

/// Calls fn(lane, SingleRay) for every live lane of the packet.
template <class Lane, class Fn>
inline void for_each_single(const BoxFrame<Lane>& f, const RayPacket<Lane>& r, const MaskOf<Lane>& live, Fn&& fn) {
  constexpr std::size_t W = kWidth<Lane>;
  alignas(64) float v[13][W];
  const Vec3<Lane>& widening = carried_widening(f);
  const Lane* src[13] = {&r.org.x, &r.org.y, &r.org.z, &r.dir.x, &r.dir.y, &r.dir.z, &r.tmin, &r.tmax,
                         &f.inv.x, &f.inv.y, &f.inv.z, &widening.x, &widening.y};
  for (int k = 0; k < 13; ++k) store(*src[k], v[k]);
  alignas(64) float wz[W], on[W];
  store(widening.z, wz);
  store(select(live, Lane(1.f), Lane(0.f)), on);
  for (std::size_t l = 0; l < W; ++l) {
    if (on[l] == 0.f) continue;
    SingleRay s{{{v[0][l], v[1][l], v[2][l]}, {v[3][l], v[4][l], v[5][l]}, v[6][l], v[7][l]},
                {v[8][l], v[9][l], v[10][l]}, {v[11][l], v[12][l], wz[l]},
                {v[8][l] < 0.f, v[9][l] < 0.f, v[10][l] < 0.f}, f.local};
    fn(l, s);
  }
}

struct BvhStackEntry {
  uint32_t ref;
  float tnear;  ///< lower bound of the entry t over the lanes that may enter
};
inline constexpr std::size_t kBvhStackSize = detail::kBvhMaxDepth * (detail::kBvhWidth - 1) + 1;

/// Nearest hit of the packet among the huge spheres (rows after the tree's),
/// with the traversal's tie rule. Tested first: the ground they usually are
/// bounds every lane's t before the tree is walked.
template <class Method, class Lane>
inline void huge_nearest(const detail::Bvh& bvh, const RayPacket<Lane>& r, HitPacket<Lane>& hit) {
  for (std::size_t i = bvh.tree_count; i < bvh.tree_count + bvh.huge_count; ++i) {
    Lane t = r.tmax;
    MaskOf<Lane> m = Method::intersect(r, broadcast_leaf_sphere<Lane>(bvh.spheres, i), next_up(hit.t), t);
    if (!any(m)) continue;
    const Lane id(id_bits(bvh.spheres.id[i]));
    m = m && ((t < hit.t) || (id < hit.id));
    hit.t = select(m, t, hit.t);
    hit.id = select(m, id, hit.id);
  }
}

/// Lanes of the packet some huge sphere other than `skip` blocks.
template <class Method, class Lane>
inline MaskOf<Lane> huge_occluded(const detail::Bvh& bvh, const RayPacket<Lane>& r, int32_t skip) {
  MaskOf<Lane> blocked = no_lanes<Lane>();
  for (std::size_t i = bvh.tree_count; i < bvh.tree_count + bvh.huge_count; ++i) {
    if (bvh.spheres.id[i] == skip) continue;
    Lane t = r.tmax;
    blocked = blocked || Method::intersect(r, broadcast_leaf_sphere<Lane>(bvh.spheres, i), r.tmax, t);
  }
  return blocked;
}

/// Nearest hit through the BVH. Among equal t the lowest sphere index wins,
/// as in brute force: a sphere at exactly the current t is accepted when its
/// index is lower, and boxes are entered up to and including the current t.
template <class Method, class Lane>
inline void bvh_nearest(const detail::Bvh& bvh, const RayPacket<Lane>& r, HitPacket<Lane>& hit) {
  if (bvh.nodes.empty()) return;
  const MaskOf<Lane> live = active(r);
  if (!any(live)) return;
  if (bvh.huge_count != 0) huge_nearest<Method>(bvh, r, hit);
  const BoxFrame<Lane> frame = box_frame<Method>(bvh, r);
  const Beam beam = make_beam(frame.org, frame.inv, carried_widening(frame), frame.local, r.tmin, live);
  if (!beam_is_tight<Lane>(bvh, beam)) {
    constexpr std::size_t W = kWidth<Lane>;
    alignas(64) float t[W], id[W];
    store(hit.t, t), store(hit.id, id);
    for_each_single(frame, r, live, [&](std::size_t l, const SingleRay& s) {
      int32_t best = bits_id(id[l]);
      single_nearest<Method, ChildLane<Lane>>(bvh, s, t[l], best);
      id[l] = id_bits(best);
    });
    hit.t = load<Lane>(t), hit.id = load<Lane>(id);
    return;
  }
  const Lane inf(std::numeric_limits<float>::infinity());
  BvhStackEntry stack[kBvhStackSize];
  std::size_t top = 0;
  stack[top++] = {0, -std::numeric_limits<float>::infinity()};
  float limit = reduce_max(select(live, hit.t, -inf));
  while (top != 0) {
    const BvhStackEntry e = stack[--top];
    if (e.tnear > limit) continue;
    if (detail::BvhRef::is_leaf(e.ref)) {
      const uint32_t first = detail::BvhRef::first(e.ref), count = detail::BvhRef::count(e.ref);
      bool changed = false;
      Lane t_bound_with_ties = next_up(hit.t);  // accepts t == hit.t, for the index tie rule
      beam_spheres_until<Lane>(beam, bvh.spheres.cx.data(), bvh.spheres.cy.data(), bvh.spheres.cz.data(),
                               bvh.spheres.radius.data(), first, count, limit, [&](uint32_t i) {
        Lane t = r.tmax;  // set by intersect where it returns a hit
        const MaskOf<Lane> m = Method::intersect(r, broadcast_leaf_sphere<Lane>(bvh.spheres, i), t_bound_with_ties, t);
        if (nearest_epilog_any_order(m, t, bvh.spheres.id[i], hit)) {
          t_bound_with_ties = next_up(hit.t);
          changed = true;
        }
        return false;
      });
      if (changed) limit = reduce_max(select(live, hit.t, -inf));
      continue;
    }
    const detail::BvhNode& node = bvh.nodes[e.ref];
    float near[detail::kBvhWidth];
    uint32_t bits = beam_children<Lane>(beam, node, limit, near);
    // Insertion sort straight onto the stack, farthest first, so no sorted
    // copy has to be moved onto it (the compiler makes that a memcpy call).
    const std::size_t base = top;
    for (; bits != 0; bits &= bits - 1) {
      const unsigned c = unsigned(__builtin_ctz(bits));
      if (detail::BvhRef::is_leaf(node.child[c]) && !lanes_enter(frame, node, c, r.tmin, hit.t)) continue;
      std::size_t k = top++;
      for (; k > base && stack[k - 1].tnear < near[c]; --k) stack[k] = stack[k - 1];
      stack[k] = {node.child[c], near[c]};
    }
  }
}

/// bvh_occluded over the tree's spheres only.
template <class Method, class Lane>
inline MaskOf<Lane> bvh_tree_occluded(const detail::Bvh& bvh, const RayPacket<Lane>& r, int32_t skip) {
  const MaskOf<Lane> inactive = lanes_not(active(r));
  MaskOf<Lane> blocked = no_lanes<Lane>();
  if (bvh.nodes.empty() || all(inactive)) return blocked;
  const BoxFrame<Lane> frame = box_frame<Method>(bvh, r);
  const Beam beam = make_beam(frame.org, frame.inv, carried_widening(frame), frame.local, r.tmin, lanes_not(inactive));
  if (!beam_is_tight<Lane>(bvh, beam)) {
    constexpr std::size_t W = kWidth<Lane>;
    alignas(64) float flags[W] = {};
    for_each_single(frame, r, lanes_not(inactive), [&](std::size_t l, const SingleRay& s) {
      flags[l] = single_occluded<Method, ChildLane<Lane>>(bvh, s, skip) ? 1.f : 0.f;
    });
    return load<Lane>(flags) != Lane(0.f);
  }
  const Lane inf(std::numeric_limits<float>::infinity());
  Lane tlimit = r.tmax;
  float limit = reduce_max(select(lanes_not(inactive), r.tmax, -inf));
  uint32_t stack[kBvhStackSize];
  std::size_t top = 0;
  stack[top++] = 0;
  while (top != 0) {
    const uint32_t ref = stack[--top];
    if (detail::BvhRef::is_leaf(ref)) {
      const uint32_t first = detail::BvhRef::first(ref), count = detail::BvhRef::count(ref);
      const bool done = beam_spheres_until<Lane>(
          beam, bvh.spheres.cx.data(), bvh.spheres.cy.data(), bvh.spheres.cz.data(), bvh.spheres.radius.data(), first,
          count, limit, [&](uint32_t i) {
            if (bvh.spheres.id[i] == skip) return false;
            Lane t = r.tmax;  // set by intersect where it returns a hit
            const MaskOf<Lane> m = Method::intersect(r, broadcast_leaf_sphere<Lane>(bvh.spheres, i), tlimit, t);
            if (!any(m)) return false;
            if (occluded_epilog(m, inactive, blocked)) return true;
            tlimit = select(blocked, -inf, tlimit);
            limit = reduce_max(select(lanes_not(inactive), tlimit, -inf));
            return false;
          });
      if (done) return blocked;
      continue;
    }
    const detail::BvhNode& node = bvh.nodes[ref];
    float near[detail::kBvhWidth];
    for (uint32_t bits = beam_children<Lane>(beam, node, limit, near); bits != 0; bits &= bits - 1) {
      const unsigned c = unsigned(__builtin_ctz(bits));
      if (detail::BvhRef::is_leaf(node.child[c]) && !lanes_enter(frame, node, c, r.tmin, tlimit)) continue;
      stack[top++] = node.child[c];
    }
  }
  return blocked;
}

/// Lanes for which some sphere lies in [tmin, tmax): the huge spheres first,
/// then the tree for the lanes they leave open; a lane drops out (its t
/// range emptied) at its first blocker, the packet once every lane is done.
template <class Method, class Lane>
inline MaskOf<Lane> bvh_occluded(const detail::Bvh& bvh, const RayPacket<Lane>& r, int32_t skip = -1) {
  if (bvh.huge_count == 0) return bvh_tree_occluded<Method>(bvh, r, skip);
  const MaskOf<Lane> blocked = huge_occluded<Method>(bvh, r, skip);
  const MaskOf<Lane> open = active(r) && lanes_not(blocked);
  if (!any(open)) return blocked;
  const Lane inf(std::numeric_limits<float>::infinity());
  const RayPacket<Lane> rest = {r.org, r.dir, select(open, r.tmin, inf), select(open, r.tmax, -inf)};
  return blocked || bvh_tree_occluded<Method>(bvh, rest, skip);
}

}  // namespace raypack::RAYPACK_ISA
