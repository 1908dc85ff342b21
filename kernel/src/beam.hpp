// A coherent packet as a beam (Wald, Boulos, Shirley, "Ray tracing
// deformable scenes using dynamic bounding volume hierarchies", 2007;
// Boulos et al., interval traversal): the packet's origins and reciprocal
// directions bounded by per-axis intervals, so that slab distances become
// interval products and one test tells whether some ray of the packet could
// enter a box. Conservative, never exact. The BVH's node test is in
// bvh/interval.hpp; brute force (shadow/parallel.hpp, the tile casters)
// culls a scene's spheres with the sphere test here.
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>

#include "packet.hpp"
#include "bvh/bvh.hpp"
#include "bvh/reduce.hpp"

namespace raypack::RAYPACK_ISA {

/// Lanes holding one bound of every child: 8 floats for the SIMD paths, a
/// plain float (looped) for the scalar one.
template <class Lane>
struct ChildLaneOf {
  using Type = float;
};
template <class A>
struct ChildLaneOf<xsimd::batch<float, A>> {
  using Type = xsimd::batch<float, xsimd::fma3<xsimd::avx2>>;
};
template <class Lane>
using ChildLane = typename ChildLaneOf<Lane>::Type;

/// The packet as a beam: origin and reciprocal-direction intervals over its
/// live lanes, the widening per axis, and its t range. The widening is the
/// method's margin times a bound on the distance from the origins to the
/// spheres: the root box's reach (`scale` is then the widening as t), or,
/// when `local`, each box's own reach, the greatest L1 distance from an
/// origin of the beam to a point of the box (`scale` is then t per unit of
/// reach): boxes near the origin get a margin as small as they are, however
/// far the scene extends.
struct Beam {
  float olo[3], ohi[3], ilo[3], ihi[3], scale[3];
  bool local;
  float tmin;
  bool coherent;  ///< every axis has one direction sign (else interval products lose all culling)
  // When coherent, per axis: the node row (BvhNode's lo_x, hi_x, lo_y, ...)
  // and origin bound giving the least entry and the greatest exit.
  uint32_t entry_row[3], exit_row[3];
  float entry_org[3], exit_org[3];
};

template <class Lane>
inline Beam make_beam(const Vec3<Lane>& org, const Vec3<Lane>& inv, const Vec3<Lane>& scale, bool local,
                      const Lane& tmin, const MaskOf<Lane>& live) {
  const Lane inf(std::numeric_limits<float>::infinity());
  Beam b;
  b.local = local;
  const Lane* o[3] = {&org.x, &org.y, &org.z};
  const Lane* v[3] = {&inv.x, &inv.y, &inv.z};
  const Lane* w[3] = {&scale.x, &scale.y, &scale.z};
  b.coherent = true;
  for (int k = 0; k < 3; ++k) {
    b.olo[k] = reduce_min(select(live, *o[k], inf));
    b.ohi[k] = reduce_max(select(live, *o[k], -inf));
    b.ilo[k] = reduce_min(select(live, *v[k], inf));
    b.ihi[k] = reduce_max(select(live, *v[k], -inf));
    b.scale[k] = reduce_max(select(live, *w[k], -inf));
    b.coherent = b.coherent && (b.ilo[k] > 0.f || b.ihi[k] < 0.f);
    const bool up = b.ilo[k] > 0.f;
    b.entry_row[k] = uint32_t(2 * k) + (up ? 0u : 1u), b.exit_row[k] = uint32_t(2 * k) + (up ? 1u : 0u);
    b.entry_org[k] = up ? b.ohi[k] : b.olo[k], b.exit_org[k] = up ? b.olo[k] : b.ohi[k];
  }
  b.tmin = reduce_min(select(live, tmin, inf));
  return b;
}

/// Bits of the spheres [first, first + count) of SoA rows (a leaf's, or a
/// run of the scene's) whose box some ray of the beam may enter within
/// [tmin, tlimit]: beam_children for one-sphere boxes, 8 spheres at a time
/// (a leaf holds at most 8; the rows' padding covers the loads past the
/// end), so a packet runs its per-lane test only on the spheres its beam can
/// reach. The box is c ± r
/// moved out by 2^-22 of its own magnitude, over one float step beyond the
/// rounded c ± r, so it holds the exact sphere as the build's boxes do
/// (under flush-to-zero a bound within 2^-126 of zero can fall short by
/// that much, which the beam's widening, at least 2^-16 of the box's
/// reach, covers); the widening then covers each method's reach past the
/// surface. The scalar path (a one-ray beam) tests every sphere itself.
template <class Lane>
RAYPACK_HOT_INLINE uint32_t beam_spheres(const Beam& b, const float* cx, const float* cy, const float* cz,
                                         const float* radius_row, uint32_t first, uint32_t count, float tlimit) {
  if constexpr (kWidth<Lane> == 1) {
    return (1u << count) - 1u;
  } else {
    using C = ChildLane<Lane>;
    constexpr uint32_t CW = uint32_t(kWidth<C>);
    using xsimd::abs;
    using xsimd::fnma;
    using xsimd::max;
    using xsimd::min;
    auto chunk = [&](uint32_t at) __attribute__((always_inline)) {
      const C grow(0x1p-22f);
      const C radius = load<C>(radius_row + at);
      const float* centre[3] = {cx + at, cy + at, cz + at};
      C entry_t[3], exit_t[3], reach(b.local ? 0.f : 1.f);
      for (int k = 0; k < 3; ++k) {
        const C mid = load<C>(centre[k]);
        const C lo = mid - radius, hi = mid + radius;
        const C wlo = fnma(abs(lo), grow, lo), whi = xsimd::fma(abs(hi), grow, hi);
        const bool up = (b.entry_row[k] & 1u) == 0u;  // entry at the lo plane (make_beam)
        const C entry = (up ? wlo : whi) - C(b.entry_org[k]);
        const C exit = (up ? whi : wlo) - C(b.exit_org[k]);
        const C ilo(b.ilo[k]), ihi(b.ihi[k]);
        entry_t[k] = min(entry * ilo, entry * ihi), exit_t[k] = max(exit * ilo, exit * ihi);
        if (b.local) reach = reach + max(whi - C(b.olo[k]), C(b.ohi[k]) - wlo);
      }
      C tnear(b.tmin), tfar(tlimit);
      for (int k = 0; k < 3; ++k) {
        const C widen = reach * C(b.scale[k]);
        tnear = max(tnear, entry_t[k] - widen);
        tfar = min(tfar, exit_t[k] + widen);
      }
      return mask_bits(tnear <= tfar);
    };
    uint32_t bits = chunk(first);
    for (uint32_t c = CW; c < count; c += CW) bits |= chunk(first + c) << c;  // leaves past 8 spheres
    return bits & ((1u << count) - 1u);
  }
}

/// Calls visit(i) for the spheres i of [first, first + count) that
/// beam_spheres keeps, in increasing order, until visit returns true; returns
/// whether it did. The one loop over the spheres a beam reaches (BVH leaves,
/// a scene's runs).
template <class Lane, class Visit>
RAYPACK_HOT_INLINE bool beam_spheres_until(const Beam& b, const float* cx, const float* cy, const float* cz,
                                           const float* radius_row, uint32_t first, uint32_t count, float tlimit,
                                           Visit&& visit) {
  for (uint32_t bits = beam_spheres<Lane>(b, cx, cy, cz, radius_row, first, count, tlimit); bits != 0;
       bits &= bits - 1)
    if (visit(first + uint32_t(__builtin_ctz(bits)))) return true;
  return false;
}

/// beam_spheres_until over every sphere of SoA rows [0, count), in runs of a
/// leaf's size.
template <class Lane, class Visit>
RAYPACK_HOT_INLINE bool beam_spheres_until(const Beam& b, const float* cx, const float* cy, const float* cz,
                                           const float* radius_row, std::size_t count, float tlimit, Visit&& visit) {
  constexpr uint32_t kRun = uint32_t(detail::kBvhMaxLeaf);
  for (uint32_t first = 0; first < count; first += kRun)
    if (beam_spheres_until<Lane>(b, cx, cy, cz, radius_row, first, uint32_t(std::min<std::size_t>(kRun, count - first)),
                                 tlimit, visit))
      return true;
  return false;
}

}  // namespace raypack::RAYPACK_ISA
