// The spheres that can shadow a tile, per light: a brute-force tile's
// occlusion rays towards one distant light are parallel and start at the
// origins the tile's shading computed, so together they are one beam (the box
// of those origins swept along the light). The scene's spheres are culled
// with that beam once a tile (the sphere test of beam.hpp, as
// shadow/parallel.hpp does per packet), and the tile's shadow packets test
// only the spheres left. The beam holds every ray it stands for and the test
// is conservative, so the answers are brute force's.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "parallel.hpp"

namespace raypack::RAYPACK_ISA {

/// Per light, the scene indices (ascending) of the spheres that may block a
/// tile's occlusion rays towards it.
struct TileCasters {
  static constexpr std::size_t kMaxLights = 4;
  /// Entries for all lights together; a tile that needs more traces every
  /// sphere (render_tile then passes no casters).
  static constexpr std::size_t kMax = 512;
  uint32_t begin[kMaxLights + 1];  ///< light l's list is index[begin[l], begin[l + 1])
  uint32_t index[kMax];
  const uint32_t* list(std::size_t l) const { return index + begin[l]; }
  uint32_t count(std::size_t l) const { return begin[l + 1] - begin[l]; }
};

/// The bounds of a tile's occlusion-ray origins, grown a packet at a time
/// over the lanes lit by some light (render_tile.hpp's tile_surfaces) and
/// reduced once: from the origins themselves, or from the points they
/// offset (surface_point, shade.hpp) with the radii of their spheres,
/// widened once by a bound of the offset (origin_offset_bound), so that a
/// tile need not make the origins of packets whose occlusion rays no sphere
/// can block. min and max pass over a NaN point, and none is grown: the
/// scene keeps centres finite and radii in [1e-18, 1e18], so a point or
/// origin is NaN only where the normal has a NaN, and such a lane is never
/// lit (N·L > 0 fails).
template <class Lane>
struct OriginBox {
  Vec3<Lane> lo, hi;
  Lane radius = Lane(0.f);  ///< the largest radius grown
  OriginBox() {
    const Lane inf(std::numeric_limits<float>::infinity());
    lo = {inf, inf, inf}, hi = {-inf, -inf, -inf};
  }
  /// Surface points `o` on spheres of radii `r`.
  void grow(const Vec3<Lane>& o, const Lane& r, const MaskOf<Lane>& lanes) {
    grow(o, lanes);
    radius = max_where(radius, lanes, r);
  }
  /// Origins `o` (or points on spheres of radius 0).
  void grow(const Vec3<Lane>& o, const MaskOf<Lane>& lanes) {
    if constexpr (kWidth<Lane> == 1) {
      if (!lanes) return;  // one ray: a branch on its lit flag costs less
    }
    lo = {min_where(lo.x, lanes, o.x), min_where(lo.y, lanes, o.y), min_where(lo.z, lanes, o.z)};
    hi = {max_where(hi.x, lanes, o.x), max_where(hi.y, lanes, o.y), max_where(hi.z, lanes, o.z)};
  }
};

/// How far an occlusion origin (occlusion_origin, shade.hpp) lies from its
/// surface point C + r·N along any axis, at most, for radii up to `r` and
/// points within `p` of 0 on every axis: the offset is |N|_1 times a
/// per-axis error of gamma(5)·r|N_k| + gamma(3)·(|C_k| + r|N_k|), with
/// |C_k| <= p + r, under 1.2e-6·r + 3.2e-7·p with every rounding of the
/// float steps; adding it to the point rounds by 2^-24·p more. 2^-18 of
/// r + p (3.8e-6) covers that three times over.
inline float origin_offset_bound(float r, float p) { return 0x1p-18f * (r + p); }

/// beam_spheres for one sphere in plain float, for the scalar path (whose
/// beam_spheres keeps every sphere: a one-ray beam costs as much as the
/// test it would save, a tile's beam does not). The same box (c ± r moved out
/// by 2^-22 of its magnitude, without a fused operation) and the same slab
/// products; a NaN keeps the sphere.
inline bool beam_reaches_sphere(const Beam& b, const float (&centre)[3], float radius, float tlimit) {
  float entry_t[3], exit_t[3], reach = 0.f;  // the beam of parallel_beam_of_box is local
  for (int k = 0; k < 3; ++k) {
    const float lo = centre[k] - radius, hi = centre[k] + radius;
    const float wlo = lo - std::fabs(lo) * 0x1p-22f, whi = hi + std::fabs(hi) * 0x1p-22f;
    const bool up = (b.entry_row[k] & 1u) == 0u;
    const float entry = (up ? wlo : whi) - b.entry_org[k];
    const float exit = (up ? whi : wlo) - b.exit_org[k];
    entry_t[k] = std::min(entry * b.ilo[k], entry * b.ihi[k]);
    exit_t[k] = std::max(exit * b.ilo[k], exit * b.ihi[k]);
    reach += std::max(whi - b.olo[k], b.ohi[k] - wlo);
  }
  float tnear = b.tmin, tfar = tlimit;
  for (int k = 0; k < 3; ++k) {
    const float widen = reach * b.scale[k];
    tnear = std::max(tnear, entry_t[k] - widen);
    tfar = std::min(tfar, exit_t[k] + widen);
  }
  return !(tnear > tfar);
}

/// Fills `out` from the box of the tile's occlusion-ray origins (an empty
/// box, no lit lane, gives empty lists). False, and `out` unusable, when the
/// lists would not fit or the bounds are not finite enough to cull with.
template <class Method, class Lane>
inline bool tile_casters(const detail::SceneView& s, const OriginBox<Lane>& box, TileCasters& out) {
  if (s.light_count > TileCasters::kMaxLights || s.box_lo == nullptr) return false;
  const float inf = std::numeric_limits<float>::infinity();
  float olo[3] = {reduce_min(box.lo.x), reduce_min(box.lo.y), reduce_min(box.lo.z)};
  float ohi[3] = {reduce_max(box.hi.x), reduce_max(box.hi.y), reduce_max(box.hi.z)};
  if (!(olo[0] <= ohi[0])) {  // no lit lane: no occlusion ray
    for (std::size_t l = 0; l <= s.light_count; ++l) out.begin[l] = 0;
    return true;
  }
  // Far from the origin the products could overflow; such tiles test every sphere.
  for (int k = 0; k < 3; ++k)
    if (!(std::fabs(olo[k]) < 1e18f && std::fabs(ohi[k]) < 1e18f && std::fabs(s.box_lo[k]) < 1e18f &&
          std::fabs(s.box_hi[k]) < 1e18f))
      return false;
  // The points' box, widened to hold the origins offset from them.
  const float reach = std::max({std::fabs(olo[0]), std::fabs(olo[1]), std::fabs(olo[2]), std::fabs(ohi[0]),
                                std::fabs(ohi[1]), std::fabs(ohi[2])});
  const float widen = origin_offset_bound(reduce_max(box.radius), reach);
  for (int k = 0; k < 3; ++k) olo[k] -= widen, ohi[k] += widen;
  uint32_t n = 0;
  for (std::size_t l = 0; l < s.light_count; ++l) {
    out.begin[l] = n;
    const float dir[3] = {s.light_x[l], s.light_y[l], s.light_z[l]};
    const Beam beam = parallel_beam_of_box<Method>(olo, ohi, dir, 0.f);
    if constexpr (kWidth<Lane> == 1) {
      for (uint32_t i = 0; i < s.sphere_count; ++i) {
        const float centre[3] = {s.cx[i], s.cy[i], s.cz[i]};
        if (!beam_reaches_sphere(beam, centre, s.radius[i], inf)) continue;
        if (n == TileCasters::kMax) return false;
        out.index[n++] = i;
      }
    } else {
      const bool full = beam_spheres_until<Lane>(beam, s.cx, s.cy, s.cz, s.radius, s.sphere_count, inf, [&](uint32_t i) {
        if (n == TileCasters::kMax) return true;
        out.index[n++] = i;
        return false;
      });
      if (full) return false;
    }
  }
  out.begin[s.light_count] = n;
  return true;
}

/// brute_occluded over the spheres list[0, count) only (a tile's casters), same
/// contract: the list holds every sphere that can block these rays.
template <class Method, class Lane>
inline MaskOf<Lane> listed_occluded(const detail::SceneView& s, const RayPacket<Lane>& r, const uint32_t* list,
                                    uint32_t count, int32_t skip) {
  return brute_occluded<Method>(s, r, [list](std::size_t k) { return std::size_t(list[k]); }, count, skip);
}

}  // namespace raypack::RAYPACK_ISA
