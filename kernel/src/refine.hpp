// The stable method's t on ray streams, refined in double: after the nearest
// hit of a stream packet is found in float on the unit-direction packet
// (brute force or BVH alike), every hit lane's t becomes PreciseMethod's
// double root of the same sphere on the caller's own ray (the caller packet
// of stream_kernels.hpp: the caller's direction times a power of two, no
// float normalisation), rounded once. Once per packet, not per sphere test.
// The float t of a stream ray errs by the float steps (a few ulps where f =
// o - c rounds: far spheres, far from the world origin) and by the
// direction's normalisation in float (an ulp, and many near tangency); the
// double root by a few double ulps.
// The renderer does not call it: an image uses t only through the sign of
// t + b in the normal (methods/stable.hpp), which the refinement cannot flip
// but at a tangent point, where the normal is the same either way.
#pragma once

#include "methods/precise.hpp"
#include "methods/sphere_lanes.hpp"
#include "packet.hpp"

namespace raypack::RAYPACK_ISA {

/// For methods that ask for it (Method::kRefinesInDouble): t (in the caller
/// packet's units) of the hit lanes replaced by the double root on `caller`.
/// `spheres` are the hit lanes' spheres (hit_spheres), which the caller also
/// uses for the normals. The float verdict (hit or miss, and which sphere)
/// stands: where the double root falls outside [tmin, tmax) or disappears
/// (inputs the floats cannot decide) the float t is kept, so intersect and
/// occluded keep agreeing.
template <class Method, class Lane>
inline void refine_nearest(const RayPacket<Lane>& caller, const SphereLanes<Lane>& spheres,
                           const MaskOf<Lane>& hit_mask, Lane& t) {
  if constexpr (Method::kRefinesInDouble) {
    Lane refined = t;
    const MaskOf<Lane> root = PreciseMethod::intersect_exact(caller, spheres, caller.tmax, refined);
    t = select(hit_mask && root, refined, t);
  }
}

}  // namespace raypack::RAYPACK_ISA
