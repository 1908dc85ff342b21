// Nearest-hit and any-hit of a ray packet against every sphere (brute force),
// templated on the intersection method and the lane type.
#pragma once

#include "methods/sphere_lanes.hpp"
#include "packet.hpp"

namespace raypack::RAYPACK_ISA {

/// Initial hit record: no sphere, t bounded by the ray's (exclusive) tmax.
template <class Lane>
inline HitPacket<Lane> no_hit(const RayPacket<Lane>& r) {
  return {r.tmax, Lane(id_bits(-1))};
}

/// Spheres are tested in index order with a strict t < best test, so among
/// equal t the lowest index wins; any other traversal must keep that rule.
template <class Method, class Lane>
inline void intersect_nearest(const detail::SceneView& s, const RayPacket<Lane>& r,
                              HitPacket<Lane>& hit) {
  for (std::size_t i = 0; i < s.sphere_count; ++i) {
    Lane t;
    const MaskOf<Lane> m = Method::intersect(r, broadcast_sphere<Lane>(s, i), hit.t, t);
    if (any(m)) {
      hit.t = select(m, t, hit.t);
      hit.id = select(m, Lane(id_bits(int32_t(i))), hit.id);
    }
  }
}

/// Lanes for which some sphere lies in [tmin, tmax); stops once every active
/// lane is blocked.
template <class Method, class Lane>
inline MaskOf<Lane> occluded_any(const detail::SceneView& s, const RayPacket<Lane>& r) {
  const MaskOf<Lane> inactive = !active(r);
  MaskOf<Lane> blocked = inactive && !inactive;  // all false, for either lane type
  for (std::size_t i = 0; i < s.sphere_count; ++i) {
    Lane t;
    const MaskOf<Lane> m = Method::intersect(r, broadcast_sphere<Lane>(s, i), r.tmax, t);
    if (any(m)) {
      blocked = blocked || m;
      if (all(blocked || inactive)) break;
    }
  }
  return blocked;
}

}  // namespace raypack::RAYPACK_ISA
