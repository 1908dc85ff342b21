// Fills a ProfileKernels table for one lane type: the tile kernel cut after
// each stage, for every method. Included once by each profile ISA unit,
// inside its own RAYPACK_ISA namespace.
#pragma once

#include "instantiate.hpp"
#include "profile_kernels.hpp"

namespace raypack::RAYPACK_ISA {

template <class Lane, RenderStage kLast>
bool render_tile_cut_entry(const detail::SceneView& scene, const detail::CameraFrame& cam,
                           const detail::RenderSettings& settings, const detail::TileRect& tile, float* rgb,
                           uint64_t* shadow_rays) {
  bool background = false;
  with_method(settings.method, [&](auto m) {
    background = render_tile<decltype(m), Lane, kLast>(scene, cam, settings, tile, rgb, shadow_rays);
  });
  return background;
}

template <class Lane>
const detail::ProfileKernels& profile_table(const detail::IsaKernels& production) {
  static const detail::ProfileKernels table = {{
      &render_tile_cut_entry<Lane, RenderStage::TileCulling>,
      &render_tile_cut_entry<Lane, RenderStage::CameraRays>,
      &render_tile_cut_entry<Lane, RenderStage::NearestHit>,
      &render_tile_cut_entry<Lane, RenderStage::Surface>,
      &render_tile_cut_entry<Lane, RenderStage::ShadowCasters>,
      &render_tile_cut_entry<Lane, RenderStage::Shading>,
      &render_tile_cut_entry<Lane, RenderStage::OcclusionRays>,
      production.render_tile,
  }};
  static_assert(int(RenderStage::Store) == kRenderStageCount - 1, "one entry a stage, Store last");
  return table;
}

}  // namespace raypack::RAYPACK_ISA
