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
/// Not xsimd 8.1's batch gather, which is a generic element-by-element loop
/// in an out-of-line call on AVX2 and AVX-512 alike. AVX-512 uses the
/// hardware gather; AVX2 eight plain loads, inline (vgatherdps gave wrong
/// lanes under the qemu Haswell emulation the ctest qemu.haswell runs, while
/// native runs agreed).
template <class Lane>
inline Lane gather(const float* array, const Lane& id) {
  if constexpr (std::is_same_v<Lane, float>) {
    return array[bits_id(id)];
  } else if constexpr (kWidth<Lane> == 8) {
    alignas(32) int32_t i[8];
    xsimd::bitwise_cast<xsimd::batch<int32_t, typename Lane::arch_type>>(id).store_aligned(i);
    alignas(32) float v[8];
    for (int k = 0; k < 8; ++k) v[k] = array[i[k]];
    return Lane::load_aligned(v);
  } else {
    static_assert(kWidth<Lane> == 16, "AVX2 or AVX-512 lanes");
    return _mm512_i32gather_ps(_mm512_castps_si512(id), array, 4);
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
