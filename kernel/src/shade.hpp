// Shading of a packet after intersection: Lambert's cosine law summed over
// distant lights (with occlusion rays), or the facing ratio; background for
// misses. Scratchapixel, "Introduction to Shading": albedo / pi * intensity *
// colour * max(0, N·L), with L = -light direction.
#pragma once

#include "accel.hpp"
#include "float_bits.hpp"
#include "render_settings.hpp"

namespace raypack::RAYPACK_ISA {

/// Origin of an occlusion ray leaving a sphere at its surface, after pbrt-v4
/// (shapes.h, Sphere; OffsetRayOrigin). The hit point is reprojected onto the
/// sphere as C + r·N; its rounding error is bounded per component by
/// gamma(5)·|r·N| (the reprojection) plus gamma(3)·(|C| + |r·N|) (adding the
/// centre, and the rounding of the offset sum itself, which pbrt covers by a
/// further one-float step). The origin moves along N by that bound projected
/// on N: far enough that the sphere cannot shadow itself, and only as far as
/// the numbers require, so thin gaps between spheres stay open.
template <class Lane>
RAYPACK_HOT_INLINE Vec3<Lane> occlusion_origin(const SphereLanes<Lane>& s, const Vec3<Lane>& n) {
  using xsimd::abs;
  const Vec3<Lane> on_sphere = n * s.radius;
  const Vec3<Lane> p = s.center + on_sphere;  // surface_point's
  const Lane g5(detail::rounding_gamma(5)), g3(detail::rounding_gamma(3));
  const Vec3<Lane> err = {g5 * abs(on_sphere.x) + g3 * (abs(s.center.x) + abs(on_sphere.x)),
                          g5 * abs(on_sphere.y) + g3 * (abs(s.center.y) + abs(on_sphere.y)),
                          g5 * abs(on_sphere.z) + g3 * (abs(s.center.z) + abs(on_sphere.z))};
  const Lane offset = abs(n.x) * err.x + abs(n.y) * err.y + abs(n.z) * err.z;
  return p + n * offset;
}

/// The hit point reprojected onto the sphere, C + r·N: occlusion_origin's
/// point before its offset, the same floats.
template <class Lane>
RAYPACK_HOT_INLINE Vec3<Lane> surface_point(const SphereLanes<Lane>& s, const Vec3<Lane>& n) {
  return s.center + n * s.radius;
}

/// min(v, FLT_MAX) for v >= 0, so +inf (and NaN) becomes the largest float:
/// v < FLT_MAX ? v : FLT_MAX, which is minss and xsimd's min (minps, whose
/// NaN first operand gives the second) in one instruction.
inline float clamp_to_float_max(float v) {
  const float top = std::numeric_limits<float>::max();
  return v < top ? v : top;
}
template <class A>
inline xsimd::batch<float, A> clamp_to_float_max(const xsimd::batch<float, A>& v) {
  return xsimd::min(v, xsimd::batch<float, A>(std::numeric_limits<float>::max()));
}

/// What shading needs of a packet's hits before its lights: the hit lanes,
/// their spheres and normals and, with shadows, the occlusion rays' origins
/// (the rest is unset when no lane hit). `has_origin` false: the origins
/// are left for shading to make if it traces an occlusion ray.
template <class Lane>
struct Surface {
  MaskOf<Lane> hit_mask;
  HitSpheres<Lane> hits;
  Vec3<Lane> n, origin;
  bool has_origin = false;
};

/// A packet's Surface, written into `out` (a tile's array: made in place,
/// not copied there, whose piecewise stores would stall the wide loads of
/// a copy); with `origins` false, the occlusion rays' origins are not made
/// (a tile that knows which of its packets trace them).
template <class Method, class Lane>
inline void surface_into(Surface<Lane>& out, const detail::SceneView& s, const detail::RenderSettings& settings,
                         const RayPacket<Lane>& ray, const HitPacket<Lane>& hit, bool origins = true) {
  out.hit_mask = is_hit(hit);
  out.has_origin = false;
  if (!any(out.hit_mask)) return;
  // Surface data of the sphere each lane hit (broadcast when there is one).
  out.hits = hit_spheres(s, hit, out.hit_mask);
  out.n = Method::normal(ray, out.hits.sphere, hit.t);
  if (origins && settings.shading == Shading::Lambert && settings.shadows) {
    out.origin = occlusion_origin(out.hits.sphere, out.n);
    out.has_origin = true;
  }
}

/// surface_into's Surface, returned.
template <class Method, class Lane>
inline Surface<Lane> surface_of(const detail::SceneView& s, const detail::RenderSettings& settings,
                                const RayPacket<Lane>& ray, const HitPacket<Lane>& hit) {
  Surface<Lane> out;
  surface_into<Method>(out, s, settings, ray, hit);
  return out;
}

/// The lanes whose occlusion ray towards light l is cast: hit, and the light
/// on the side the normal faces. `cos_theta` gets N·L.
template <class Lane>
inline MaskOf<Lane> lit_lanes(const detail::SceneView& s, const Surface<Lane>& surface, std::size_t l, Lane& cos_theta) {
  const Vec3<Lane> to_light = {Lane(s.light_x[l]), Lane(s.light_y[l]), Lane(s.light_z[l])};
  cos_theta = dot(surface.n, to_light);
  return surface.hit_mask && (cos_theta > Lane(0.f));
}

/// The occlusion test through the scene's own structure along light l
/// (scene_parallel_occluded: the light's grid or the BVH, else brute force
/// culled by the packet's beam): shade_surface's `occluded` wherever no tile
/// lists the casters.
template <class Method>
struct SceneOcclusion {
  const detail::SceneView& scene;
  /// Whether some sphere but `skip` may block light l's occlusion rays.
  bool may_block(std::size_t, int32_t) const { return true; }
  template <class Lane>
  MaskOf<Lane> operator()(std::size_t l, const RayPacket<Lane>& shadow, int32_t skip) const {
    const float dir[3] = {scene.light_x[l], scene.light_y[l], scene.light_z[l]};
    return scene_parallel_occluded<Method>(scene, shadow, dir, skip);
  }
};

/// Linear RGB of each lane from its surface, and the number of occlusion rays
/// cast (in `shadow_rays`). `occluded(l, shadow, skip)` gives the lanes of the
/// occlusion rays `shadow` towards light l that a sphere other than `skip`
/// (the packet's one sphere, or -1) blocks; the caller picks how it searches
/// (render_tile.hpp: a tile's casters, or the scene's structure). Where
/// `occluded.may_block(l, skip)` says no sphere can, the rays count as cast
/// and none is traced.
template <class Method, class Lane, class Occluded>
RAYPACK_HOT_INLINE Vec3<Lane> shade_surface(const detail::SceneView& s, const detail::RenderSettings& settings,
                                            const RayPacket<Lane>& ray, const Surface<Lane>& surface,
                                            const HitPacket<Lane>& hit, const Occluded& occluded,
                                            Lane& shadow_rays) {
  const Vec3<Lane> background = {Lane(s.background[0]), Lane(s.background[1]), Lane(s.background[2])};
  const MaskOf<Lane> hit_mask = surface.hit_mask;
  if (!any(hit_mask)) return background;
  const int32_t uniform_id = surface.hits.uniform_id;
  const Vec3<Lane>& n = surface.n;

  Vec3<Lane> rgb;
  if (settings.shading == Shading::Facing) {
    const Lane facing = negate(dot(n, ray.dir));
    const Lane value = select(facing > Lane(0.f), facing, Lane(0.f));
    rgb = {value, value, value};
  } else {
    const Lane id = select(hit_mask, hit.id, Lane(id_bits(0)));
    const Vec3<Lane> albedo =
        uniform_id >= 0 ? Vec3<Lane>{Lane(s.albedo_r[uniform_id]), Lane(s.albedo_g[uniform_id]), Lane(s.albedo_b[uniform_id])}
                        : Vec3<Lane>{gather(s.albedo_r, id), gather(s.albedo_g, id), gather(s.albedo_b, id)};
    Vec3<Lane> irradiance = {Lane(0.f), Lane(0.f), Lane(0.f)};
    for (std::size_t l = 0; l < s.light_count; ++l) {
      Lane cos_theta;
      MaskOf<Lane> lit = lit_lanes(s, surface, l, cos_theta);
      if (!any(lit)) continue;
      if (settings.shadows) {
        shadow_rays = shadow_rays + select(lit, Lane(1.f), Lane(0.f));
        if (occluded.may_block(l, uniform_id)) {
          const Vec3<Lane> to_light = {Lane(s.light_x[l]), Lane(s.light_y[l]), Lane(s.light_z[l])};
          const Lane inf(std::numeric_limits<float>::infinity());
          const Vec3<Lane> origin = surface.has_origin ? surface.origin : occlusion_origin(surface.hits.sphere, n);
          const RayPacket<Lane> shadow = {origin, to_light, select(lit, Lane(0.f), inf), select(lit, inf, -inf)};
          lit = lit && lanes_not(occluded(l, shadow, uniform_id));
        }
      }
      const Lane cos_lit = select(lit, cos_theta, Lane(0.f));
      irradiance = irradiance + Vec3<Lane>{Lane(s.radiance_r[l]), Lane(s.radiance_g[l]), Lane(s.radiance_b[l])} * cos_lit;
    }
    // Pixels stay finite whatever the inputs: a sum of huge lights saturates
    // at FLT_MAX instead of overflowing (and never becomes inf * 0 = NaN).
    rgb = {clamp_to_float_max(albedo.x * clamp_to_float_max(irradiance.x)), clamp_to_float_max(albedo.y * clamp_to_float_max(irradiance.y)),
           clamp_to_float_max(albedo.z * clamp_to_float_max(irradiance.z))};
  }
  return select(hit_mask, rgb, background);
}

/// Linear RGB of each lane, and the number of occlusion rays cast (in `shadow_rays`).
template <class Method, class Lane>
inline Vec3<Lane> shade(const detail::SceneView& s, const detail::RenderSettings& settings,
                        const RayPacket<Lane>& ray, const HitPacket<Lane>& hit, Lane& shadow_rays) {
  return shade_surface<Method>(s, settings, ray, surface_of<Method>(s, settings, ray, hit), hit,
                               SceneOcclusion<Method>{s}, shadow_rays);
}

}  // namespace raypack::RAYPACK_ISA
