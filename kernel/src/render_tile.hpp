// The per-ISA tile kernel: primary packets for each pixel block of a tile,
// nearest hit, shading (with occlusion rays), written into the framebuffer.
#pragma once

#include <algorithm>

#include "raypack/profile.hpp"
#include "camera_rays.hpp"
#include "accel.hpp"
#include "block_store.hpp"
#include "shade.hpp"
#include "shadow/tile_casters.hpp"
#include "bvh/tile_scene.hpp"
#include "tile_cull.hpp"

namespace raypack::RAYPACK_ISA {

/// A packet's colours into the interleaved RGB framebuffer, a block row at a
/// time; edge blocks clip.
template <class Lane>
inline void store_block(const Vec3<Lane>& color, const detail::CameraFrame& cam, const detail::TileRect& tile,
                        uint32_t x, uint32_t y, float* rgb) {
  if constexpr (kWidth<Lane> > 1) {
    if (store_block_vector(color, cam, tile, x, y, rgb)) return;  // full blocks (block_store.hpp)
  }
  using Block = PacketBlock<Lane>;
  alignas(64) float r[kWidth<Lane>], g[kWidth<Lane>], b[kWidth<Lane>];
  store(color.x, r), store(color.y, g), store(color.z, b);
  const uint32_t cols = std::min(Block::kCols, tile.x1 - x);
  const uint32_t rows = std::min(Block::kRows, tile.y1 - y);
  for (uint32_t row = 0; row < rows; ++row) {
    float* out = rgb + (std::size_t(y + row) * cam.width + x) * 3;
    const std::size_t k0 = std::size_t(row) * Block::kCols;
    for (uint32_t col = 0; col < cols; ++col) {
      out[3 * col + 0] = r[k0 + col];
      out[3 * col + 1] = g[k0 + col];
      out[3 * col + 2] = b[k0 + col];
    }
  }
}

/// Whether a tile kernel cut after `last` runs `stage` (raypack/profile.hpp).
/// The production kernels are the RenderStage::Store instantiations, in
/// which every such test is a constant true and every cut branch is gone:
/// profiling costs them nothing.
constexpr bool runs(RenderStage last, RenderStage stage) { return int(stage) <= int(last); }

/// A cut kernel's one number a tile: what its stages computed, summed, so
/// the compiler keeps them all.
inline void keep_cut(const detail::CameraFrame& cam, const detail::TileRect& tile, float sum, float* rgb) {
  rgb[(std::size_t(tile.y0) * cam.width + tile.x0) * 3] = sum;
}

/// The occlusion test a tile's shading runs (shade_surface's `occluded`):
/// over each light's casters when the tile has them (shadow/tile_casters.hpp),
/// otherwise through the scene's own structure along the light (shade.hpp).
template <class Method>
struct TileOcclusion {
  const detail::SceneView& scene;
  const TileCasters* casters;  // null: every sphere
  /// False when light l's casters are none but `skip` (which the test
  /// passes over): most tiles outside the other spheres' shadows.
  bool may_block(std::size_t l, int32_t skip) const {
    if (casters == nullptr) return true;
    const uint32_t count = casters->count(l);
    return count > 1 || (count == 1 && int32_t(casters->list(l)[0]) != skip);
  }
  template <class Lane>
  MaskOf<Lane> operator()(std::size_t l, const RayPacket<Lane>& shadow, int32_t skip) const {
    if (casters != nullptr) return listed_occluded<Method>(scene, shadow, casters->list(l), casters->count(l), skip);
    return SceneOcclusion<Method>{scene}(l, shadow, skip);
  }
};

/// A cut kernel's shading of a packet (Store is not cut): the render's own,
/// or, cut after shading, the same without its occlusion rays. Returns the
/// colours' sum.
template <class Method, RenderStage kLast, class Lane>
inline Lane cut_shade(const detail::SceneView& scene, const detail::RenderSettings& settings, const RayPacket<Lane>& ray,
                      const Surface<Lane>& surface, const HitPacket<Lane>& hit,
                      const TileOcclusion<Method>& occluded, Lane& shadow_rays) {
  detail::RenderSettings shading = settings;
  if constexpr (!runs(kLast, RenderStage::OcclusionRays)) shading.shadows = false;
  const Vec3<Lane> color = shade_surface<Method>(scene, shading, ray, surface, hit, occluded, shadow_rays);
  return (color.x + color.y) + color.z;
}

/// A cut kernel's work on a packet after its nearest hit, for the tiles
/// shaded packet by packet (render_tile): its stages' results, summed.
template <class Method, RenderStage kLast, class Lane>
inline Lane cut_packet(const detail::SceneView& scene, const detail::RenderSettings& settings,
                       const RayPacket<Lane>& ray, const HitPacket<Lane>& hit, Lane& shadow_rays) {
  if constexpr (!runs(kLast, RenderStage::Surface)) {
    return hit.t + hit.id;
  } else {
    const Surface<Lane> surface = surface_of<Method>(scene, settings, ray, hit);
    if constexpr (!runs(kLast, RenderStage::Shading)) {
      // The occlusion origins are only made (and set) for shadowed Lambert.
      Lane sum(0.f);
      if (any(surface.hit_mask)) sum = (surface.n.x + surface.n.y) + surface.n.z;
      if (any(surface.hit_mask) && settings.shading == Shading::Lambert && settings.shadows)
        sum = sum + (surface.origin.x + surface.origin.y) + surface.origin.z;
      return sum;
    } else {
      return cut_shade<Method, kLast>(scene, settings, ray, surface, hit, TileOcclusion<Method>{scene, nullptr},
                                      shadow_rays);
    }
  }
}

/// The packets of a whole tile.
template <class Lane>
inline constexpr std::size_t kTilePackets =
    (detail::kTileSize / PacketBlock<Lane>::kRows) * (detail::kTileSize / PacketBlock<Lane>::kCols);

/// Pass 1's last stage of a casting tile (render_tile_casting): each
/// packet's surface, into `surfaces`; returns the box of the origins of
/// their occlusion rays (shadow/tile_casters.hpp). SIMD packets make their
/// origins in shading, only where some caster may block their rays, and
/// bound the casters by the surface points; one ray at a time, the origins
/// cost less made here, where the casters are bounded by the origins
/// themselves. One box of the lanes lit by some light serves all lights: it
/// stays in registers, and its points that face away from one light only
/// widen that light's beam. A cut kernel (kLast before ShadowCasters) adds
/// the normals to `cut_sum` instead.
template <class Method, class Lane, RenderStage kLast>
inline OriginBox<Lane> tile_surfaces(const detail::SceneView& scene, const detail::RenderSettings& settings,
                                     const RayPacket<Lane> (&rays)[kTilePackets<Lane>],
                                     const HitPacket<Lane> (&hits)[kTilePackets<Lane>], std::size_t packets,
                                     Surface<Lane> (&surfaces)[kTilePackets<Lane>], Lane& cut_sum) {
  constexpr bool kLazyOrigins = kWidth<Lane> > 1;
  // A local, so it stays in registers: a caller's box could alias the
  // stores to `surfaces`, and would be reloaded after each of them.
  OriginBox<Lane> box;
  for (std::size_t p = 0; p < packets; ++p) {
    surface_into<Method>(surfaces[p], scene, settings, rays[p], hits[p], !kLazyOrigins);
    const Surface<Lane>& surface = surfaces[p];
    if (!any(surface.hit_mask)) continue;
    if constexpr (!runs(kLast, RenderStage::ShadowCasters)) {
      cut_sum = cut_sum + (surface.n.x + surface.n.y) + surface.n.z;
      continue;
    }
    MaskOf<Lane> lit = no_lanes<Lane>();
    for (std::size_t l = 0; l < scene.light_count; ++l) {
      Lane cos_theta;
      lit = lit || lit_lanes(scene, surface, l, cos_theta);
    }
    if constexpr (kLazyOrigins) {
      box.grow(surface_point(surface.hits.sphere, surface.n), surface.hits.sphere.radius, lit);
    } else {
      box.grow(surface.origin, lit);
    }
  }
  return box;
}

/// tile_surfaces for the scalar path: out of line and without SLP
/// vectorization (RAYPACK_NO_SLP), because it reads each one-ray surface
/// back as it writes it, and packed narrow stores would stall those loads.
/// The rest of the scalar tile keeps SLP, which packs its four-sphere
/// filter and its occlusion tests.
template <class Method, RenderStage kLast>
__attribute__((noinline)) RAYPACK_NO_SLP OriginBox<float> tile_surfaces_one_ray(
    const detail::SceneView& scene, const detail::RenderSettings& settings,
    const RayPacket<float> (&rays)[kTilePackets<float>], const HitPacket<float> (&hits)[kTilePackets<float>],
    std::size_t packets, Surface<float> (&surfaces)[kTilePackets<float>], float& cut_sum) {
  return tile_surfaces<Method, float, kLast>(scene, settings, rays, hits, packets, surfaces, cut_sum);
}

/// A brute-force tile with its list of spheres, Lambert-shaded with shadows,
/// in two passes: every packet's nearest hit and surface first, then the
/// spheres that can shadow the tile's lit points (shadow/tile_casters.hpp),
/// then the lights, whose occlusion rays test only those spheres. The same
/// rays and the same answers as shading each packet as it is traced. Not
/// inlined: its arrays (about 26 KB at 16 lanes) are on the stack only while
/// it runs.
template <class Method, class Lane, RenderStage kLast = RenderStage::Store>
__attribute__((noinline)) void render_tile_casting(const detail::SceneView& scene, const detail::CameraFrame& cam,
                                const detail::RenderSettings& settings, const detail::TileRect& tile,
                                const uint32_t* listed, uint32_t listed_count, float* rgb, uint64_t* shadow_rays) {
  using Block = PacketBlock<Lane>;
  static_assert(detail::kTileSize % Block::kRows == 0 && detail::kTileSize % Block::kCols == 0,
                "a tile is a whole number of packet blocks");
  constexpr std::size_t kPackets = kTilePackets<Lane>;
  const BlockOffsets<Lane> offsets;
  // Pass 1 runs stage by stage across the tile's packets (all camera rays,
  // then all nearest hits, then all surfaces): each stage's square roots and
  // divisions then come from independent packets, so one packet's chain
  // overlaps the next one's instead of waiting for it.
  RayPacket<Lane> rays[kPackets];
  HitPacket<Lane> hits[kPackets];
  Surface<Lane> surfaces[kPackets];
  Lane cut_sum(0.f);  // a cut kernel's (kLast < Store) record of its stages
  std::size_t packets = 0;
  for (uint32_t y = tile.y0; y < tile.y1; y += Block::kRows)
    for (uint32_t x = tile.x0; x < tile.x1; x += Block::kCols) rays[packets++] = primary_rays(cam, offsets, x, y, tile.x1, tile.y1);
  if constexpr (!runs(kLast, RenderStage::NearestHit)) {
    for (std::size_t p = 0; p < packets; ++p)
      cut_sum = cut_sum + (rays[p].dir.x + rays[p].dir.y) + (rays[p].dir.z + rays[p].tmax);
    keep_cut(cam, tile, reduce_add(cut_sum), rgb);
    return;
  }
  for (std::size_t p = 0; p < packets; ++p) {
    hits[p] = no_hit(rays[p]);
    listed_shared_origin_nearest<Method>(scene, cam.spheres, listed, listed_count, rays[p], hits[p]);
  }
  if constexpr (!runs(kLast, RenderStage::Surface)) {
    for (std::size_t p = 0; p < packets; ++p) cut_sum = cut_sum + hits[p].t + hits[p].id;
    keep_cut(cam, tile, reduce_add(cut_sum), rgb);
    return;
  }
  OriginBox<Lane> box;
  if constexpr (kWidth<Lane> == 1) {
    box = tile_surfaces_one_ray<Method, kLast>(scene, settings, rays, hits, packets, surfaces, cut_sum);
  } else {
    box = tile_surfaces<Method, Lane, kLast>(scene, settings, rays, hits, packets, surfaces, cut_sum);
  }
  if constexpr (!runs(kLast, RenderStage::ShadowCasters)) {
    keep_cut(cam, tile, reduce_add(cut_sum), rgb);
    return;
  }
  TileCasters casters;
  const bool culled = tile_casters<Method>(scene, box, casters);
  if constexpr (!runs(kLast, RenderStage::Shading)) {
    keep_cut(cam, tile, float(culled ? casters.begin[scene.light_count] : 0u), rgb);
    return;
  }
  const TileOcclusion<Method> occluded{scene, culled ? &casters : nullptr};
  // The tile's occlusion rays, counted per lane and summed once: at most a
  // ray a pixel and light in all, so every partial sum is an exact float.
  static_assert(detail::kTileSize * detail::kTileSize * TileCasters::kMaxLights < (1u << 24),
                "an exact count in float lanes");
  Lane tile_shadow_rays(0.f);
  std::size_t p = 0;
  for (uint32_t y = tile.y0; y < tile.y1; y += Block::kRows) {
    for (uint32_t x = tile.x0; x < tile.x1; x += Block::kCols, ++p) {
      const RayPacket<Lane>& ray = rays[p];
      if constexpr (!runs(kLast, RenderStage::Store)) {
        cut_sum = cut_sum + cut_shade<Method, kLast>(scene, settings, ray, surfaces[p], hits[p], occluded,
                                                     tile_shadow_rays);
        continue;
      }
      const Vec3<Lane> color =
          shade_surface<Method>(scene, settings, ray, surfaces[p], hits[p], occluded, tile_shadow_rays);
      store_block(color, cam, tile, x, y, rgb);
    }
  }
  if constexpr (!runs(kLast, RenderStage::Store)) keep_cut(cam, tile, reduce_add(cut_sum), rgb);
  *shadow_rays += uint64_t(reduce_add(tile_shadow_rays));
}

/// How a tile is traced; tile_path chooses, once a tile.
enum class TilePath {
  Background,  ///< no sphere in reach: the background is stored
  Casting,     ///< the tile's list of spheres, in two passes with its shadow casters (render_tile_casting)
  Listed,      ///< the tile's list of spheres, packet by packet
  TileScene,   ///< the BVH's small scene of the spheres in the tile's reach
  Scene,       ///< the scene's own structure, packet by packet
};

/// The tile's path, with the list (Casting, Listed) or the tile scene
/// (TileScene) it traces. Brute force culls to a list when the scene is
/// small enough to list; the BVH makes a tile scene when the spheres in
/// reach are few. A list is cast in two passes for shadowed Lambert with at
/// most TileCasters::kMaxLights lights (and a whole tile).
template <class Method, class Lane>
inline TilePath tile_path(const detail::SceneView& scene, const detail::CameraFrame& cam,
                          const detail::RenderSettings& settings, const detail::TileRect& tile,
                          uint32_t (&listed)[kTileCullMax], uint32_t& listed_count, TileScene& tile_scene) {
  listed_count = 0;
  const TilePlanes planes = tile_planes<Method>(cam, tile);
  if (!planes.valid) return TilePath::Scene;
  if (scene.bvh != nullptr) {
    if (!bvh_tile_scene<Method, Lane>(*scene.bvh, cam.origin, planes, tile_scene)) return TilePath::Scene;
    listed_count = uint32_t(tile_scene.count);
    return listed_count == 0 ? TilePath::Background : TilePath::TileScene;
  }
  if (scene.sphere_count > kTileCullMax) return TilePath::Scene;
  if (scene.sphere_count != 0) listed_count = tile_spheres<Lane>(scene, cam.spheres, planes, listed);
  if (listed_count == 0) return TilePath::Background;
  const bool casts = settings.shading == Shading::Lambert && settings.shadows && scene.light_count != 0 &&
                     scene.light_count <= TileCasters::kMaxLights && tile.x1 - tile.x0 <= detail::kTileSize &&
                     tile.y1 - tile.y0 <= detail::kTileSize;
  return casts ? TilePath::Casting : TilePath::Listed;
}

/// IsaKernels::render_tile: true, having written nothing, for a tile no
/// sphere reaches (its caller fills the background).
template <class Method, class Lane, RenderStage kLast = RenderStage::Store>
inline bool render_tile(const detail::SceneView& scene, const detail::CameraFrame& cam,
                        const detail::RenderSettings& settings, const detail::TileRect& tile,
                        float* rgb, uint64_t* shadow_rays) {
  using Block = PacketBlock<Lane>;
  const BlockOffsets<Lane> offsets;
  uint32_t listed[kTileCullMax];
  uint32_t listed_count = 0;
  TileScene tile_scene;
  const TilePath path = tile_path<Method, Lane>(scene, cam, settings, tile, listed, listed_count, tile_scene);
  if (path == TilePath::Background) return true;
  if constexpr (!runs(kLast, RenderStage::CameraRays)) {
    keep_cut(cam, tile, float(listed_count), rgb);
    return false;
  }
  if (path == TilePath::Casting) {
    render_tile_casting<Method, Lane, kLast>(scene, cam, settings, tile, listed, listed_count, rgb, shadow_rays);
    return false;
  }
  Lane cut_sum(0.f);
  double shadow_count = 0.0;
  for (uint32_t y = tile.y0; y < tile.y1; y += Block::kRows) {
    for (uint32_t x = tile.x0; x < tile.x1; x += Block::kCols) {
      const RayPacket<Lane> ray = primary_rays(cam, offsets, x, y, tile.x1, tile.y1);
      if constexpr (!runs(kLast, RenderStage::NearestHit)) {
        cut_sum = cut_sum + (ray.dir.x + ray.dir.y) + (ray.dir.z + ray.tmax);
        continue;
      }
      HitPacket<Lane> hit = no_hit(ray);
      if (path == TilePath::TileScene) {
        tile_scene_nearest<Method>(tile_scene, ray, hit);
      } else if (path == TilePath::Listed) {
        listed_shared_origin_nearest<Method>(scene, cam.spheres, listed, listed_count, ray, hit);
      } else {
        scene_shared_origin_nearest<Method>(scene, cam.spheres, ray, hit);
      }
      Lane packet_shadow_rays(0.f);
      if constexpr (!runs(kLast, RenderStage::Store)) {
        cut_sum = cut_sum + cut_packet<Method, kLast>(scene, settings, ray, hit, packet_shadow_rays);
        shadow_count += reduce_add(packet_shadow_rays);
        continue;
      }
      const Vec3<Lane> color = shade<Method>(scene, settings, ray, hit, packet_shadow_rays);
      shadow_count += reduce_add(packet_shadow_rays);
      store_block(color, cam, tile, x, y, rgb);
    }
  }
  if constexpr (!runs(kLast, RenderStage::Store)) keep_cut(cam, tile, reduce_add(cut_sum), rgb);
  *shadow_rays += uint64_t(shadow_count);
  return false;
}

}  // namespace raypack::RAYPACK_ISA
