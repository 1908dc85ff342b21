// Single-ray traversal of the sphere BVH: one ray against the 8 child boxes
// of a node in 8 lanes (as Embree's BVH8 does), leaves tested one sphere at a
// time with the method's scalar form. Used for packets that are not a tight
// beam (shadow rays from scattered hit points, caller streams).
#pragma once

#include <limits>

#include "../packet.hpp"
#include "bvh.hpp"
#include "interval.hpp"

namespace raypack::RAYPACK_ISA {

/// One ray with what its box tests need; entry/exit planes picked by sign.
struct SingleRay {
  RayPacket<float> ray;
  float inv[3], widen[3];
  bool negative[3];
};

/// Children of `node` the ray enters within [tmin, tlimit], with entry t.
template <class C>
inline uint32_t single_children(const SingleRay& s, const detail::BvhNode& node, float tlimit,
                                float near[detail::kBvhWidth]) {
  constexpr std::size_t CW = kWidth<C>;
  using xsimd::max;
  using xsimd::min;
  const float* lo[3] = {node.lo_x, node.lo_y, node.lo_z};
  const float* hi[3] = {node.hi_x, node.hi_y, node.hi_z};
  const float org[3] = {s.ray.org.x, s.ray.org.y, s.ray.org.z};
  uint32_t bits = 0;
  for (std::size_t c = 0; c < node.count; c += CW) {
    C tnear(s.ray.tmin), tfar(tlimit);
    for (int k = 0; k < 3; ++k) {
      const float* entry = s.negative[k] ? hi[k] : lo[k];
      const float* exit = s.negative[k] ? lo[k] : hi[k];
      tnear = max(tnear, (load<C>(entry + c) - C(org[k])) * C(s.inv[k]) - C(s.widen[k]));
      tfar = min(tfar, (load<C>(exit + c) - C(org[k])) * C(s.inv[k]) + C(s.widen[k]));
    }
    store(tnear, near + c);
    bits |= mask_bits(tnear <= tfar) << c;
  }
  return bits & ((1u << node.count) - 1u);
}

inline SphereLanes<float> leaf_sphere(const detail::BvhSphere& s) {
  return {{s.cx, s.cy, s.cz}, s.radius, s.radius2};
}

/// Nearest hit of one ray; t and id as in HitPacket<float>, same tie rule.
template <class Method, class C>
inline void single_nearest(const detail::Bvh& bvh, const SingleRay& s, float& best_t, int32_t& best_id) {
  struct Entry {
    uint32_t ref;
    float tnear;
  };
  Entry stack[detail::kBvhMaxDepth * (detail::kBvhWidth - 1) + 1];
  std::size_t top = 0;
  stack[top++] = {0, -std::numeric_limits<float>::infinity()};
  while (top != 0) {
    const Entry e = stack[--top];
    if (e.tnear > best_t) continue;
    if (detail::BvhRef::is_leaf(e.ref)) {
      const uint32_t first = detail::BvhRef::first(e.ref), end = first + detail::BvhRef::count(e.ref);
      for (uint32_t i = first; i < end; ++i) {
        const detail::BvhSphere& sp = bvh.spheres[i];
        float t = s.ray.tmax;
        if (!Method::intersect(s.ray, leaf_sphere(sp), next_up(best_t), t)) continue;
        if (t < best_t || (t == best_t && best_id >= 0 && sp.id < best_id)) best_t = t, best_id = sp.id;
      }
      continue;
    }
    const detail::BvhNode& node = bvh.nodes[e.ref];
    float near[detail::kBvhWidth];
    uint32_t bits = single_children<C>(s, node, best_t, near);
    Entry entered[detail::kBvhWidth];
    std::size_t n = 0;
    for (; bits != 0; bits &= bits - 1) {
      const unsigned c = unsigned(__builtin_ctz(bits));
      std::size_t k = n++;
      for (; k > 0 && entered[k - 1].tnear < near[c]; --k) entered[k] = entered[k - 1];
      entered[k] = {node.child[c], near[c]};
    }
    for (std::size_t k = 0; k < n; ++k) stack[top++] = entered[k];
  }
}

/// Whether some sphere other than `skip` lies in [tmin, tmax) of one ray; stops at the first.
template <class Method, class C>
inline bool single_occluded(const detail::Bvh& bvh, const SingleRay& s, int32_t skip) {
  uint32_t stack[detail::kBvhMaxDepth * (detail::kBvhWidth - 1) + 1];
  std::size_t top = 0;
  stack[top++] = 0;
  while (top != 0) {
    const uint32_t ref = stack[--top];
    if (detail::BvhRef::is_leaf(ref)) {
      const uint32_t first = detail::BvhRef::first(ref), end = first + detail::BvhRef::count(ref);
      for (uint32_t i = first; i < end; ++i) {
        if (bvh.spheres[i].id == skip) continue;
        float t = s.ray.tmax;
        if (Method::intersect(s.ray, leaf_sphere(bvh.spheres[i]), s.ray.tmax, t)) return true;
      }
      continue;
    }
    const detail::BvhNode& node = bvh.nodes[ref];
    float near[detail::kBvhWidth];
    for (uint32_t bits = single_children<C>(s, node, s.ray.tmax, near); bits != 0; bits &= bits - 1)
      stack[top++] = node.child[__builtin_ctz(bits)];
  }
  return false;
}

}  // namespace raypack::RAYPACK_ISA
