// The lesson's geometric solution: project the centre onto the ray
// (tca = L·D), get the squared distance d² = L·L - tca² of the centre to the
// ray, and the half chord thc = sqrt(r² - d²). d² still cancels for far spheres.
#pragma once

#include "../packet.hpp"
#include "naive.hpp"
#include "sphere_lanes.hpp"

namespace raypack::RAYPACK_ISA {

struct GeometricMethod {
  /// No shared-origin skip: this method's own float behaviour is what it is here to show.
  static constexpr bool kSharedOriginFilter = false;
  /// No double refinement of t after the nearest hit (refine.hpp).
  static constexpr bool kRefinesInDouble = false;
  /// Ray streams trace the unit-direction packet (stream_kernels.hpp).
  static constexpr bool kTracesCallerRay = false;

  template <class Lane>
  static MaskOf<Lane> intersect(const RayPacket<Lane>& r, const SphereLanes<Lane>& s,
                                const Lane& tmax, Lane& t) {
    const Vec3<Lane> l = s.center - r.org;
    const Lane tca = dot(l, r.dir);
    const Lane d2 = dot(l, l) - tca * tca;
    MaskOf<Lane> hit = d2 <= s.radius2;
    if (!any(hit)) return hit;

    using xsimd::sqrt;
    const Lane thc = sqrt(s.radius2 - d2);
    const Lane near_t = tca - thc;
    const Lane far_t = tca + thc;
    t = select(near_t >= r.tmin, near_t, far_t);
    return hit && (t >= r.tmin) && (t < tmax);
  }

  template <class Lane>
  static Vec3<Lane> normal(const RayPacket<Lane>& r, const SphereLanes<Lane>& s, const Lane& t) {
    return normal_from_hit_point(r, s, t);
  }
};

}  // namespace raypack::RAYPACK_ISA
