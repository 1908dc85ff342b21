// How a sphere's hits are recorded, written once for every traversal (as
// Embree's intersector_epilog.h): the nearest-hit epilog keeps t and id per
// lane with the index tie rule, the any-hit epilog gathers blocked lanes and
// says when the packet is done.
#pragma once

#include <cstdint>

#include "lanes.hpp"
#include "packet.hpp"

namespace raypack::RAYPACK_ISA {

/// Nearest hit, spheres reached in ascending index order: lanes `m` (hits
/// nearer than hit.t, the method's strict t < best test) take t and sphere
/// `id`. A later sphere at an equal t fails that test, so among equal t the
/// lowest index wins. Returns whether any lane took the hit.
template <class Lane>
RAYPACK_HOT_INLINE bool nearest_epilog(const MaskOf<Lane>& m, const Lane& t, int32_t id, HitPacket<Lane>& hit) {
  if (!any(m)) return false;
  hit.t = select(m, t, hit.t);
  hit.id = select(m, Lane(id_bits(id)), hit.id);
  return true;
}

/// Nearest hit, spheres reached in any order (a tree): the method tested
/// against next_up(hit.t), so `m` also holds lanes at exactly hit.t; those
/// take the hit only if `id` is the lower index, which keeps the tie rule of
/// nearest_epilog. id < hit.id compares int32 bits as floats: exact for
/// indices (>= 0); a miss (-1) is a NaN pattern and compares false, so there
/// only t < hit.t counts. Returns whether any lane took the hit.
template <class Lane>
RAYPACK_HOT_INLINE bool nearest_epilog_any_order(MaskOf<Lane> m, const Lane& t, int32_t id, HitPacket<Lane>& hit) {
  if (!any(m)) return false;
  const Lane id_lanes(id_bits(id));
  m = m && ((t < hit.t) || (id_lanes < hit.id));
  if (!any(m)) return false;
  hit.t = select(m, t, hit.t);
  hit.id = select(m, id_lanes, hit.id);
  return true;
}

/// Any hit: lanes `m` join `blocked`; returns true once every lane that is
/// not `inactive` is blocked, the packet's early out. Callers test any(m)
/// first, the common miss.
template <class Mask>
RAYPACK_HOT_INLINE bool occluded_epilog(const Mask& m, const Mask& inactive, Mask& blocked) {
  blocked = blocked || m;
  return all(blocked || inactive);
}

}  // namespace raypack::RAYPACK_ISA
