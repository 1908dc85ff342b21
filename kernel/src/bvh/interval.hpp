// Interval culling of a coherent packet against all 8 child boxes of a node
// at once (Wald, Boulos, Shirley, "Ray tracing deformable scenes using
// dynamic bounding volume hierarchies", 2007; Boulos et al., interval
// traversal): the packet's origins and reciprocal directions are bounded by
// per-axis intervals, slab distances become interval products, and a child
// is entered if some ray of that beam could enter it. One 8-wide test per
// node serves the whole packet; it is conservative, never exact.
#pragma once

#include <cstddef>
#include <limits>

#include "../packet.hpp"
#include "bvh.hpp"
#include "reduce.hpp"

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

/// Bit c set where lane c of the mask is set.
inline uint32_t mask_bits(bool m) { return m ? 1u : 0u; }
template <class A>
inline uint32_t mask_bits(const xsimd::batch_bool<float, A>& m) {
  constexpr std::size_t kLanes = xsimd::batch<float, A>::size;
  static_assert(kLanes == 8 || kLanes == 16, "8 lanes (AVX2) or 16 (AVX-512)");
  if constexpr (kLanes == 8) {
    return uint32_t(_mm256_movemask_ps(m));
  } else {
    return uint32_t(static_cast<uint16_t>(m));  // an AVX-512 mask register (__mmask16) is the bits
  }
}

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

/// Along axis k, the greatest distance from an origin of the beam to the
/// box between its entry and exit planes (lo and hi in some order):
/// max(hi - olo, ohi - lo). Rounded to nearest, which the margin's room
/// (bvh/margin.hpp) and the scale's 2^-10 (box_frame) cover.
template <class C>
inline C box_reach(const Beam& b, int k, const C& entry_plane, const C& exit_plane) {
  const bool up = (b.entry_row[k] & 1u) == 0u;  // entry at the lo plane (make_beam)
  const C& lo = up ? entry_plane : exit_plane;
  const C& hi = up ? exit_plane : entry_plane;
  return xsimd::max(hi - C(b.olo[k]), C(b.ohi[k]) - lo);
}

/// Bits of the children some ray of the beam may enter within [tmin, tlimit];
/// `near` gets a lower bound of each child's entry t. The beam must be
/// coherent (beam_is_tight): with one direction sign per axis, the extreme slab
/// distances come from one plane and one end of the origin interval each.
/// Along +x, entry is least at the lo plane seen from the largest origin,
/// (lo - ohi)·inv, and exit greatest at the hi plane from the smallest, and
/// the reverse along -x. Float rounding is monotonic, so these two products a
/// plane are exactly the least and greatest of all the interval's products.
template <class Lane>
inline uint32_t beam_children(const Beam& b, const detail::BvhNode& node, float tlimit,
                              float near[detail::kBvhWidth]) {
  using C = ChildLane<Lane>;
  constexpr std::size_t CW = kWidth<C>;
  using xsimd::max;
  using xsimd::min;
  static_assert(offsetof(detail::BvhNode, hi_x) == detail::kBvhWidth * sizeof(float) &&
                    offsetof(detail::BvhNode, hi_z) == 5 * detail::kBvhWidth * sizeof(float),
                "node rows lo_x, hi_x, lo_y, hi_y, lo_z, hi_z, one after the other");
  const float* rows = node.lo_x;
  uint32_t bits = 0;
  for (std::size_t c = 0; c < node.count; c += CW) {
    C entry_t[3], exit_t[3], reach(b.local ? 0.f : 1.f);
    for (int k = 0; k < 3; ++k) {
      const C ilo(b.ilo[k]), ihi(b.ihi[k]);
      const C entry_plane = load<C>(rows + b.entry_row[k] * detail::kBvhWidth + c);
      const C exit_plane = load<C>(rows + b.exit_row[k] * detail::kBvhWidth + c);
      const C entry = entry_plane - C(b.entry_org[k]);
      const C exit = exit_plane - C(b.exit_org[k]);
      entry_t[k] = min(entry * ilo, entry * ihi), exit_t[k] = max(exit * ilo, exit * ihi);
      if (b.local) reach = reach + box_reach(b, k, entry_plane, exit_plane);
    }
    C tnear(b.tmin), tfar(tlimit);
    for (int k = 0; k < 3; ++k) {
      const C widen = reach * C(b.scale[k]);
      tnear = max(tnear, entry_t[k] - widen);
      tfar = min(tfar, exit_t[k] + widen);
    }
    store(tnear, near + c);
    bits |= mask_bits(tnear <= tfar) << c;
  }
  return bits & ((1u << node.count) - 1u);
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

}  // namespace raypack::RAYPACK_ISA
