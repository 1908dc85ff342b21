// Single-ray traversal of the sphere BVH, as Embree's BVH8 does it: one ray
// against the 8 child boxes of a node in 8 lanes, and against the spheres of
// a leaf in 8 lanes (one load per SoA row). Used for packets that are not a
// tight beam (shadow rays from scattered hit points, caller streams) and for
// the lanes a beam leaves alone in a subtree (traverse.hpp).
#pragma once

#include <cstddef>
#include <limits>

#include "../packet.hpp"
#include "bvh.hpp"
#include "interval.hpp"

namespace raypack::RAYPACK_ISA {

/// One ray with what its box tests need.
struct SingleRay {
  RayPacket<float> ray;
  float inv[3], scale[3];  ///< the box widening as t, per unit of reach when `local` (box_frame)
  bool negative[3];
  bool local;
};

/// The ray in every lane of C, and the node rows of its entry and exit planes.
template <class C>
struct WideRay {
  RayPacket<C> ray;
  C org[3], inv[3], scale[3];
  std::size_t entry[3], exit[3];  ///< float offsets of the plane rows in a BvhNode
  bool local;

  explicit WideRay(const SingleRay& s)
      : ray{{C(s.ray.org.x), C(s.ray.org.y), C(s.ray.org.z)},
            {C(s.ray.dir.x), C(s.ray.dir.y), C(s.ray.dir.z)},
            C(s.ray.tmin),
            C(s.ray.tmax)},
        local(s.local) {
    const float o[3] = {s.ray.org.x, s.ray.org.y, s.ray.org.z};
    for (int k = 0; k < 3; ++k) {
      org[k] = C(o[k]), inv[k] = C(s.inv[k]), scale[k] = C(s.scale[k]);
      // Rows of BvhNode: lo_x, hi_x, lo_y, hi_y, lo_z, hi_z, kBvhWidth floats each.
      const std::size_t lo = std::size_t(2 * k) * detail::kBvhWidth, hi = lo + detail::kBvhWidth;
      entry[k] = s.negative[k] ? hi : lo;
      exit[k] = s.negative[k] ? lo : hi;
    }
  }
};
static_assert(offsetof(detail::BvhNode, hi_z) == 5 * detail::kBvhWidth * sizeof(float),
              "WideRay reads the six plane rows of a node as one array");

/// Children of `node` the ray enters within [tmin, tlimit], with entry t.
template <class C>
inline uint32_t single_children(const WideRay<C>& w, const detail::BvhNode& node, float tlimit,
                                float near[detail::kBvhWidth]) {
  constexpr std::size_t CW = kWidth<C>;
  using xsimd::abs;
  using xsimd::max;
  using xsimd::min;
  const float* rows = node.lo_x;
  uint32_t bits = 0;
  for (std::size_t c = 0; c < detail::kBvhWidth; c += CW) {
    if (c >= node.count) break;
    // Each box widened by the root's margin, or (local) by the margin times
    // its own reach from the origin (beam.hpp).
    C entry[3], exit[3], reach(1.f);
    for (int k = 0; k < 3; ++k) {
      entry[k] = load<C>(rows + w.entry[k] + c) - w.org[k];
      exit[k] = load<C>(rows + w.exit[k] + c) - w.org[k];
    }
    if (w.local) reach = (max(abs(entry[0]), abs(exit[0])) + max(abs(entry[1]), abs(exit[1]))) +
                         max(abs(entry[2]), abs(exit[2]));
    C tnear = w.ray.tmin, tfar(tlimit);
    for (int k = 0; k < 3; ++k) {
      const C widen = reach * w.scale[k];
      tnear = max(tnear, entry[k] * w.inv[k] - widen);
      tfar = min(tfar, exit[k] * w.inv[k] + widen);
    }
    store(tnear, near + c);
    bits |= mask_bits(tnear <= tfar) << c;
  }
  return bits & ((1u << node.count) - 1u);
}

/// Spheres [first, first + CW) of the leaf rows, one per lane.
template <class C>
inline SphereLanes<C> leaf_lanes(const detail::BvhLeafSpheres& l, std::size_t first) {
  return {{load<C>(l.cx.data() + first), load<C>(l.cy.data() + first), load<C>(l.cz.data() + first)},
          load<C>(l.radius.data() + first),
          load<C>(l.radius2.data() + first)};
}

/// Lanes [0, n) of C.
template <class C>
inline MaskOf<C> first_lanes(std::size_t n) {
  if constexpr (kWidth<C> == 1) {
    return n > 0;
  } else {
    alignas(64) static constexpr float kIndex[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
    static_assert(kWidth<C> <= 16, "lane index table");
    return load<C>(kIndex) < C(float(n));
  }
}

/// Nearest hit of one ray among the spheres of one leaf; best_t and best_id
/// as in HitPacket<float>, and the same tie rule (equal t: lower index).
/// A sphere's t does not depend on the t bound it is tested with, so testing
/// a leaf's spheres at once against the bound at entry and keeping the
/// nearest, lowest index, gives what testing them one by one gives.
template <class Method, class C>
inline void single_leaf_nearest(const detail::BvhLeafSpheres& l, uint32_t first, uint32_t count,
                                const RayPacket<C>& ray, float& best_t, int32_t& best_id) {
  constexpr std::size_t CW = kWidth<C>;
  for (std::size_t c = 0; c < count; c += CW) {
    C t = ray.tmax;
    MaskOf<C> m = Method::intersect(ray, leaf_lanes<C>(l, first + c), C(next_up(best_t)), t);
    m = m && first_lanes<C>(count - c);
    if (!any(m)) continue;
    alignas(64) float ts[CW];
    store(t, ts);
    for (uint32_t bits = mask_bits(m); bits != 0; bits &= bits - 1) {
      const unsigned k = unsigned(__builtin_ctz(bits));
      const int32_t id = l.id[first + c + k];
      if (ts[k] < best_t || (ts[k] == best_t && best_id >= 0 && id < best_id)) best_t = ts[k], best_id = id;
    }
  }
}

/// Whether some sphere of one leaf other than `skip` lies in [tmin, tmax).
template <class Method, class C>
inline bool single_leaf_occluded(const detail::BvhLeafSpheres& l, uint32_t first, uint32_t count,
                                 const RayPacket<C>& ray, int32_t skip) {
  constexpr std::size_t CW = kWidth<C>;
  for (std::size_t c = 0; c < count; c += CW) {
    C t = ray.tmax;
    MaskOf<C> m = Method::intersect(ray, leaf_lanes<C>(l, first + c), ray.tmax, t);
    m = m && first_lanes<C>(count - c);
    if (!any(m)) continue;
    for (uint32_t bits = mask_bits(m); bits != 0; bits &= bits - 1)
      if (l.id[first + c + unsigned(__builtin_ctz(bits))] != skip) return true;
  }
  return false;
}

/// Nearest hit of one ray in the subtree `root` (0: the whole tree). The ray
/// goes down to the nearest child it enters without a trip through the stack
/// (most nodes it enters have one such child); the others wait on the stack,
/// farthest first.
template <class Method, class C>
inline void single_nearest(const detail::Bvh& bvh, const SingleRay& s, float& best_t, int32_t& best_id,
                           uint32_t root = 0) {
  struct Entry {
    uint32_t ref;
    float tnear;
  };
  const WideRay<C> w(s);
  Entry stack[detail::kBvhMaxDepth * (detail::kBvhWidth - 1) + 1];
  std::size_t top = 0;
  uint32_t ref = root;
  for (;;) {
    if (detail::BvhRef::is_leaf(ref)) {
      single_leaf_nearest<Method>(bvh.spheres, detail::BvhRef::first(ref), detail::BvhRef::count(ref), w.ray,
                                  best_t, best_id);
    } else {
      const detail::BvhNode& node = bvh.nodes[ref];
      float near[detail::kBvhWidth];
      uint32_t bits = single_children<C>(w, node, best_t, near);
      if (bits != 0) {
        const unsigned c0 = unsigned(__builtin_ctz(bits));
        const uint32_t rest = bits & (bits - 1);
        if (rest == 0) {
          ref = node.child[c0];
          continue;
        }
        if ((rest & (rest - 1)) == 0) {
          // Two children: the farther waits, ties keep the lower slot next.
          const unsigned c1 = unsigned(__builtin_ctz(rest));
          const bool swap = near[c1] < near[c0];
          const unsigned a = swap ? c1 : c0, b = swap ? c0 : c1;
          stack[top++] = {node.child[b], near[b]};
          ref = node.child[a];
          continue;
        }
        // Insertion sort straight onto the stack, farthest first, so no
        // sorted copy has to be moved onto it (the compiler makes that a
        // memcpy call); the nearest comes straight off again.
        const std::size_t base = top;
        for (; bits != 0; bits &= bits - 1) {
          const unsigned c = unsigned(__builtin_ctz(bits));
          std::size_t k = top++;
          for (; k > base && stack[k - 1].tnear < near[c]; --k) stack[k] = stack[k - 1];
          stack[k] = {node.child[c], near[c]};
        }
        ref = stack[--top].ref;
        continue;
      }
    }
    // The nearest waiting child that may still hold a nearer hit.
    do {
      if (top == 0) return;
    } while (stack[--top].tnear > best_t);
    ref = stack[top].ref;
  }
}

/// Whether some sphere other than `skip` lies in [tmin, tmax) of one ray, in
/// the subtree `root` (0: the whole tree); stops at the first. Goes down to one child it enters without a trip
/// through the stack, as single_nearest does.
template <class Method, class C>
inline bool single_occluded(const detail::Bvh& bvh, const SingleRay& s, int32_t skip, uint32_t root = 0) {
  const WideRay<C> w(s);
  uint32_t stack[detail::kBvhMaxDepth * (detail::kBvhWidth - 1) + 1];
  std::size_t top = 0;
  uint32_t ref = root;
  for (;;) {
    if (detail::BvhRef::is_leaf(ref)) {
      if (single_leaf_occluded<Method>(bvh.spheres, detail::BvhRef::first(ref), detail::BvhRef::count(ref), w.ray,
                                       skip))
        return true;
    } else {
      const detail::BvhNode& node = bvh.nodes[ref];
      float near[detail::kBvhWidth];
      uint32_t bits = single_children<C>(w, node, s.ray.tmax, near);
      if (bits != 0) {
        ref = node.child[__builtin_ctz(bits)];
        for (bits &= bits - 1; bits != 0; bits &= bits - 1) stack[top++] = node.child[__builtin_ctz(bits)];
        continue;
      }
    }
    if (top == 0) return false;
    ref = stack[--top];
  }
}

}  // namespace raypack::RAYPACK_ISA
