// `stable` with the cancellation-prone part in double: f = O - C and every
// quantity derived from it (b, the perpendicular vector, c, the roots) are
// computed in double from the same float inputs and t is rounded once. This
// survives what no float formula does: a huge sphere seen from near its
// surface (f in float already rounds to ulp(r)) and spheres far from the world
// origin. A float perpendicular-distance test with a widened tolerance rejects
// clear misses first, so the double work runs only where a lane may hit.
#pragma once

#include "../packet.hpp"
#include "../shared_origin.hpp"
#include "sphere_lanes.hpp"

namespace raypack::RAYPACK_ISA {

struct PreciseMethod {
  /// The shared-origin sphere skip (intersect.hpp) is conservative for this method.
  static constexpr bool kSharedOriginFilter = true;
  /// Its t is already from double steps: no refinement after the nearest hit (refine.hpp).
  static constexpr bool kRefinesInDouble = false;
  /// Ray streams trace the caller's ray as given (direction times a power of
  /// two, stream_kernels.hpp) and round t correctly (precise_rounding.hpp).
  static constexpr bool kTracesCallerRay = true;

  /// The float prefilter is forced inline (as stable's test is): out of
  /// line, every shadow packet's test of every sphere would be a call.
  template <class Lane>
  RAYPACK_HOT_INLINE static MaskOf<Lane> intersect(const RayPacket<Lane>& r, const SphereLanes<Lane>& s,
                                                    const Lane& tmax, Lane& t) {
    // Conservative float prefilter on a·disc = (f·d)² - a·(|f|² - r²), a =
    // |d|² (stream rays reach this method with the caller's direction scaled
    // by a power of two, a in (1/2, 2]; camera rays have a = 1 to an ulp).
    // Its rounding error is below 2^-20·a·(|f|² + r²); a slack of 2^-18 of
    // that (plus a floor for denormals) keeps every lane the double test
    // accepts. Where |f|² could overflow it passes every lane.
    const Vec3<Lane> ff = r.org - s.center;
    const Lane fb = dot(ff, r.dir);
    const Lane f2 = dot(ff, ff);
    const Lane a = dot(r.dir, r.dir);
    const Lane slack = (f2 + xsimd::abs(s.radius2)) * Lane(kFilterSlack) + Lane(kFilterFloor);
    const MaskOf<Lane> maybe =
        (filter_fma(fb, fb, a * (slack - (f2 - s.radius2))) >= Lane(0.f)) || lanes_not(f2 < Lane(kFilterRange));
    if (!any(maybe)) return no_lanes<Lane>();
    return intersect_exact(r, s, tmax, t);
  }

  /// The shared-origin form (shared_origin_nearest): sphere i's
  /// double f, |f|² - r² and r² come from SharedOriginSpheres::precise, built
  /// with the operations the per-lane test runs, so t is the same bits.
  template <class Lane>
  static MaskOf<Lane> intersect_shared_origin(const RayPacket<Lane>& r, const SphereLanes<Lane>&,
                                              const detail::SharedOriginSpheres& shared, std::size_t i,
                                              const Lane& tmax, Lane& t) {
    using D = DoubleOf<Lane>;
    const double* row = shared.precise + i * detail::SharedOriginSpheres::kDoublesPerSphere;
    const Origin<D> o = {{D(row[0]), D(row[1]), D(row[2])}, D(row[3]), D(row[4])};
    return solve(r, tmax, t, [&](std::size_t) { return o; });
  }

  /// The double-precision test alone, for callers that already ran a
  /// conservative filter.
  template <class Lane>
  static MaskOf<Lane> intersect_exact(const RayPacket<Lane>& r, const SphereLanes<Lane>& s,
                                      const Lane& tmax, Lane& t) {
    return solve(r, tmax, t, [&](std::size_t part) { return origin_of(r, s, part); });
  }

  /// Unit outward normal from the double perpendicular vector and root:
  /// P - C = perp + (t + b/a)·d, |t + b/a| = sqrt(disc / a).
  template <class Lane>
  static Vec3<Lane> normal(const RayPacket<Lane>& r, const SphereLanes<Lane>& s, const Lane& t) {
    using D = DoubleOf<Lane>;
    constexpr std::size_t kParts = DoubleLanes<Lane>::kParts;
    D nx[kParts], ny[kParts], nz[kParts];
    for (std::size_t part = 0; part < kParts; ++part) {
      const Vec3<D> f = origin_of(r, s, part).f;
      const D radius = double_part(s.radius, part);
      const Vec3<D> d = double_parts(r.dir, part);
      const D inv_a = inverse_length2(dot(d, d));
      const D b = dot(f, d) * inv_a;
      const Vec3<D> perp = f - d * b;
      const D disc = radius * radius - dot(perp, perp);
      using xsimd::sqrt;
      const D root = sqrt(select(disc > D(0.0), disc, D(0.0)) * inv_a);  // |t + b/a|
      const D along = select(double_part(t, part) + b < D(0.0), negate(root), root);
      const Vec3<D> n = perp + d * along;
      const D len = sqrt(dot(n, n));
      nx[part] = n.x / len, ny[part] = n.y / len, nz[part] = n.z / len;
    }
    return {from_double_parts<Lane>(nx), from_double_parts<Lane>(ny), from_double_parts<Lane>(nz)};
  }

