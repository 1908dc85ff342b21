// Plain per-render settings (method, shading, shadows), shared by the
// renderer (baseline code) and the ISA kernels.
#pragma once

#include "raypack/raypack.hpp"

// Files that included this one for the camera frame, the shared-origin
// constants or the tile rectangle still find them here; new code includes
// the header of the concept it uses.
#include "camera_frame.hpp"
#include "shared_origin.hpp"
#include "tile_rect.hpp"

namespace raypack::detail {

struct RenderSettings {
  Method method = Method::Stable;
  Shading shading = Shading::Lambert;
  bool shadows = true;
};

}  // namespace raypack::detail
