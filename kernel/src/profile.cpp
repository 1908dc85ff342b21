// The profile's public half (raypack/profile.hpp): stage names, and renders
// cut after a stage through each ISA's cut kernels.
#include "raypack/profile.hpp"

#include <string>

#include "isa/profile_kernels.hpp"

namespace raypack {

const char* stage_name(RenderStage stage) {
  switch (stage) {
    case RenderStage::TileCulling: return "tile culling";
    case RenderStage::CameraRays: return "camera rays";
    case RenderStage::NearestHit: return "nearest hit";
    case RenderStage::Surface: return "surface and normal";
    case RenderStage::ShadowCasters: return "shadow casters";
    case RenderStage::Shading: return "shading";
    case RenderStage::OcclusionRays: return "occlusion rays";
    case RenderStage::Store: return "framebuffer store";
  }
  return "unknown";
}

const char* stage_key(RenderStage stage) {
  switch (stage) {
    case RenderStage::TileCulling: return "tile_culling";
    case RenderStage::CameraRays: return "camera_rays";
    case RenderStage::NearestHit: return "nearest_hit";
    case RenderStage::Surface: return "surface";
    case RenderStage::ShadowCasters: return "shadow_casters";
    case RenderStage::Shading: return "shading";
    case RenderStage::OcclusionRays: return "occlusion_rays";
    case RenderStage::Store: return "store";
  }
  return "unknown";
}

Status render_through(const Scene& scene, const Camera& camera, const RenderOptions& options, RenderStage last,
                      float* rgb, RenderStats* stats) {
  if (int(last) < 0 || int(last) >= kRenderStageCount)
    return {StatusCode::InvalidArgument, "render_through: stage " + std::to_string(int(last)) + " is unknown"};
#if defined(RAYPACK_NO_PROFILE_KERNELS)
  if (last != RenderStage::Store)
    return {StatusCode::InvalidArgument,
            "render_through: this raypack was built without the profile's cut kernels (RAYPACK_PROFILE_KERNELS=OFF)"};
#endif
  return detail::render_stages(scene, camera, options, last, rgb, stats);
}

namespace detail {

#if defined(RAYPACK_NO_PROFILE_KERNELS)
const ProfileKernels& profile_kernels(Isa) {
  static const ProfileKernels none{};  // render_through refuses every cut first
  return none;
}
#else
const ProfileKernels& profile_kernels(Isa isa) {
  switch (isa) {
    case Isa::Avx512: return avx512_profile_kernels();
    case Isa::Avx2: return avx2_profile_kernels();
    default: return scalar_profile_kernels();
  }
}
#endif

}  // namespace detail
}  // namespace raypack
