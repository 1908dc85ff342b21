// What Accel::Auto looks at in a render beyond the sphere count: how many
// spheres brute force's tile culling (tile_cull.hpp) tests for each one it
// keeps in this view. Brute force tests every sphere against every tile; a
// view that is mostly sky (tight clusters far apart, a long line of small
// spheres) keeps few of them, and the BVH, whose tile walk (bvh/tile_scene.hpp)
// rejects a sky tile at the root, is faster there below the count crossover.
#pragma once

#include "camera_frame.hpp"
#include "scene.hpp"

namespace raypack::detail {

/// Spheres per 16x16 tile of this view that brute force's culling keeps, on
/// average over every tile of the image, estimated from each sphere's
/// screen rectangle rounded out to tiles (a sphere reaching the camera's
/// plane counts on every tile). The huge spheres are left out: both paths
/// test them on their own. Linear in the sphere count, no allocation.
double listed_per_tile(const SceneData& d, const CameraFrame& frame);

/// Below the count crossover, Auto renders through the BVH where brute
/// force's culling would test more than this many spheres per sphere it
/// keeps (the spheres besides the huge ones over listed_per_tile). Set
/// between the zoo's views that render faster through the BVH below the
/// crossover and those that render faster by brute force, on both SIMD
/// paths (the table is in docs/mixed-scales.md).
inline constexpr double kCullRatio = 1000.0;

/// Whether a render with `accel` on `isa` of this view uses the BVH.
bool render_uses_bvh(Accel accel, const SceneData& d, const CameraFrame& frame, Isa isa);

}  // namespace raypack::detail
