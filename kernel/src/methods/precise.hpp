// `stable` with the cancellation-prone part in double: f = O - C and every
// quantity derived from it (b, the perpendicular vector, c, the roots) are
// computed in double from the same float inputs and t is rounded once. This
// survives what no float formula does: a huge sphere seen from near its
// surface (f in float already rounds to ulp(r)) and spheres far from the world
// origin. A float perpendicular-distance test with a widened tolerance rejects
// clear misses first, so the double work runs only where a lane may hit.
#pragma once

#include "../packet.hpp"
#include "sphere_lanes.hpp"

namespace raypack::RAYPACK_ISA {

struct PreciseMethod {
  /// The shared-origin sphere skip (intersect.hpp) is conservative for this method.
  static constexpr bool kSharedOriginFilter = true;
  /// Its t is already from double steps: no refinement after the nearest hit (refine.hpp).
  static constexpr bool kRefinesInDouble = false;

  /// The float prefilter is forced inline (as stable's test is): out of
  /// line, every shadow packet's test of every sphere was a call.
  template <class Lane>
  RAYPACK_HOT_INLINE static MaskOf<Lane> intersect(const RayPacket<Lane>& r, const SphereLanes<Lane>& s,
                                                    const Lane& tmax, Lane& t) {
    // Conservative float prefilter: the float discriminant's rounding error is
    // below 2^-18·(|f|² + r²) (plus a floor for denormals); only lanes beyond
    // that are sure misses. Where |f|² could overflow it passes every lane.
    const Vec3<Lane> ff = r.org - s.center;
    const Lane fb = dot(ff, r.dir);
    const Vec3<Lane> fperp = ff - r.dir * fb;
    const Lane f2 = dot(ff, ff);
    const Lane slack = (f2 + xsimd::abs(s.radius2)) * Lane(kFilterSlack) + Lane(kFilterFloor);
    const MaskOf<Lane> maybe = (s.radius2 - dot(fperp, fperp) >= -slack) || lanes_not(f2 < Lane(kFilterRange));
    if (!any(maybe)) return no_lanes<Lane>();
    return intersect_exact(r, s, tmax, t);
  }

  /// The shared-origin form (intersect_nearest_shared_origin): the float f
  /// and |f|² are not used, the double test makes its own.
  template <class Lane>
  static MaskOf<Lane> intersect_exact(const RayPacket<Lane>& r, const SphereLanes<Lane>& s, const Vec3<Lane>&,
                                      const Lane&, const Lane& tmax, Lane& t) {
    return intersect_exact(r, s, tmax, t);
  }