 public:
  /// 1 / a for a = |d|² in double: 2 - a where a is within 2^-20 of 1 (camera
  /// rays, normalised in float: the error (1 - a)² is below 2^-40 and renders
  /// keep their bits), the division elsewhere (stream rays as the caller gave
  /// them, scaled by a power of two: a in (1/2, 2]).
  template <class D>
  RAYPACK_HOT_INLINE static D inverse_length2(const D& a) {
    using xsimd::abs;
    const auto near_one = abs(D(1.0) - a) < D(0x1p-20);
    if (all(near_one)) return D(2.0) - a;  // no division for packets of unit rays
    return select(near_one, D(2.0) - a, D(1.0) / a);
  }

  /// What the double test needs from the origin and the sphere: f = o - c,
  /// the quadratic's constant term f2_r2 = |f|² - r², and r².
  template <class D>
  struct Origin {
    Vec3<D> f;
    D f2_r2, r2;
  };

  template <class Lane>
  static Vec3<DoubleOf<Lane>> double_parts(const Vec3<Lane>& v, std::size_t part) {
    return {double_part(v.x, part), double_part(v.y, part), double_part(v.z, part)};
  }

  /// The Origin of one part of the packet, per lane. f = o - c is exact or
  /// nearly so in double.
  template <class Lane>
  RAYPACK_HOT_INLINE static Origin<DoubleOf<Lane>> origin_of(const RayPacket<Lane>& r, const SphereLanes<Lane>& s,
                                                             std::size_t part) {
    using D = DoubleOf<Lane>;
    const Vec3<D> f = double_parts(r.org, part) - double_parts(s.center, part);
    const D radius = double_part(s.radius, part);
    const D r2 = radius * radius;
    return {f, dot(f, f) - r2, r2};
  }

  /// The stable method's steps in double, for each part of the packet, from
  /// `origin(part)`; t rounded once.
  template <class Lane, class OriginOf>
  RAYPACK_HOT_INLINE static MaskOf<Lane> solve(const RayPacket<Lane>& r, const Lane& tmax, Lane& t,
                                               const OriginOf& origin) {
    using D = DoubleOf<Lane>;
    constexpr std::size_t kParts = DoubleLanes<Lane>::kParts;
    D out[kParts];
    for (std::size_t part = 0; part < kParts; ++part) {
      const Origin<D> o = origin(part);
      const Vec3<D> d = double_parts(r.dir, part);
      const D a = dot(d, d);
      out[part] = roots(o, d, a, inverse_length2(a), double_part(r.tmin, part)).t;
    }
    t = from_double_parts<Lane>(out);
    return (t >= r.tmin) && (t < tmax);
  }

 public:
  /// The roots of one part and the steps that made them (precise_rounding.hpp
  /// bounds their error from these).
  template <class D>
  struct Roots {
    D b, disc, root, big, q, t0;
    D near_t, far_t;
    D t;  ///< the near root if it lies at or after t_lo, else the far one; NaN when disc < 0
  };

  /// d is the caller's direction (times a power of two) or a camera ray's
  /// float-normalised one: keep a = d·d, roots of a t² + 2 b t + c with
  /// b² - a c = a (r² - |perp|²), perp = f - d b / a; inv_a is 1/a (or an
  /// approximation of it, inverse_length2).
  template <class D>
  RAYPACK_HOT_INLINE static Roots<D> roots(const Origin<D>& o, const Vec3<D>& d, const D& a, const D& inv_a,
                                           const D& t_lo) {
    using xsimd::copysign;
    using xsimd::sqrt;
    Roots<D> x;
    x.b = dot(o.f, d);
    const Vec3<D> perp = o.f - d * (x.b * inv_a);
    x.disc = o.r2 - dot(perp, perp);
    x.root = sqrt(select(x.disc >= D(0.0), x.disc, D(0.0)) * a);
    x.big = negate(x.b + copysign(x.root, x.b));
    x.q = x.big * inv_a;
    x.t0 = o.f2_r2 / x.big;
    x.near_t = select(x.t0 < x.q, x.t0, x.q);
    x.far_t = select(x.t0 < x.q, x.q, x.t0);
    const D chosen = select(x.near_t >= t_lo, x.near_t, x.far_t);
    x.t = select(x.disc >= D(0.0), chosen, D(std::numeric_limits<double>::quiet_NaN()));
    return x;
  }
};

}  // namespace raypack::RAYPACK_ISA
