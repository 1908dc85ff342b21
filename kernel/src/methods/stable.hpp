// The default method: Haines, Günther and Akenine-Möller, "Precision
// Improvements for Ray/Sphere Intersection", Ray Tracing Gems ch. 7.
//
// The discriminant comes from the perpendicular distance of the centre to the
// ray, r² - |f - (f·d)d|², which has no catastrophic cancellation when the
// sphere is small and far away; the roots use the stable form
// q = -(b + sign(b)·sqrt(disc)), t0 = c/q, t1 = q (unit d, so a = 1).
#pragma once

#include "../packet.hpp"
#include "../shared_origin.hpp"
#include "sphere_lanes.hpp"

namespace raypack::RAYPACK_ISA {

struct StableMethod {
  /// The shared-origin sphere skip (intersect.hpp) is conservative for this method.
  static constexpr bool kSharedOriginFilter = true;
  /// Ray streams refine the t of its hits in double on the caller's ray
  /// (refine.hpp, after the nearest hit in stream_kernels.hpp).
  static constexpr bool kRefinesInDouble = true;
  /// Ray streams trace the unit-direction packet (stream_kernels.hpp).
  static constexpr bool kTracesCallerRay = false;

  /// Lanes whose ray hits the sphere at some t in [r.tmin, tmax); t gets that
  /// nearest such root (the far root when the near one lies before tmin).
  template <class Lane>
  RAYPACK_HOT_INLINE static MaskOf<Lane> intersect(const RayPacket<Lane>& r, const SphereLanes<Lane>& s,
                                                    const Lane& tmax, Lane& t) {
    // f from centre to origin; b = f·d is the (negated) distance to the foot
    // point. Both, and |f|², are the exact test's own values (no fused
    // operations), computed once for the filter and the test.
    const Vec3<Lane> f = r.org - s.center;
    const Lane b = dot(f, r.dir);
    const Lane f2 = dot(f, f);
    // Cheap conservative rejection first: r² - (|f|² - b²) is the same
    // discriminant with cancellation, off by a few ulps of |f|² + r² (and by
    // (|d|² - 1)·b² = O(eps)·|f|²); a slack of 2^-18 of that (at least
    // 2^-100, for denormal inputs) covers both and the FMA rounding, so no
    // lane the exact test below accepts is rejected. Where |f|² could
    // overflow (>= 2^100) the filter passes and the exact test decides.
    const Lane slack = filter_fma(f2 + s.radius2, Lane(kFilterSlack), Lane(kFilterFloor));
    const MaskOf<Lane> maybe =
        (filter_fma(b, b, slack - (f2 - s.radius2)) >= Lane(0.f)) || lanes_not(f2 < Lane(kFilterRange));
    if (!any(maybe)) return no_lanes<Lane>();
    return exact(r, s, f, b, f2, tmax, t);
  }

  /// The exact test alone, for rays sharing one origin whose caller already
  /// ran a conservative filter (shared_origin_nearest), from
  /// f = o - c and |f|² of sphere i computed once with the same float
  /// operations (SharedOriginSpheres). No fused operations, so every path
  /// agrees bit for bit.
  template <class Lane>
  static MaskOf<Lane> intersect_shared_origin(const RayPacket<Lane>& r, const SphereLanes<Lane>& s,
                                              const detail::SharedOriginSpheres& shared, std::size_t i,
                                              const Lane& tmax, Lane& t) {
    const Vec3<Lane> f = {Lane(shared.fx[i]), Lane(shared.fy[i]), Lane(shared.fz[i])};
    return exact(r, s, f, dot(f, r.dir), Lane(shared.f2[i]), tmax, t);
  }

 private:
  /// The test from f = o - c, b = f·d and |f|².
  template <class Lane>
  RAYPACK_HOT_INLINE static MaskOf<Lane> exact(const RayPacket<Lane>& r, const SphereLanes<Lane>& s,
                                               const Vec3<Lane>& f, const Lane& b, const Lane& f2,
                                               const Lane& tmax, Lane& t) {
    const Vec3<Lane> perp = f - r.dir * b;
    const Lane disc = s.radius2 - dot(perp, perp);
    MaskOf<Lane> hit = disc >= Lane(0.f);
    if (!any(hit)) return hit;

    // Stable roots: no -b + sqrt(disc) subtraction of nearly equal numbers.
    using xsimd::copysign;
    using xsimd::sqrt;
    const Lane c = f2 - s.radius2;
    const Lane q = negate(b + copysign(sqrt(disc), b));
    const Lane t0 = c / q;
    const Lane near_t = select(t0 < q, t0, q);
    const Lane far_t = select(t0 < q, q, t0);
    t = select(near_t >= r.tmin, near_t, far_t);
    return hit && (t >= r.tmin) && (t < tmax);
  }

 public:
  /// Unit outward normal at the hit t, from P - C = f + t·d. With the stable
  /// root that is as accurate as the perpendicular form perp + (t + b)·d it
  /// equals in exact arithmetic (the accuracy harness gives the same normal
  /// errors on every case, p99 3.0e-6 rad near surfaces), more accurate than
  /// perp ± sqrt(disc)·d (1.2e-5: the second sqrt does not match the t
  /// reported), and the cheapest: no second dot product or sqrt. Unlike the
  /// textbook o + t·d - c it never subtracts two far-from-origin points.
  /// Where f + t·d cancels to nothing (an origin some 2^24 radii away,
  /// straight at the centre) and comes out shorter than r/2, the lane takes
  /// the perpendicular vector and ±sqrt(disc) instead.
  template <class Lane>
  static Vec3<Lane> normal(const RayPacket<Lane>& r, const SphereLanes<Lane>& s, const Lane& t) {
    using xsimd::sqrt;
    const Vec3<Lane> f = r.org - s.center;
    Vec3<Lane> n = f + r.dir * t;
    Lane len2 = dot(n, n);
    // Lanes that missed (t = inf) give inf or NaN here and never take it.
    const MaskOf<Lane> short_n = len2 < s.radius2 * Lane(0.25f);
    if (any(short_n)) {
      const Lane b = dot(f, r.dir);
      const Vec3<Lane> perp = f - r.dir * b;
      const Lane disc = s.radius2 - dot(perp, perp);
      const Lane root = sqrt(select(disc > Lane(0.f), disc, Lane(0.f)));
      n = select(short_n, perp + r.dir * select(t + b < Lane(0.f), negate(root), root), n);
      len2 = dot(n, n);
    }
    const Lane inv_len = Lane(1.f) / sqrt(len2);  // one division, not three
    return {n.x * inv_len, n.y * inv_len, n.z * inv_len};
  }
};

}  // namespace raypack::RAYPACK_ISA
