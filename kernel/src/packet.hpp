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

/// The sphere every hit lane of the packet hit, or -1 if they hit different ones.
/// Ids are compared as integers (as floats they are denormals, which a
/// caller's denormals-are-zero mode would make all equal).
template <class Lane>
inline int32_t common_hit_id(const HitPacket<Lane>& hit, const MaskOf<Lane>& hit_mask) {
  if constexpr (std::is_same_v<Lane, float>) {
    return hit_mask ? bits_id(hit.id) : -1;
  } else {
    constexpr std::size_t W = kWidth<Lane>;
    alignas(64) float ids[W];
    store(select(hit_mask, hit.id, Lane(id_bits(-1))), ids);
    std::size_t k = 0;
    while (k < W && bits_id(ids[k]) < 0) ++k;  // the first hit lane (the caller saw one)
    if (k == W) return -1;
    const int32_t first = bits_id(ids[k]);
    using I = xsimd::batch<int32_t, typename Lane::arch_type>;
    // Misses take `first`, so only hit lanes can differ.
    const I lanes = xsimd::bitwise_cast<I>(select(hit_mask, hit.id, Lane(id_bits(first))));
    return all(lanes == I(first)) ? first : -1;
  }
}

}  // namespace raypack::RAYPACK_ISA
