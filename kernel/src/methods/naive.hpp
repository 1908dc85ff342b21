// The textbook quadratic: a t² + b t + c = 0 with disc = b² - 4ac and the
// plain roots (-b ± sqrt(disc)) / 2a. Kept to show where float precision breaks:
// c = |f|² - r² loses r once the sphere is ~4096 radii away, and -b + sqrt(disc)
// cancels for the far root.
#pragma once

#include "../packet.hpp"
#include "sphere_lanes.hpp"

namespace raypack::RAYPACK_ISA {

/// Normal as the textbook computes it: normalize(o + t·d - c). When these
/// methods accept a sphere far smaller than its distance (c = |f|² - r² has
/// lost r²), the computed hit point can be the centre itself; the normal is
/// then -d, facing the ray, instead of 0/0.
template <class Lane>
inline Vec3<Lane> normal_from_hit_point(const RayPacket<Lane>& r, const SphereLanes<Lane>& s,
                                        const Lane& t) {
  using xsimd::sqrt;
  const Vec3<Lane> n = (r.org + r.dir * t) - s.center;
  const Lane len = sqrt(dot(n, n));
  const MaskOf<Lane> degenerate = lanes_not(len > Lane(0.f));
  const Lane safe = select(degenerate, Lane(1.f), len);
  return select(degenerate, Vec3<Lane>{negate(r.dir.x), negate(r.dir.y), negate(r.dir.z)},
                Vec3<Lane>{n.x / safe, n.y / safe, n.z / safe});
}

struct NaiveMethod {
  /// No shared-origin skip: this method's own float behaviour is what it is here to show.
  static constexpr bool kSharedOriginFilter = false;
  /// No double refinement of t after the nearest hit (refine.hpp).
  static constexpr bool kRefinesInDouble = false;
  /// Ray streams trace the unit-direction packet (stream_kernels.hpp).
  static constexpr bool kTracesCallerRay = false;

  template <class Lane>
  static MaskOf<Lane> intersect(const RayPacket<Lane>& r, const SphereLanes<Lane>& s,
                                const Lane& tmax, Lane& t) {
    const Vec3<Lane> f = r.org - s.center;
    const Lane a = dot(r.dir, r.dir);
    const Lane b = Lane(2.f) * dot(f, r.dir);
    const Lane c = dot(f, f) - s.radius2;
    const Lane disc = b * b - Lane(4.f) * a * c;
    MaskOf<Lane> hit = disc >= Lane(0.f);
    if (!any(hit)) return hit;

    using xsimd::sqrt;
    const Lane root = sqrt(disc);
    const Lane two_a = Lane(2.f) * a;
    const Lane near_t = (negate(b) - root) / two_a;
    const Lane far_t = (negate(b) + root) / two_a;
    t = select(near_t >= r.tmin, near_t, far_t);
    return hit && (t >= r.tmin) && (t < tmax);
  }

  template <class Lane>
  static Vec3<Lane> normal(const RayPacket<Lane>& r, const SphereLanes<Lane>& s, const Lane& t) {
    return normal_from_hit_point(r, s, t);
  }
};

}  // namespace raypack::RAYPACK_ISA
