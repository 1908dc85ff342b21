// Ray and hit packets: Width rays in structure-of-arrays form, one per lane.
#pragma once

#include <limits>

#include "lanes.hpp"

namespace raypack::RAYPACK_ISA {

/// Rays of one packet. The kernels assume unit directions (camera rays are
/// normalised where they are made, stream rays where they are cut into
/// packets). A lane is inactive when tmin = +inf and tmax = -inf: no t passes.
template <class Lane>
struct RayPacket {
  Vec3<Lane> org, dir;
  Lane tmin, tmax;
};

/// Nearest hits: t, and the sphere index as int32 bits (-1: miss).
template <class Lane>
struct HitPacket {
  Lane t;
  Lane id;
};

template <class Lane>
inline MaskOf<Lane> active(const RayPacket<Lane>& r) {
  return r.tmin <= r.tmax;
}

template <class Lane>
inline MaskOf<Lane> is_hit(const HitPacket<Lane>& h) {
  // -1 as int32 bits is a NaN pattern; any valid id is a non-negative integer
  // pattern, i.e. a non-negative float or denormal: compare the bits' sign.
  return h.id >= Lane(0.f);
}

}  // namespace raypack::RAYPACK_ISA
