// Shadow grids: every ray towards a distant light has the same direction, so
// whether it meets a sphere is a 2D question. Seen along the light, a sphere
// is a disc and a ray a point; a ray can only meet the spheres whose disc
// covers its point. A grid over the plane across the light lists, per cell,
// the spheres whose disc (widened by the method's error margin) touches the
// cell; a shadow ray tests only its cell's list with the method's exact test,
// so its answer is the brute-force answer, found with a few tests instead of
// a tree walk.
//
// Baseline code (no xsimd, no ISA flags): built by grid.cpp at commit, one grid
// per light, alongside the BVH; read by the ISA kernels in occluded.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "../bvh/bvh.hpp"

namespace raypack::detail {

struct ShadowGrid {
  /// Spare entries after the last id of `ids` and `big`, so a list reads as
  /// full-width loads (lanes past its end are masked).
  static constexpr std::size_t kPad = 16;
  /// The disc widening, relative to the L1 diagonal of the scene's box: the
  /// BVH's margin for stable and precise (bvh/margin.hpp). Methods with a
  /// larger margin (naive, geometric) do not use the grids.
  static constexpr double kRelativeMargin = 1.0 / 65536.0;
  /// Rays within this of the light's unit vector, per component, use its
  /// grid: up to a hit at distance t they stray at most sqrt(3)·2^-20·t
  /// across it (t <= the box's diagonal plus a radius), which the doubled
  /// margin covers.
  static constexpr float kDirectionTolerance = 1.f / 1048576.f;

  float dir[3] = {0.f, 0.f, 0.f};  ///< the light's to-light direction (unit)
  double e1[3] = {0, 0, 0}, e2[3] = {0, 0, 0};  ///< orthonormal basis of the plane across dir
  double u0 = 0, v0 = 0, inv_cell = 0;  ///< cell of u: (u - u0)·inv_cell clamped to [0, nu - 1], truncated; v alike
  uint32_t nu = 0, nv = 0;              ///< cells per axis; 0: no grid (too many listings), the BVH serves the light
  /// Origins outside this box (the tree's spheres' box, widened) are not
  /// served: the margin assumes an origin within the box's diagonal of every
  /// listed centre (the big list's spheres are tested exactly).
  float box_lo[3] = {0.f, 0.f, 0.f}, box_hi[3] = {0.f, 0.f, 0.f};
  BigVector<uint32_t> cell_start;  ///< nu·nv + 1 offsets into ids
  /// The spheres of each cell as positions in the BVH's leaf rows (Bvh::spheres),
  /// ascending: neighbours in space are neighbours there, so a cell's
  /// spheres share cache lines, which scene indices in random order would not.
  BigVector<int32_t> ids;
  /// Spheres whose disc spans too many cells to list, and the huge ones (a
  /// ground sphere, bvh/huge.hpp): every ray tests them.
  BigVector<int32_t> big;
  std::size_t big_count = 0;

  std::size_t bytes() const {
    return (cell_start.capacity() + ids.capacity() + big.capacity()) * sizeof(uint32_t);
  }
};

// The projection and the cell of a coordinate, shared by the build and the
// query (whose agreement is what makes a point inside a disc find it).
// Internal linkage (static): every unit, baseline or ISA, gets its own copy,
// so the linker cannot hand an AVX-compiled one to the scalar path.

/// Coordinate of point (x, y, z) along the grid axis e.
static inline double shadow_grid_project(const double e[3], double x, double y, double z) {
  return x * e[0] + y * e[1] + z * e[2];
}

/// The cell of coordinate w along an axis starting at w0 with n cells:
/// clamped to the grid, then truncated (floor, for a value >= 0, without a
/// libm call); monotone in w.
static inline uint32_t shadow_grid_cell(double w, double w0, double inv_cell, uint32_t n) {
  double c = (w - w0) * inv_cell;
  c = c > 0.0 ? c : 0.0;
  c = c < double(n - 1) ? c : double(n - 1);
  return uint32_t(c);
}

/// One grid per light (to-light directions light_x/y/z[l], unit) over the
/// spheres of the BVH's leaf rows: the cells span the tree's spheres, the
/// huge ones are in the big list. Throws std::bad_alloc when memory runs out.
std::vector<ShadowGrid> build_shadow_grids(const Bvh& bvh, std::size_t light_count, const float* light_x,
                                           const float* light_y, const float* light_z);

}  // namespace raypack::detail
