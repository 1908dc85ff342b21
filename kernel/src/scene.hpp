// The scene as the kernels read it: SoA spheres padded to the widest SIMD
// width, distant lights with everything per-ray work would recompute folded in.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "bvh/bvh.hpp"
#include "bvh/huge.hpp"
#include "memory.hpp"
#include "shadow/grid.hpp"
#include "tile_balance.hpp"
#include "raypack/raypack.hpp"

namespace raypack::detail {

/// Sphere arrays are padded to a multiple of this (the AVX-512 width) with
/// spheres no ray can hit (r² = -1), so a kernel that puts spheres in lanes
/// needs no tail loop.
inline constexpr std::size_t kSpherePadding = 16;

struct SceneData {
  // What callers added, kept until commit.
  BigVector<Sphere> spheres;
  std::vector<DistantLight> lights;
  float background[3] = {0.f, 0.f, 0.f};
  bool committed = false;

  // Built by commit(). Spheres: centre, radius, r², albedo.
  std::size_t sphere_count = 0;   ///< real spheres
  std::size_t padded_count = 0;   ///< multiple of kSpherePadding
  FloatArray cx, cy, cz, radius, radius2, albedo_r, albedo_g, albedo_b;
  // Lights: L = -normalize(direction), and radiance = intensity * colour / pi.
  std::size_t light_count = 0;
  FloatArray light_x, light_y, light_z, radiance_r, radiance_g, radiance_b;
  // Built by commit() for any non-empty scene (Accel decides per call whether it is used).
  std::unique_ptr<Bvh> bvh;
  std::vector<ShadowGrid> shadow_grids;  ///< one per light, with the BVH
  /// Scene indices (ascending) of the huge spheres (bvh/huge.hpp), which the
  /// BVH's tree, the shadow grids' cells and the box below leave out.
  std::vector<uint32_t> huge;
  /// Where the last render's workers met (tile_balance.hpp): timing only,
  /// so kept beside the scene even in const calls.
  mutable TileBalance tile_balance;
};

/// Read-only view the ISA kernels get (plain pointers, no allocator types).
struct SceneView {
  std::size_t sphere_count;
  std::size_t padded_count;
  const float *cx, *cy, *cz, *radius, *radius2;
  const float *albedo_r, *albedo_g, *albedo_b;
  std::size_t light_count;
  const float *light_x, *light_y, *light_z;
  const float *radiance_r, *radiance_g, *radiance_b;
  float background[3];
  const Bvh* bvh;  ///< null: brute force
  /// The box of every sphere but the huge ones (the BVH's root box, built
  /// for every non-empty scene), or null: brute-force kernels cull with
  /// beams only when it is there.
  const float *box_lo, *box_hi;
  const ShadowGrid* shadow_grids;  ///< one per light, or null: with the BVH only
  std::size_t shadow_grid_count;
  const uint32_t* huge = nullptr;  ///< scene indices (ascending) of the huge spheres
  std::size_t huge_count = 0;
};

/// The view for one call on `isa` (resolved, not Auto); `accel` (and for
/// Auto, the sphere count and the workload) decides whether it carries the BVH.
SceneView view_of(const SceneData& data, Accel accel, Isa isa, Workload w);

}  // namespace raypack::detail
