// The camera frame: the primary ray of every pixel from one origin, corner
// and pixel steps, built once per render.
#pragma once

#include <cstdint>

#include "raypack/raypack.hpp"
#include "shared_origin.hpp"

namespace raypack::detail {

/// Primary ray of pixel (x, y): direction = corner + right·(x + 0.5) + down·(y + 0.5),
/// normalised in the kernel; all rays start at `origin`.
struct CameraFrame {
  float origin[3];
  float corner[3];
  float right[3];
  float down[3];
  uint32_t width, height;
  SharedOriginSpheres spheres;
};

/// Validates the camera and builds its frame (in double, rounded once).
Status make_camera_frame(const Camera& camera, CameraFrame* frame);

}  // namespace raypack::detail
