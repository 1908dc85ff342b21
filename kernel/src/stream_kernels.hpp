// Caller ray streams cut into packets of the ISA's width, each in two forms:
// the caller's ray exactly (its direction scaled by a power of two, the t
// range to match), which `precise` traces and `stable` refines its hits on,
// and a unit-direction form (normalised in float, t range scaled by |d|)
// for the float methods. The tail packet is padded with inactive lanes, then
// the same nearest-hit and any-hit kernels as the renderer's run.
#pragma once

#include <algorithm>
#include <cstring>
#include <limits>

#include "accel.hpp"
#include "methods/precise_rounding.hpp"
#include "refine.hpp"
#include "shared_origin.hpp"

namespace raypack::RAYPACK_ISA {

/// Rays [i, i + n) of a stream.
/// - caller: origin, d·m and the t range over m, for m a power of two
///   near 1/|d| (|d·m| in [1/√2, √2)): exactly the caller's ray,
///   with t·m the caller's t (scaling by m is exact, bar overflow).
/// - unit: d·m normalised in float, t range times |d·m|: what the float
///   methods assume. (The same floats as normalising d itself: each step
///   scales exactly by m.)
template <class Lane>
struct StreamPacket {
  RayPacket<Lane> caller, unit;  ///< caller: only when load_stream_packet is asked for it
  Lane scale;   ///< m: the caller's t is the caller packet's t times m
  Lane length;  ///< |d·m| in float: the caller packet's t is the unit packet's over it
  Lane tnear, tfar;
};

/// m and 1/m for a squared length |d|² (a normal float): with 2^E <= |d|² <
/// 2^(E + 1), m = 2^-k for k = ceil(E / 2), so |d·m| lies in [1/√2, √2).
/// Built from the exponent bits: no square root or division per ray.
inline void power_of_two_scale(float length2, float* scale, float* inv_scale) {
  int32_t bits;
  std::memcpy(&bits, &length2, sizeof bits);
  const int32_t k = ((bits >> 23) - 126) >> 1;  // ceil(E / 2), E = exponent - 127
  const int32_t m = (127 - k) << 23, inv = (127 + k) << 23;
  std::memcpy(scale, &m, sizeof m);
  std::memcpy(inv_scale, &inv, sizeof inv);
}
template <class A>
inline void power_of_two_scale(const xsimd::batch<float, A>& length2, xsimd::batch<float, A>* scale,
                               xsimd::batch<float, A>* inv_scale) {
  using F = xsimd::batch<float, A>;
  using I = xsimd::batch<int32_t, A>;
  const I k = ((xsimd::bitwise_cast<I>(length2) >> 23) - I(126)) >> 1;
  *scale = xsimd::bitwise_cast<F>((I(127) - k) << 23);
  *inv_scale = xsimd::bitwise_cast<F>((I(127) + k) << 23);
}

/// Loads rays [i, i + n) (n <= width); the tail packet is padded with lanes
/// that can never hit. Without kCaller only the unit packet is made (from d
/// itself: the same floats), and m is 1.
template <class Lane, bool kCaller>
inline StreamPacket<Lane> load_stream_packet(const RayStream& rays, std::size_t i, std::size_t n) {
  constexpr std::size_t W = kWidth<Lane>;
  const float* src[8] = {rays.org_x, rays.org_y, rays.org_z, rays.dir_x,
                         rays.dir_y, rays.dir_z, rays.tnear, rays.tfar};
  Lane v[8];
  if (n == W) {
    for (int k = 0; k < 8; ++k) v[k] = load<Lane>(src[k] + i);
  } else {
    // Tail: unit +z direction, empty t range, so the lane can never hit.
    const float inf = std::numeric_limits<float>::infinity();
    const float filler[8] = {0.f, 0.f, 0.f, 0.f, 0.f, 1.f, inf, -inf};
    alignas(64) float tmp[W];
    for (int k = 0; k < 8; ++k) {
      for (std::size_t j = 0; j < W; ++j) tmp[j] = j < n ? src[k][i + j] : filler[k];
      v[k] = load<Lane>(tmp);
    }
  }
  using xsimd::sqrt;
  // The kernels' tmax is exclusive; the stream's tfar is inclusive. A range
  // the caller gave empty (tnear > tfar) stays empty: scaled, the two could
  // round together (a denormal tnear over tfar = 0 both become 0).
  const Lane inf(std::numeric_limits<float>::infinity());
  const MaskOf<Lane> empty = lanes_not(v[6] <= v[7]);
  const Vec3<Lane> org = {v[0], v[1], v[2]};
  const Vec3<Lane> raw = {v[3], v[4], v[5]};
  StreamPacket<Lane> p;
  p.tnear = v[6], p.tfar = v[7];
  Vec3<Lane> d = raw;
  Lane tnear = v[6], tfar = v[7];
  p.scale = Lane(1.f);
  if constexpr (kCaller) {
    // |d|² lies in [1e-36, 1e36] (valid_rays), so m and 1/m are normal floats.
    Lane inv_scale;
    power_of_two_scale(dot(raw, raw), &p.scale, &inv_scale);
    d = raw * p.scale;
    tnear = tnear * inv_scale, tfar = tfar * inv_scale;
    p.caller = {org, d, select(empty, inf, tnear), select(empty, -inf, next_up(tfar))};
  }
  p.length = sqrt(dot(d, d));
  p.unit = {org, {d.x / p.length, d.y / p.length, d.z / p.length}, select(empty, inf, tnear * p.length),
            select(empty, -inf, next_up(tfar * p.length))};
  return p;
}

/// A hit's t in the caller's units from the caller packet's t (times m,
/// exact but for overflow or denormals). The unit packet's t range rounds,
/// so its t can land an ulp (or, near zero, a denormal) outside [tnear,
/// tfar]; it is clamped to the range the hit was accepted in.
template <class Lane>
inline Lane caller_t(const Lane& t, const StreamPacket<Lane>& p) {
  const Lane scaled = t * p.scale;
  const Lane above = select(scaled < p.tnear, p.tnear, scaled);
  return select(above > p.tfar, p.tfar, above);
}

/// Whether every lane's caller direction is unit to 2^-22: then a method
/// tracing the caller packet may use the shared-origin sphere skip, whose
/// filter assumes unit directions (intersect.hpp).
template <class Lane>
inline bool caller_directions_unit(const StreamPacket<Lane>& p) {
  using xsimd::abs;
  return all(abs(p.length - Lane(1.f)) < Lane(0x1p-22f));
}

/// Lanes whose ray the API accepts: finite origin and direction, t bounds not
/// NaN, |d|² in [1e-36, 1e36] (a normal float after normalisation). x - x == 0
/// is false exactly for infinities and NaN.
template <class Lane>
inline MaskOf<Lane> valid_rays(const Lane v[8]) {
  const Lane zero(0.f);
  MaskOf<Lane> ok = (v[0] - v[0] == zero) && (v[1] - v[1] == zero) && (v[2] - v[2] == zero);
  ok = ok && (v[3] - v[3] == zero) && (v[4] - v[4] == zero) && (v[5] - v[5] == zero);
  ok = ok && (v[6] == v[6]) && (v[7] == v[7]);
  const Lane len2 = v[3] * v[3] + v[4] * v[4] + v[5] * v[5];
  return ok && (len2 >= Lane(1e-36f)) && (len2 <= Lane(1e36f));
}

/// Index of the first ray valid_rays rejects (count if none), and whether
/// every ray starts where ray 0 does (then camera-style shared-origin
/// constants pay). One vector pass; the caller re-checks only a bad ray.
template <class Lane>
inline std::size_t first_invalid_ray(std::size_t count, const RayStream& rays, bool* shared_origin) {
  constexpr std::size_t W = kWidth<Lane>;
  const float* src[8] = {rays.org_x, rays.org_y, rays.org_z, rays.dir_x,
                         rays.dir_y, rays.dir_z, rays.tnear, rays.tfar};
  *shared_origin = count > 0;
  if (count == 0) return 0;
  const Lane ox(rays.org_x[0]), oy(rays.org_y[0]), oz(rays.org_z[0]);
  MaskOf<Lane> same = ox == ox;
  std::size_t i = 0;
  for (; i + W <= count; i += W) {
    Lane v[8];
    for (int k = 0; k < 8; ++k) v[k] = load<Lane>(src[k] + i);
    if (!all(valid_rays(v))) break;
    same = same && (v[0] == ox) && (v[1] == oy) && (v[2] == oz);
  }
  *shared_origin = all(same);
  // The tail, or the packet holding the first bad ray, one ray at a time.
  for (; i < count; ++i) {
    float v[8];
    for (int k = 0; k < 8; ++k) v[k] = src[k][i];
    if (!valid_rays<float>(v)) return i;
    *shared_origin = *shared_origin && v[0] == rays.org_x[0] && v[1] == rays.org_y[0] && v[2] == rays.org_z[0];
  }
  return count;
}

template <class Lane>
inline void store_stream(const Lane& value, float* dst, std::size_t i, std::size_t n) {
  constexpr std::size_t W = kWidth<Lane>;
  if (n == W) {
    store(value, dst + i);
  } else {
    alignas(64) float tmp[W];
    store(value, tmp);
    std::copy(tmp, tmp + n, dst + i);
  }
}

/// `shared` is null, or holds the spheres seen from the origin every ray of
/// the stream starts at (brute force then skips spheres as for camera rays).
/// Methods with kTracesCallerRay trace the caller packet and report its
/// correctly rounded t; the others trace the unit packet, and those with
/// kRefinesInDouble take the double root of their hit on the caller packet.
template <class Method, class Lane>
inline void stream_nearest(const detail::SceneView& scene, const detail::SharedOriginSpheres* shared,
                             std::size_t begin, std::size_t end, const RayStream& rays, const HitStream& hits) {
  constexpr std::size_t W = kWidth<Lane>;
  constexpr bool kCaller = Method::kTracesCallerRay;
  const Lane inf(std::numeric_limits<float>::infinity());
  for (std::size_t i = begin; i < end; i += W) {
    const std::size_t n = std::min(W, end - i);
    const StreamPacket<Lane> packet = load_stream_packet<Lane, kCaller || Method::kRefinesInDouble>(rays, i, n);
    const RayPacket<Lane>& ray = kCaller ? packet.caller : packet.unit;
    HitPacket<Lane> hit = no_hit(ray);
    if (shared != nullptr && (!kCaller || caller_directions_unit(packet))) {
      scene_shared_origin_nearest<Method>(scene, *shared, ray, hit);
    } else {
      scene_nearest<Method>(scene, ray, hit);
    }
    const MaskOf<Lane> hit_mask = is_hit(hit);
    const bool wants_spheres = any(hit_mask) && (kCaller || Method::kRefinesInDouble || hits.ng_x != nullptr);
    // The hit lanes' spheres, read once for the refinement and the normals.
    const HitSpheres<Lane> hit_data = wants_spheres ? hit_spheres(scene, hit, hit_mask) : HitSpheres<Lane>{};
    // t on the caller packet.
    Lane t = kCaller ? hit.t : hit.t / packet.length;
    if (wants_spheres) {
      if constexpr (kCaller) {
        round_nearest_correctly(packet.caller, hit_data.sphere, hit_mask, t);
      } else {
        refine_nearest<Method>(packet.caller, hit_data.sphere, hit_mask, t);
      }
    }
    store_stream(select(hit_mask, caller_t(t, packet), inf), hits.t, i, n);
    alignas(64) float ids[W];
    store(hit.id, ids);
    for (std::size_t k = 0; k < n; ++k) hits.sphere[i + k] = bits_id(ids[k]);
    if (hits.ng_x != nullptr) {
      Vec3<Lane> ng = {Lane(0.f), Lane(0.f), Lane(0.f)};
      // The normal at the t reported: the refined one back in the unit packet's units.
      const Lane ray_t = kCaller ? t : Method::kRefinesInDouble ? t * packet.length : hit.t;
      if (any(hit_mask)) ng = select(hit_mask, Method::normal(ray, hit_data.sphere, ray_t), ng);
      store_stream(ng.x, hits.ng_x, i, n);
      store_stream(ng.y, hits.ng_y, i, n);
      store_stream(ng.z, hits.ng_z, i, n);
    }
  }
}

template <class Method, class Lane>
inline void stream_occluded(const detail::SceneView& scene, std::size_t begin, std::size_t end,
                            const RayStream& rays, uint8_t* occluded) {
  constexpr std::size_t W = kWidth<Lane>;
  for (std::size_t i = begin; i < end; i += W) {
    const std::size_t n = std::min(W, end - i);
    const StreamPacket<Lane> packet = load_stream_packet<Lane, Method::kTracesCallerRay>(rays, i, n);
    const MaskOf<Lane> blocked =
        scene_occluded<Method>(scene, Method::kTracesCallerRay ? packet.caller : packet.unit);
    alignas(64) float flags[W];
    store(select(blocked, Lane(1.f), Lane(0.f)), flags);
    for (std::size_t k = 0; k < n; ++k) occluded[i + k] = flags[k] != 0.f;
  }
}

}  // namespace raypack::RAYPACK_ISA
