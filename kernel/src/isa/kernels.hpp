// The table of entry points each ISA unit fills in. This is the only seam
// between baseline code (renderer, API, dispatch) and the ISA kernels.
#pragma once

#include <cstddef>
#include <cstdint>

#include "../render_settings.hpp"
#include "../scene.hpp"

namespace raypack::detail {

struct IsaKernels {
  Isa isa;
  unsigned width;  ///< lanes per packet
  /// Renders the pixels of `tile` into `rgb` (whole image, 3 floats a pixel);
  /// adds the occlusion rays it cast to *shadow_rays.
  void (*render_tile)(const SceneView& scene, const CameraFrame& camera,
                      const RenderSettings& settings, const TileRect& tile, float* rgb,
                      uint64_t* shadow_rays);
  /// Nearest hits of rays [begin, end) of a validated stream.
  void (*intersect_stream)(const SceneView& scene, Method method, std::size_t begin,
                           std::size_t end, const RayStream& rays, const HitStream& hits);
  /// Occlusion of rays [begin, end) of a validated stream.
  void (*occluded_stream)(const SceneView& scene, Method method, std::size_t begin,
                          std::size_t end, const RayStream& rays, uint8_t* occluded);
};

const IsaKernels& scalar_kernels();
const IsaKernels& avx2_kernels();
const IsaKernels& avx512_kernels();

}  // namespace raypack::detail
