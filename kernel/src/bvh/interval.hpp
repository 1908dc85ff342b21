// A packet's beam (beam.hpp) against all 8 child boxes of a node at once: a
// child is entered if some ray of the beam could enter it. One 8-wide test
// per node serves the whole packet; it is conservative, never exact.
#pragma once

#include <cstddef>
#include <limits>

#include "../beam.hpp"
#include "bvh.hpp"

namespace raypack::RAYPACK_ISA {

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

}  // namespace raypack::RAYPACK_ISA
