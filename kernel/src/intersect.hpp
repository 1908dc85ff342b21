// Nearest-hit and any-hit of a ray packet against every sphere (brute force),
// templated on the intersection method and the lane type.
#pragma once

#include "hit_epilog.hpp"
#include "methods/sphere_lanes.hpp"
#include "packet.hpp"
#include "shared_origin.hpp"

namespace raypack::RAYPACK_ISA {

/// Initial hit record: no sphere, t bounded by the ray's (exclusive) tmax.
template <class Lane>
inline HitPacket<Lane> no_hit(const RayPacket<Lane>& r) {
  return {r.tmax, Lane(id_bits(-1))};
}

/// Spheres are tested in index order (nearest_epilog's tie rule: among equal
/// t the lowest index wins); any other traversal must keep that rule.
template <class Method, class Lane>
inline void brute_nearest(const detail::SceneView& s, const RayPacket<Lane>& r,
                              HitPacket<Lane>& hit) {
  for (std::size_t i = 0; i < s.sphere_count; ++i) {
    Lane t = hit.t;
    const MaskOf<Lane> m = Method::intersect(r, broadcast_sphere<Lane>(s, i), hit.t, t);
    nearest_epilog(m, t, int32_t(i), hit);
  }
}

/// brute_nearest for packets whose rays all start at the point the
/// `shared` constants were built for, over the spheres index(0) ..
/// index(count - 1) (ascending). A sphere is skipped unless some lane
/// passes b² + disc_bound >= 0 (b = f·d): r² - |f|² + b² is the perpendicular-distance
/// discriminant up to rounding, and disc_bound carries a slack far above that rounding,
/// so the skip never drops a sphere the method's exact test accepts. Methods
/// that keep their own float behaviour on display (naive, geometric) opt out.
/// Forced inline: called out of line, the packets would go through memory
/// on every call.
template <class Method, class Lane, class Index>
RAYPACK_HOT_INLINE void shared_origin_nearest(const detail::SceneView& s,
                                            const detail::SharedOriginSpheres& shared,
                                            const RayPacket<Lane>& r, HitPacket<Lane>& hit,
                                            const Index& index, std::size_t count) {
  if constexpr (!Method::kSharedOriginFilter) {
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t i = index(k);
      Lane t = hit.t;
      const MaskOf<Lane> m = Method::intersect(r, broadcast_sphere<Lane>(s, i), hit.t, t);
      nearest_epilog(m, t, int32_t(i), hit);
    }
  } else {
    auto exact = [&](std::size_t i) {
      Lane t = hit.t;
      const MaskOf<Lane> m = Method::intersect_shared_origin(r, broadcast_sphere<Lane>(s, i), shared, i, hit.t, t);
      nearest_epilog(m, t, int32_t(i), hit);
    };
    auto maybe = [&](std::size_t i) {
      const Lane b = filter_dot(Vec3<Lane>{Lane(shared.fx[i]), Lane(shared.fy[i]), Lane(shared.fz[i])}, r.dir);
      return filter_fma(b, b, Lane(shared.disc_bound[i])) >= Lane(0.f);
    };
    // Four spheres per branch: most groups are rejected by one test of all
    // four masks. Spheres still reach the exact test in index order (the tie rule).
    std::size_t k = 0;
    for (; k + 3 < count; k += 4) {
      const std::size_t i0 = index(k), i1 = index(k + 1), i2 = index(k + 2), i3 = index(k + 3);
      const MaskOf<Lane> m0 = maybe(i0), m1 = maybe(i1), m2 = maybe(i2), m3 = maybe(i3);
      if (!any((m0 || m1) || (m2 || m3))) continue;
      if (any(m0)) exact(i0);
      if (any(m1)) exact(i1);
      if (any(m2)) exact(i2);
      if (any(m3)) exact(i3);
    }
    for (; k < count; ++k)
      if (any(maybe(index(k)))) exact(index(k));
  }
}

/// Every sphere of the scene, in index order.
template <class Method, class Lane>
RAYPACK_HOT_INLINE void shared_origin_nearest(const detail::SceneView& s,
                                            const detail::SharedOriginSpheres& shared,
                                            const RayPacket<Lane>& r, HitPacket<Lane>& hit) {
  shared_origin_nearest<Method>(s, shared, r, hit, [](std::size_t k) { return k; }, s.sphere_count);
}

/// Lanes for which some sphere lies in [tmin, tmax); stops once every active
/// lane is blocked. Tests spheres index(0), ..., index(count - 1). Sphere
/// `skip` (-1: none) is not tested: the shading code passes the sphere a
/// shadow packet leaves (see scene_occluded).
template <class Method, class Lane, class Index>
inline MaskOf<Lane> brute_occluded(const detail::SceneView& s, const RayPacket<Lane>& r, Index index, std::size_t count,
                                 int32_t skip) {
  const MaskOf<Lane> inactive = lanes_not(active(r));
  MaskOf<Lane> blocked = no_lanes<Lane>();
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = index(k);
    if (int32_t(i) == skip) continue;
    Lane t = r.tmax;
    const MaskOf<Lane> m = Method::intersect(r, broadcast_sphere<Lane>(s, i), r.tmax, t);
    if (any(m) && occluded_epilog(m, inactive, blocked)) break;
  }
  return blocked;
}

/// Every sphere of the scene, in index order.
template <class Method, class Lane>
inline MaskOf<Lane> brute_occluded(const detail::SceneView& s, const RayPacket<Lane>& r, int32_t skip = -1) {
  return brute_occluded<Method>(s, r, [](std::size_t k) { return k; }, s.sphere_count, skip);
}

}  // namespace raypack::RAYPACK_ISA
