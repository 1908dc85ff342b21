// The stable method's t on ray streams, refined in double on the caller's
// own ray: after the nearest hit of a stream packet is found in float on the
// unit-direction packet (brute force or BVH alike), every hit lane's t is
// taken one Newton step in double on the caller's ray as given, or, where
// one step may not reach the root (grazing rays, origins near the surface,
// spheres over a thousand radii away), becomes PreciseMethod's double root
// on the caller packet (stream_packet.hpp); rounded once. Once per packet,
// not per sphere test.
// The float t of a stream ray errs by the float steps (a few ulps where f =
// o - c rounds: far spheres, far from the world origin; many near a surface)
// and by the direction's normalisation in float (an ulp, and many near
// tangency); the refined t by a few double ulps.
// The renderer does not call it: an image uses t only through the sign of
// t + b in the normal (methods/stable.hpp), which the refinement cannot flip
// but at a tangent point, where the normal is the same either way.
#pragma once

#include "methods/precise.hpp"
#include "methods/sphere_lanes.hpp"
#include "stream_packet.hpp"

namespace raypack::RAYPACK_ISA {

/// Hit lanes where one Newton step from the float t may not reach the root
/// to well below half an ulp, so the full double root is taken instead.
/// From t0 with error e, a step on g(t) = |f + t·d|² - r² leaves an error of
/// |d|·e² / (2·r·cos θ) (θ the angle of incidence), which stays below
/// 2^-30·t wherever the float t errs by a few ulps, cos θ >= 1/8 and the
/// hit is at most 1024 radii away. Near a surface (||f|² - r²| < r²/16) the
/// float t can err by far more (|f|² - r² cancels in float), so those lanes
/// take the full root too. `unit` is the unit packet, `t` its float t.
template <class Lane>
inline MaskOf<Lane> needs_full_root(const RayPacket<Lane>& unit, const SphereLanes<Lane>& s, const Lane& t) {
  using xsimd::abs;
  const Vec3<Lane> f = unit.org - s.center;
  const Lane b = dot(f, unit.dir);
  const Lane c = dot(f, f) - s.radius2;
  const Vec3<Lane> perp = f - unit.dir * b;
  const Lane disc = s.radius2 - dot(perp, perp);
  const MaskOf<Lane> grazing = disc * Lane(64.f) < s.radius2;
  const MaskOf<Lane> near_surface = abs(c) * Lane(16.f) < s.radius2;
  const MaskOf<Lane> far = t > Lane(1024.f) * s.radius;
  return grazing || near_surface || far;
}

/// One Newton step in double on the caller's ray (origin, direction `dir`
/// as given) from t0 in the caller's units: t0 - g / g' for g(t) = |f +
/// t·d|² - r². t0·d is exact in double, so the step's own rounding is a
/// few double ulps of what it removes.
template <class Lane>
inline Lane newton_step(const Vec3<Lane>& org, const Vec3<Lane>& dir, const SphereLanes<Lane>& s, const Lane& t0) {
  using D = DoubleOf<Lane>;
  constexpr std::size_t kParts = DoubleLanes<Lane>::kParts;
  D out[kParts];
  for (std::size_t part = 0; part < kParts; ++part) {
    const Vec3<D> d = PreciseMethod::double_parts(dir, part);
    const D t = double_part(t0, part);
    const D radius = double_part(s.radius, part);
    const Vec3<D> q = PreciseMethod::double_parts(org, part) - PreciseMethod::double_parts(s.center, part) + d * t;
    const D g = dot(q, q) - radius * radius;
    const D slope = dot(q, d);
    out[part] = t - g / (slope + slope);
  }
  return from_double_parts<Lane>(out);
}

/// The stable method's t on ray streams, refined in double on the caller's
/// own ray: `t` (the float t in the caller's units) of the hit lanes goes
/// one Newton step, or, where that may not suffice (needs_full_root),
/// becomes PreciseMethod's double root; both rounded once. The float
/// verdict (hit or miss, and which sphere) stands: where the refined t
/// falls outside the caller's range or disappears (inputs the floats
/// cannot decide) the float t is kept, so intersect and occluded keep
/// agreeing.
template <class Lane>
inline Lane refine_stream_t(const StreamPacket<Lane>& p, const SphereLanes<Lane>& spheres,
                            const MaskOf<Lane>& hit_mask, const Lane& unit_t, const Lane& t) {
  Lane refined = newton_step(p.unit.org, p.dir, spheres, t);
  const MaskOf<Lane> full = hit_mask && needs_full_root(p.unit, spheres, unit_t);
  if (any(full)) {
    const CallerPacket<Lane> exact = caller_packet(p);
    Lane root;
    const MaskOf<Lane> found = PreciseMethod::intersect_exact(exact.ray, spheres, exact.ray.tmax, root);
    refined = select(full, select(found, root * exact.scale, t), refined);
  }
  const MaskOf<Lane> keep = hit_mask && (refined >= p.tnear) && (refined <= p.tfar);
  return select(keep, refined, t);
}

}  // namespace raypack::RAYPACK_ISA
