// The table of entry points each ISA unit fills in. This is the only seam
// between baseline code (renderer, API, dispatch) and the ISA kernels.
#pragma once

#include <cstddef>
#include <cstdint>

#include "../camera_frame.hpp"
#include "../render_settings.hpp"
#include "../tile_rect.hpp"
#include "../scene.hpp"

namespace raypack::detail {

struct IsaKernels {
  Isa isa;
  unsigned width;  ///< lanes per packet
  /// Renders the pixels of `tile` into `rgb` (whole image, 3 floats a pixel);
  /// adds the occlusion rays it cast to *shadow_rays. Returns true, having
  /// written nothing, for a tile that no sphere reaches: the caller fills
  /// it with fill_background, a stretch of such tiles at a time.
  bool (*render_tile)(const SceneView& scene, const CameraFrame& camera,
                      const RenderSettings& settings, const TileRect& tile, float* rgb,
                      uint64_t* shadow_rays);
  /// Writes the background into the pixels of `rect` of `rgb` (an image
  /// `width` pixels wide), a row at a time with the path's widest stores
  /// (render.cpp says why row by row).
  void (*fill_background)(float* rgb, uint32_t width, const TileRect& rect, const float background[3]);
  /// Nearest hits of rays [begin, end) of a validated stream; `one_origin`:
  /// the stream's rays all start at one origin, and `shared` is null or the
  /// spheres seen from it (brute force).
  void (*stream_nearest)(const SceneView& scene, Method method, bool one_origin, const SharedOriginSpheres* shared,
                         std::size_t begin, std::size_t end, const RayStream& rays, const HitStream& hits);
  /// Index of the first ray of the stream the API must refuse (count if none),
  /// and whether all rays share ray 0's origin. Pointers are not null.
  std::size_t (*first_invalid_ray)(std::size_t count, const RayStream& rays, bool* shared_origin);
  /// Occlusion of rays [begin, end) of a validated stream; `one_origin` as
  /// for stream_nearest.
  void (*stream_occluded)(const SceneView& scene, Method method, bool one_origin, std::size_t begin,
                          std::size_t end, const RayStream& rays, uint8_t* occluded);
};

const IsaKernels& scalar_kernels();
const IsaKernels& avx2_kernels();
const IsaKernels& avx512_kernels();

}  // namespace raypack::detail
