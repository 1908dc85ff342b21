// Plain per-render settings and the camera frame, shared by the renderer
// (baseline code) and the ISA kernels.
#pragma once

#include <cstdint>
#include <vector>

#include "raypack/raypack.hpp"

namespace raypack::detail {

struct RenderSettings {
  Method method = Method::Stable;
  Shading shading = Shading::Lambert;
  bool shadows = true;
};

/// Per-sphere constants for packets whose rays all start at one point (the
/// camera): f = origin - centre and k = r² - |f|² + slack, so a packet can
/// reject a sphere with one dot product and one FMA per lane (see
/// intersect_nearest_shared_origin), and f and |f|² as the kernels compute
/// them, which the exact test then takes instead of recomputing. `precise`
/// holds, per sphere, what the precise method's double test derives from the
/// origin alone (f in double, |f|² - r² and r² in double, the same operations
/// it would run per lane; null for the other methods). Built once per render
/// (or per stream call).
/// The float rows hold padded_count entries (zeros past the last sphere).
struct SharedOriginSpheres {
  static constexpr std::size_t kFloatsPerSphere = 5;
  static constexpr std::size_t kDoublesPerSphere = 5;  // fx, fy, fz, |f|² - r², r²
  const float* fx = nullptr;
  const float* fy = nullptr;
  const float* fz = nullptr;
  const float* f2 = nullptr;
  const float* k = nullptr;
  const double* precise = nullptr;
};

/// Owns what a SharedOriginSpheres points at.
struct SharedOriginStorage {
  std::vector<float> floats;
  std::vector<double> doubles;
};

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

struct SceneView;
/// Fills `storage` with the scene's spheres seen from `origin` and points
/// `out` at it; the doubles only for the method that reads them (precise).
/// Throws std::bad_alloc when the storage cannot be allocated.
void fill_shared_origin(const SceneView& scene, const float origin[3], Method method, SharedOriginStorage& storage,
                        SharedOriginSpheres* out);

/// A rectangle of pixels [x0, x1) x [y0, y1).
struct TileRect {
  uint32_t x0, y0, x1, y1;
};

}  // namespace raypack::detail
