// Any hit of a packet of parallel rays by brute force: the shadow rays of a
// packet towards one distant light share their direction, so the packet is a
// beam (an origin box swept along one direction). The beam culls the scene's
// spheres 8 at a time with the beam's sphere test (beam.hpp), and
// only the spheres it can reach get the method's per-lane test. Scenes of
// fewer than kParallelCullMin spheres (the default scene's 7) keep the
// per-lane loop, which costs less there.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "../hit_epilog.hpp"
#include "../beam.hpp"
#include "../bvh/margin.hpp"
#include "../intersect.hpp"

namespace raypack::RAYPACK_ISA {

/// The beam of rays along `dir` from anywhere in the box [olo, ohi], from
/// t = tmin on. The widening is the BVH's (box_frame in bvh/traverse.hpp):
/// each sphere's box is widened by the method's margin times its own reach
/// from the origin box (beam_spheres), as t along each axis.
template <class Method>
inline Beam parallel_beam_of_box(const float (&olo)[3], const float (&ohi)[3], const float (&dir)[3], float tmin) {
  Beam b;
  b.coherent = true;
  b.local = true;
  for (int k = 0; k < 3; ++k) {
    b.olo[k] = olo[k], b.ohi[k] = ohi[k];
    // box_frame's reciprocal: a zero component becomes ±1e12.
    const float mag = std::max(std::fabs(dir[k]), 1e-12f);
    b.ilo[k] = b.ihi[k] = dir[k] < 0.f ? -(1.f / mag) : 1.f / mag;
    b.scale[k] = BvhMargin<Method>::kRelative * (1.f + 0x1p-10f) * std::fabs(b.ilo[k]);
    const bool up = b.ilo[k] > 0.f;
    b.entry_row[k] = uint32_t(2 * k) + (up ? 0u : 1u), b.exit_row[k] = uint32_t(2 * k) + (up ? 1u : 0u);
    b.entry_org[k] = up ? b.ohi[k] : b.olo[k], b.exit_org[k] = up ? b.olo[k] : b.ohi[k];
  }
  b.tmin = tmin;
  return b;
}

/// The beam of packet `r`, every ray along `dir`, over its live lanes.
template <class Method, class Lane>
inline Beam parallel_beam(const RayPacket<Lane>& r, const float (&dir)[3], const MaskOf<Lane>& live) {
  const Lane inf(std::numeric_limits<float>::infinity());
  const Lane* o[3] = {&r.org.x, &r.org.y, &r.org.z};
  float olo[3], ohi[3];
  for (int k = 0; k < 3; ++k) {
    olo[k] = reduce_min(select(live, *o[k], inf));
    ohi[k] = reduce_max(select(live, *o[k], -inf));
  }
  return parallel_beam_of_box<Method>(olo, ohi, dir, reduce_min(select(live, r.tmin, inf)));
}

/// Scenes with fewer spheres keep brute_occluded.
inline constexpr std::size_t kParallelCullMin = 24;

/// brute_occluded for a packet whose rays all go along `dir` (the same floats
/// in every lane), same contract and same answer. The scalar path, one ray a
/// packet, keeps brute_occluded.
template <class Method, class Lane>
inline MaskOf<Lane> parallel_occluded(const detail::SceneView& s, const RayPacket<Lane>& r, const float (&dir)[3],
                                      int32_t skip = -1) {
  if constexpr (kWidth<Lane> == 1) {
    return brute_occluded<Method>(s, r, skip);
  } else {
    // A few spheres are cheaper tested lane by lane than culled: building
    // and testing the beam costs about as much as 8 to 12 per-lane tests.
    if (s.box_lo == nullptr || s.sphere_count < kParallelCullMin) return brute_occluded<Method>(s, r, skip);
    const MaskOf<Lane> live = active(r);
    const MaskOf<Lane> inactive = lanes_not(live);
    MaskOf<Lane> blocked = no_lanes<Lane>();
    if (!any(live)) return blocked;
    const Beam beam = parallel_beam<Method>(r, dir, live);
    const float tlimit = reduce_max(select(live, r.tmax, Lane(-std::numeric_limits<float>::infinity())));
    beam_spheres_until<Lane>(beam, s.cx, s.cy, s.cz, s.radius, s.sphere_count, tlimit, [&](uint32_t i) {
      if (int32_t(i) == skip) return false;
      Lane t = r.tmax;
      const MaskOf<Lane> m = Method::intersect(r, broadcast_sphere<Lane>(s, i), r.tmax, t);
      return any(m) && occluded_epilog(m, inactive, blocked);
    });
    return blocked;
  }
}

}  // namespace raypack::RAYPACK_ISA
