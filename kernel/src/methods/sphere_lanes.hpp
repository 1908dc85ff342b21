// A sphere as the intersection methods see it: one sphere broadcast to every
// lane (brute force, BVH leaves) or one sphere per lane (shading, by hit id).
#pragma once

#include "../lanes.hpp"
#include "../packet.hpp"
#include "../scene.hpp"

namespace raypack::RAYPACK_ISA {

template <class Lane>
struct SphereLanes {
  Vec3<Lane> center;
  Lane radius, radius2;
};

template <class Lane>
inline SphereLanes<Lane> broadcast_sphere(const detail::SceneView& s, std::size_t i) {
  return {{Lane(s.cx[i]), Lane(s.cy[i]), Lane(s.cz[i])}, Lane(s.radius[i]), Lane(s.radius2[i])};
}

/// Per-lane load of array[id]; `id` holds int32 bits and must be a valid index in every lane.
/// Plain loads, inline: xsimd 8.1's batch gather is a generic element-by-
/// element loop in an out-of-line call. Not the hardware gather either: AVX2
/// vgatherdps gives wrong lanes under the qemu Haswell emulation that ctest's
/// qemu.haswell tests run on, and on AVX-512 it renders no faster than
/// these loads.
template <class Lane>
inline Lane gather(const float* array, const Lane& id) {
  if constexpr (std::is_same_v<Lane, float>) {
    return array[bits_id(id)];
  } else {
    constexpr std::size_t W = kWidth<Lane>;
    alignas(64) int32_t i[W];
    xsimd::bitwise_cast<xsimd::batch<int32_t, typename Lane::arch_type>>(id).store_aligned(i);
    alignas(64) float v[W];
    for (std::size_t k = 0; k < W; ++k) v[k] = array[i[k]];
    return Lane::load_aligned(v);
  }
}

template <class Lane>
inline SphereLanes<Lane> gather_sphere(const detail::SceneView& s, const Lane& id) {
  return {{gather(s.cx, id), gather(s.cy, id), gather(s.cz, id)}, gather(s.radius, id), gather(s.radius2, id)};
}

/// The sphere each hit lane of a packet hit (lanes that missed read sphere 0
/// or the common one), and that sphere's index if every hit lane hit the same
/// one (else -1). Coherent packets mostly do: a broadcast then replaces the
/// gathers, with the same floats.
template <class Lane>
struct HitSpheres {
  int32_t uniform_id;
  SphereLanes<Lane> sphere;
};

template <class Lane>
inline HitSpheres<Lane> hit_spheres(const detail::SceneView& s, const HitPacket<Lane>& hit,
                                    const MaskOf<Lane>& hit_mask) {
  const int32_t uniform_id = common_hit_id(hit, hit_mask);
  if (uniform_id >= 0) return {uniform_id, broadcast_sphere<Lane>(s, std::size_t(uniform_id))};
  return {-1, gather_sphere(s, select(hit_mask, hit.id, Lane(id_bits(0))))};
}

}  // namespace raypack::RAYPACK_ISA
