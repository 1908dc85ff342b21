// The stable method's t, refined in double where float cannot hold it: after
// the nearest hit of a stream packet is found (brute force or BVH alike),
// lanes whose hit is ill-conditioned in float get t from PreciseMethod's
// double steps on the same floats. Once per packet, not per sphere test.
// The renderer does not call it: an image uses t only through the sign of
// t + b in the normal (methods/stable.hpp), which the refinement cannot flip
// but at a tangent point, where the normal is the same either way.
#pragma once

#include "methods/precise.hpp"
#include "methods/sphere_lanes.hpp"
#include "packet.hpp"

namespace raypack::RAYPACK_ISA {

/// Which lanes of a hit are ill-conditioned in float:
/// - grazing rays: disc = r² - |perp|² cancels, and rounding moves t by some
///   r / sqrt(disc) ulps of t; refined when disc < r² / 64 (8 ulps and up);
/// - origins far from the sphere's centre relative to t (deep inside a large
///   sphere, near its far wall): f = o - c rounds by eps·|f|, |f| / t ulps of
///   t; refined when |f| > 8·t.
/// Origins just outside a sphere much larger than their distance to it
/// (0 <= c < r²/16: a ground sphere under the camera) are not: every ray is
/// grazing at that sphere's scale, the refinement would run for most of an
/// image, and the method `precise` is the one for such scenes.
template <class Lane>
inline MaskOf<Lane> needs_refinement(const RayPacket<Lane>& r, const SphereLanes<Lane>& s, const Lane& t,
                                     const MaskOf<Lane>& hit) {
  const Vec3<Lane> f = r.org - s.center;
  const Lane b = dot(f, r.dir);
  const Lane f2 = dot(f, f);
  const Lane c = f2 - s.radius2;
  const Vec3<Lane> perp = f - r.dir * b;
  const Lane disc = s.radius2 - dot(perp, perp);
  const MaskOf<Lane> grazing = disc * Lane(64.f) < s.radius2;
  const MaskOf<Lane> deep = f2 > Lane(64.f) * t * t;
  const MaskOf<Lane> near_outside = (c >= Lane(0.f)) && (c * Lane(16.f) < s.radius2);
  return hit && (grazing || deep) && lanes_not(near_outside);
}

/// Replaces t of the refined lanes by the double-precision root. The float
/// verdict (hit or miss, and which sphere) stands: where the double root
/// falls outside [tmin, tmax) or disappears (inputs the floats cannot decide)
/// the float t is kept, so intersect and occluded keep agreeing.
template <class Lane>
__attribute__((noinline)) void refine_lanes(const RayPacket<Lane>& r, const SphereLanes<Lane>& s,
                                            const MaskOf<Lane>& refine, Lane& t) {
  constexpr std::size_t W = kWidth<Lane>;
  alignas(64) float v[12][W], tv[W], todo[W];
  const Lane* src[12] = {&r.org.x, &r.org.y, &r.org.z, &r.dir.x,    &r.dir.y,    &r.dir.z,
                         &r.tmin,  &r.tmax,  &s.center.x, &s.center.y, &s.center.z, &s.radius};
  for (int k = 0; k < 12; ++k) store(*src[k], v[k]);
  store(t, tv);
  store(select(refine, Lane(1.f), Lane(0.f)), todo);
  for (std::size_t l = 0; l < W; ++l) {
    if (todo[l] == 0.f) continue;
    const RayPacket<float> rl = {{v[0][l], v[1][l], v[2][l]}, {v[3][l], v[4][l], v[5][l]}, v[6][l], v[7][l]};
    const float rad = v[11][l];
    const SphereLanes<float> sl = {{v[8][l], v[9][l], v[10][l]}, rad, rad * rad};
    float td = tv[l];
    if (PreciseMethod::intersect_exact(rl, sl, v[7][l], td)) tv[l] = td;
  }
  t = load<Lane>(tv);
}

/// The refinement for methods that ask for it (Method::kRefinesInDouble);
/// `spheres` are the hit lanes' spheres (hit_spheres), which the caller also
/// uses for the normals.
template <class Method, class Lane>
inline void refine_nearest(const RayPacket<Lane>& r, const SphereLanes<Lane>& spheres, const MaskOf<Lane>& hit_mask,
                           HitPacket<Lane>& hit) {
  if constexpr (Method::kRefinesInDouble) {
    const MaskOf<Lane> refine = needs_refinement(r, spheres, hit.t, hit_mask);
    if (any(refine)) refine_lanes(r, spheres, refine, hit.t);
  }
}

}  // namespace raypack::RAYPACK_ISA
