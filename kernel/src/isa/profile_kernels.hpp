// The cut tile kernels of each ISA (raypack/profile.hpp): the tile kernel
// instantiated once for every stage it can be cut after. Kept out of the
// production table and units, so the profile neither adds to the renderer's
// code nor slows the rebuild of its units.
#pragma once

#include "kernels.hpp"
#include "raypack/profile.hpp"

namespace raypack::detail {

/// The same signature as IsaKernels::render_tile.
using RenderTileFn = bool (*)(const SceneView& scene, const CameraFrame& camera, const RenderSettings& settings,
                              const TileRect& tile, float* rgb, uint64_t* shadow_rays);

struct ProfileKernels {
  /// cut[k]: the tile kernel cut after stage k; cut[Store] is the production
  /// kernel itself (IsaKernels::render_tile).
  RenderTileFn cut[kRenderStageCount];
};

const ProfileKernels& scalar_profile_kernels();
const ProfileKernels& avx2_profile_kernels();
const ProfileKernels& avx512_profile_kernels();
/// The table of a concrete path (profile.cpp).
const ProfileKernels& profile_kernels(Isa isa);

/// render() with its tiles cut after `last` (render.cpp; render() is the
/// Store case). `last` is a valid stage.
Status render_stages(const Scene& scene, const Camera& camera, const RenderOptions& options, RenderStage last,
                     float* rgb, RenderStats* stats);

}  // namespace raypack::detail