  /// The double-precision test alone, for callers that already ran a
  /// conservative filter (intersect_nearest_shared_origin).
  template <class Lane>
  static MaskOf<Lane> intersect_exact(const RayPacket<Lane>& r, const SphereLanes<Lane>& s,
                                      const Lane& tmax, Lane& t) {
    constexpr std::size_t W = kWidth<Lane>;
    alignas(64) float ox[W], oy[W], oz[W], dx[W], dy[W], dz[W], tmin[W], out[W];
    store(r.org.x, ox), store(r.org.y, oy), store(r.org.z, oz);
    store(r.dir.x, dx), store(r.dir.y, dy), store(r.dir.z, dz);
    store(r.tmin, tmin);
    alignas(64) float cx[W], cy[W], cz[W], rad[W];
    store(s.center.x, cx), store(s.center.y, cy), store(s.center.z, cz), store(s.radius, rad);

    using D = typename DoubleLanes<Lane>::Type;
    constexpr std::size_t kPart = W / DoubleLanes<Lane>::kParts;
    for (std::size_t p = 0; p < W; p += kPart) {
      const Vec3<D> o = {load_as_double<D>(ox + p), load_as_double<D>(oy + p), load_as_double<D>(oz + p)};
      const Vec3<D> d = {load_as_double<D>(dx + p), load_as_double<D>(dy + p), load_as_double<D>(dz + p)};
      const Vec3<D> c = {load_as_double<D>(cx + p), load_as_double<D>(cy + p), load_as_double<D>(cz + p)};
      const D radius = load_as_double<D>(rad + p);
      const D t_lo = load_as_double<D>(tmin + p);
      // The stable method's steps, in double (f = o - c is exact or nearly so).
      // The float direction is unit only to a few 2^-24, which alone moves t
      // by an ulp: keep a = d·d, roots of a t² + 2 b t + c with
      // b² - a c = a (r² - |perp|²), perp = f - d b / a. Directions reach the
      // kernels normalised, so 1/a = 2 - a to (1 - a)² < 2^-40: no division.
      const Vec3<D> f = o - c;
      const D a = dot(d, d);
      const D inv_a = D(2.0) - a;
      const D b = dot(f, d);
      const Vec3<D> perp = f - d * (b * inv_a);
      const D disc = radius * radius - dot(perp, perp);
      using xsimd::copysign;
      using xsimd::sqrt;
      const D root = sqrt(select(disc >= D(0.0), disc, D(0.0)) * a);
      const D big = negate(b + copysign(root, b));
      const D q = big * inv_a;
      const D t0 = (dot(f, f) - radius * radius) / big;
      const D near_t = select(t0 < q, t0, q);
      const D far_t = select(t0 < q, q, t0);
      const D chosen = select(near_t >= t_lo, near_t, far_t);
      const D nan(std::numeric_limits<double>::quiet_NaN());
      store_as_float(select(disc >= D(0.0), chosen, nan), out + p);
    }
    t = load<Lane>(out);
    return (t >= r.tmin) && (t < tmax);
  }

  /// Unit outward normal from the double perpendicular vector and root.
  template <class Lane>
  static Vec3<Lane> normal(const RayPacket<Lane>& r, const SphereLanes<Lane>& s, const Lane& t) {
    constexpr std::size_t W = kWidth<Lane>;
    alignas(64) float ox[W], oy[W], oz[W], dx[W], dy[W], dz[W], th[W], cx[W], cy[W], cz[W], rad[W];
    alignas(64) float nx[W], ny[W], nz[W];
    store(r.org.x, ox), store(r.org.y, oy), store(r.org.z, oz);
    store(r.dir.x, dx), store(r.dir.y, dy), store(r.dir.z, dz), store(t, th);
    store(s.center.x, cx), store(s.center.y, cy), store(s.center.z, cz), store(s.radius, rad);
    using D = typename DoubleLanes<Lane>::Type;
    constexpr std::size_t kPart = W / DoubleLanes<Lane>::kParts;
    for (std::size_t p = 0; p < W; p += kPart) {
      const Vec3<D> o = {load_as_double<D>(ox + p), load_as_double<D>(oy + p), load_as_double<D>(oz + p)};
      const Vec3<D> d = {load_as_double<D>(dx + p), load_as_double<D>(dy + p), load_as_double<D>(dz + p)};
      const Vec3<D> c = {load_as_double<D>(cx + p), load_as_double<D>(cy + p), load_as_double<D>(cz + p)};
      const D radius = load_as_double<D>(rad + p);
      const Vec3<D> f = o - c;
      const D inv_a = D(2.0) - dot(d, d);  // 1 / |d|², as in intersect
      const D b = dot(f, d) * inv_a;
      const Vec3<D> perp = f - d * b;
      const D disc = radius * radius - dot(perp, perp);
      using xsimd::sqrt;
      const D root = sqrt(select(disc > D(0.0), disc, D(0.0)) * inv_a);
      const D along = select(load_as_double<D>(th + p) + b < D(0.0), negate(root), root);
      const Vec3<D> n = perp + d * along;
      const D len = sqrt(dot(n, n));
      store_as_float(n.x / len, nx + p), store_as_float(n.y / len, ny + p), store_as_float(n.z / len, nz + p);
    }
    return {load<Lane>(nx), load<Lane>(ny), load<Lane>(nz)};
  }
};

}  // namespace raypack::RAYPACK_ISA
