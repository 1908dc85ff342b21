// Stage-by-stage profiling of a render: the same render cut after any of its
// stages, so a profiler can time each cut and subtract (raypack profile,
// the bench's profile family).
#pragma once

#include "raypack/raypack.hpp"

namespace raypack {

/// The stages of a render, in the order a cut render adds them: a render
/// cut after stage k runs stages 0..k exactly as render() does and leaves
/// out the rest. Shading comes before the occlusion rays here because a
/// render cut after shading is render() without occlusion rays; in the
/// kernel they run light by light, one inside the other.
enum class RenderStage : int {
  TileCulling = 0,  ///< a tile's pyramid and its list of spheres (BVH: its tile scene)
  CameraRays,       ///< primary packets from the camera
  NearestHit,       ///< nearest hit of each primary packet
  Surface,          ///< hit spheres, normals and (but in SIMD brute-force tiles) occlusion-ray origins
  ShadowCasters,    ///< a brute-force tile's per-light caster lists (none elsewhere)
  Shading,          ///< Lambert or facing ratio, without occlusion rays
  OcclusionRays,    ///< the occlusion rays towards each light (SIMD brute-force tiles: with their origins)
  Store,            ///< packets into the framebuffer (and sky tiles' background)
};
inline constexpr int kRenderStageCount = 8;

/// "tile culling", "camera rays", ... for tables.
const char* stage_name(RenderStage stage);
/// "tile_culling", "camera_rays", ... for counters and JSON keys.
const char* stage_key(RenderStage stage);

/// render() with the stages after `last` left out. Below Store, `rgb` holds
/// no image (each tile writes one number derived from what its stages
/// computed, so no stage can be optimised away); `last` = Store is render()
/// itself, with the same kernel. stats->shadow_rays counts the occlusion
/// rays only once OcclusionRays runs.
Status render_through(const Scene& scene, const Camera& camera, const RenderOptions& options, RenderStage last,
                      float* rgb, RenderStats* stats = nullptr);

}  // namespace raypack
