// Caller ray streams cut into packets of the ISA's width, in two forms: a
// unit-direction form (normalised in float, t range scaled by |d|) for the
// float methods, and the caller's ray exactly (its direction scaled by a
// power of two, the t range to match), which `precise` traces and `stable`
// refines its hits on (refine.hpp). The tail packet is padded with inactive
// lanes; rays the API rejects are found before any is traced.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

#include "raypack/raypack.hpp"
#include "packet.hpp"

namespace raypack::RAYPACK_ISA {

/// Rays [i, i + n) of a stream as the float methods trace them: d normalised
/// in float, the t range times |d|; with the caller's own direction and t
/// range, from which caller_packet makes the caller's exact ray.
template <class Lane>
struct StreamPacket {
  RayPacket<Lane> unit;
  Vec3<Lane> dir;  ///< the caller's d
  Lane length;     ///< |d| in float: the caller's t is the unit packet's over it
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

/// The caller's rays exactly: origin, d·m and the t range over m, for m a
/// power of two near 1/|d| (|d·m| in [1/√2, √2), which the double steps of
/// methods/precise.hpp assume); the caller's t is this packet's t times m
/// (scaling by m is exact, bar overflow).
template <class Lane>
struct CallerPacket {
  RayPacket<Lane> ray;
  Lane scale;  ///< m
};

template <class Lane>
inline CallerPacket<Lane> caller_packet(const StreamPacket<Lane>& p) {
  // |d|² lies in [1e-36, 1e36] (valid_rays), so m and 1/m are normal floats.
  CallerPacket<Lane> c;
  Lane inv_scale;
  power_of_two_scale(dot(p.dir, p.dir), &c.scale, &inv_scale);
  // An empty range stays empty, as in the unit packet.
  const Lane inf(std::numeric_limits<float>::infinity());
  const MaskOf<Lane> empty = lanes_not(p.tnear <= p.tfar);
  c.ray = {p.unit.org, p.dir * c.scale, select(empty, inf, p.tnear * inv_scale),
           select(empty, -inf, next_up(p.tfar * inv_scale))};
  return c;
}

/// Loads rays [i, i + n) (n <= width); the tail packet is padded with lanes
/// that can never hit.
template <class Lane>
RAYPACK_HOT_INLINE StreamPacket<Lane> load_stream_packet(const RayStream& rays, std::size_t i, std::size_t n) {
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
    for (int k = 0; k < 8; ++k) v[k] = load_partial<Lane>(src[k] + i, n, filler[k]);
  }
  using xsimd::sqrt;
  // The kernels' tmax is exclusive; the stream's tfar is inclusive. A range
  // the caller gave empty (tnear > tfar) stays empty: scaled, the two could
  // round together (a denormal tnear over tfar = 0 both become 0).
  const Lane inf(std::numeric_limits<float>::infinity());
  const MaskOf<Lane> empty = lanes_not(v[6] <= v[7]);
  StreamPacket<Lane> p;
  p.dir = {v[3], v[4], v[5]};
  p.length = sqrt(dot(p.dir, p.dir));
  p.tnear = v[6], p.tfar = v[7];
  p.unit = {{v[0], v[1], v[2]},
            {p.dir.x / p.length, p.dir.y / p.length, p.dir.z / p.length},
            select(empty, inf, p.tnear * p.length),
            select(empty, -inf, next_up(p.tfar * p.length))};
  return p;
}

/// A hit's t in the caller's units, clamped to the caller's range: the unit
/// packet's t range rounds, so its t can land an ulp (or, near zero, a
/// denormal) outside [tnear, tfar].
template <class Lane>
inline Lane clamp_to_range(const Lane& t, const StreamPacket<Lane>& p) {
  const Lane above = select(t < p.tnear, p.tnear, t);
  return select(above > p.tfar, p.tfar, above);
}

/// Whether every lane's caller direction is unit to 2^-22: then a method
/// tracing the caller packet may use the shared-origin sphere skip, whose
/// filter assumes unit directions (intersect.hpp).
template <class Lane>
inline bool caller_directions_unit(const StreamPacket<Lane>& p, const CallerPacket<Lane>& c) {
  using xsimd::abs;
  return all(abs(p.length * c.scale - Lane(1.f)) < Lane(0x1p-22f));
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

}  // namespace raypack::RAYPACK_ISA
