// Accel::Auto for renders: the count crossover (bvh/bvh.hpp), then how much
// of brute force's tile culling the view would waste (auto_accel.hpp).
#include "auto_accel.hpp"

#include <algorithm>
#include <cmath>

#include "tile_rect.hpp"

namespace raypack::detail {

namespace {

double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

double listed_per_tile(const SceneData& d, const CameraFrame& frame) {
  const double w = frame.width, h = frame.height;
  const uint32_t tiles_x = (frame.width + kTileSize - 1) / kTileSize;
  const uint32_t tiles_y = (frame.height + kTileSize - 1) / kTileSize;
  // Pixel (X, Y) looks along fwd + R·(X - w/2) + D·(Y - h/2): the frame's
  // corner is fwd - R·w/2 - D·h/2, and fwd, R, D are orthogonal.
  double R[3], D[3], fwd[3];
  for (int k = 0; k < 3; ++k) {
    R[k] = frame.right[k], D[k] = frame.down[k];
    fwd[k] = frame.corner[k] + R[k] * w / 2 + D[k] * h / 2;
  }
  const double r2 = dot3(R, R), d2 = dot3(D, D);
  const double per_px_x = std::sqrt(r2), per_px_y = std::sqrt(d2);  // tan of a pixel
  std::size_t next_huge = 0;
  double listed = 0.0;
  for (std::size_t i = 0; i < d.sphere_count; ++i) {
    if (next_huge < d.huge.size() && d.huge[next_huge] == i) {
      ++next_huge;
      continue;
    }
    const double v[3] = {double(d.cx[i]) - frame.origin[0], double(d.cy[i]) - frame.origin[1],
                         double(d.cz[i]) - frame.origin[2]};
    const double r = d.radius[i];
    const double s = dot3(v, fwd);  // depth along the view axis
    if (s + r <= 0.0) continue;      // wholly behind the camera
    if (s - r <= 1e-3 * r) {         // reaches the camera's plane
      listed += double(tiles_x) * tiles_y;
      continue;
    }
    const double x = w / 2 + dot3(v, R) / (s * r2), y = h / 2 + dot3(v, D) / (s * d2);
    const double spread = r / (s - r);  // the rectangle's half size, as a tangent
    const double x0 = std::max(0.0, x - spread / per_px_x), x1 = std::min(w, x + spread / per_px_x);
    const double y0 = std::max(0.0, y - spread / per_px_y), y1 = std::min(h, y + spread / per_px_y);
    if (!(x0 < x1 && y0 < y1)) continue;  // off screen
    const double tx = std::floor((x1 - 1e-9) / kTileSize) - std::floor(x0 / kTileSize) + 1;
    const double ty = std::floor((y1 - 1e-9) / kTileSize) - std::floor(y0 / kTileSize) + 1;
    listed += tx * ty;
  }
  return listed / (double(tiles_x) * tiles_y);
}

bool render_uses_bvh(Accel accel, const SceneData& d, const CameraFrame& frame, Isa isa) {
  if (!d.bvh) return false;
  if (uses_bvh(accel, d.sphere_count, d.huge.size(), isa, Workload::Render)) return true;
  if (accel != Accel::Auto) return false;
  const double spheres = double(d.sphere_count - d.huge.size());
  return spheres > kCullRatio * listed_per_tile(d, frame);
}

}  // namespace raypack::detail
