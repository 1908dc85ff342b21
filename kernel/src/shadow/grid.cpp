// Builds the shadow grids (grid.hpp): project every sphere along the light,
// widen its disc by the margin, and list it in every cell the disc's square
// touches (or in the big list when that is many cells). Two passes (count,
// fill), spheres in leaf order, so the grid depends only on the scene (the
// BVH is the same for any thread count).
#include "grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "../basis.hpp"

namespace raypack::detail {
namespace {

/// A disc whose square covers more cells than this goes to the big list.
constexpr uint64_t kMaxCellsPerSphere = 64;
/// A grid with a cell listing more spheres than this is not kept.
constexpr uint32_t kMaxCellList = 256;
/// About this many cells per sphere, and at most this many cells per axis.
constexpr double kCellsPerSphere = 2.0;
constexpr double kMaxCellsPerAxis = 8192.0;

struct Projected {
  double u, v, r;  ///< centre in the plane, widened radius
};

ShadowGrid build_one(const BvhLeafSpheres& leaves, std::size_t tree_count, const float to_light[3],
                     const double box_lo[3], const double box_hi[3]) {
  const std::size_t count = leaves.count;
  const float *cx = leaves.cx.data(), *cy = leaves.cy.data(), *cz = leaves.cz.data(), *radius = leaves.radius.data();
  ShadowGrid g;
  for (int k = 0; k < 3; ++k) g.dir[k] = to_light[k];
  // Basis across the light, in double.
  double d[3] = {to_light[0], to_light[1], to_light[2]};
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  for (double& c : d) c /= len;
  double e1[3], e2[3];
  basis_across(d, e1, e2);
  for (int k = 0; k < 3; ++k) g.e1[k] = e1[k], g.e2[k] = e2[k];

  // The margin: the method's error bound for any origin in the (slightly
  // widened) box, doubled to cover rays up to kDirectionTolerance off the
  // light's direction, plus the rounding of these double projections.
  double diagonal = 0.0, largest = 0.0;
  for (int k = 0; k < 3; ++k) {
    diagonal += box_hi[k] - box_lo[k];
    largest = std::max({largest, std::fabs(box_lo[k]), std::fabs(box_hi[k])});
  }
  const double margin = 2.0 * ShadowGrid::kRelativeMargin * diagonal + 0x1p-40 * largest + 1e-30;
  // Clamped to the float range first (a double past it has no float value).
  const double top = std::numeric_limits<float>::max();
  for (int k = 0; k < 3; ++k)
    g.box_lo[k] = float(std::max(-top, box_lo[k])), g.box_hi[k] = float(std::min(top, box_hi[k]));

  BigVector<Projected> p(count);
  double umin = std::numeric_limits<double>::infinity(), vmin = umin, umax = -umin, vmax = -umin;
  // The grid spans the tree's spheres only: the huge ones (rows from
  // tree_count on) go to the big list, and would stretch the cells.
  for (std::size_t i = 0; i < count; ++i) {
    const double x = cx[i], y = cy[i], z = cz[i];
    p[i] = {shadow_grid_project(e1, x, y, z), shadow_grid_project(e2, x, y, z), double(radius[i]) + margin};
    if (i >= tree_count) continue;
    umin = std::min(umin, p[i].u - p[i].r), umax = std::max(umax, p[i].u + p[i].r);
    vmin = std::min(vmin, p[i].v - p[i].r), vmax = std::max(vmax, p[i].v + p[i].r);
  }
  const double wu = umax - umin, wv = vmax - vmin;
  double cell = std::sqrt(wu * wv / (kCellsPerSphere * double(tree_count)));
  cell = std::max({cell, wu / kMaxCellsPerAxis, wv / kMaxCellsPerAxis, 1e-300});
  g.u0 = umin, g.v0 = vmin, g.inv_cell = 1.0 / cell;
  g.nu = uint32_t(std::min(kMaxCellsPerAxis, std::floor(wu * g.inv_cell))) + 1;
  g.nv = uint32_t(std::min(kMaxCellsPerAxis, std::floor(wv * g.inv_cell))) + 1;

  // The cells a disc's square covers, by the query's own cell function
  // (monotone), so a point inside a disc lands in a cell the disc is listed in.
  struct Span {
    uint32_t u0, u1, v0, v1;
  };
  auto span = [&](const Projected& q) {
    return Span{shadow_grid_cell(q.u - q.r, g.u0, g.inv_cell, g.nu),
                shadow_grid_cell(q.u + q.r, g.u0, g.inv_cell, g.nu),
                shadow_grid_cell(q.v - q.r, g.v0, g.inv_cell, g.nv),
                shadow_grid_cell(q.v + q.r, g.v0, g.inv_cell, g.nv)};
  };
  auto is_big = [&](std::size_t i, const Span& s) {
    return i >= tree_count || uint64_t(s.u1 - s.u0 + 1) * uint64_t(s.v1 - s.v0 + 1) > kMaxCellsPerSphere;
  };
  const std::size_t cells = std::size_t(g.nu) * g.nv;
  g.cell_start.assign(cells + 1, 0);
  uint64_t listed = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const Span s = span(p[i]);
    if (is_big(i, s)) {
      ++g.big_count;
      continue;
    }
    listed += uint64_t(s.u1 - s.u0 + 1) * uint64_t(s.v1 - s.v0 + 1);
    for (uint32_t v = s.v0; v <= s.v1; ++v)
      for (uint32_t u = s.u0; u <= s.u1; ++u) ++g.cell_start[std::size_t(v) * g.nu + u + 1];
  }
  if (listed + ShadowGrid::kPad > std::numeric_limits<uint32_t>::max()) {
    // More listings than 32-bit offsets hold (tens of millions of spheres
    // spanning many cells): no grid (nu = 0); the BVH serves this light's rays.
    return ShadowGrid{};
  }
  for (std::size_t c = 0; c < cells; ++c) g.cell_start[c + 1] += g.cell_start[c];
  g.ids.assign(g.cell_start[cells] + ShadowGrid::kPad, 0);
  g.big.assign(g.big_count + ShadowGrid::kPad, 0);
  BigVector<uint32_t> fill(g.cell_start.begin(), g.cell_start.end() - 1);
  std::size_t nbig = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const Span s = span(p[i]);
    if (is_big(i, s)) {
      g.big[nbig++] = int32_t(i);
      continue;
    }
    for (uint32_t v = s.v0; v <= s.v1; ++v)
      for (uint32_t u = s.u0; u <= s.u1; ++u) g.ids[fill[std::size_t(v) * g.nu + u]++] = int32_t(i);
  }
  // The margin is the method's error over the whole box: where spheres far
  // smaller than the box crowd near each other (radii over many orders of
  // magnitude), their widened discs pile up in a few cells, which every ray
  // there would walk. Such a light gets no grid; the BVH, whose margins are
  // per box, serves its rays.
  for (std::size_t c = 0; c < cells; ++c)
    if (g.cell_start[c + 1] - g.cell_start[c] > kMaxCellList) return ShadowGrid{};
  return g;
}

}  // namespace

std::vector<ShadowGrid> build_shadow_grids(const Bvh& bvh, std::size_t light_count, const float* light_x,
                                           const float* light_y, const float* light_z) {
  std::vector<ShadowGrid> grids;
  const BvhLeafSpheres& leaves = bvh.spheres;
  const std::size_t count = bvh.tree_count;
  if (count == 0) return grids;
  const float *cx = leaves.cx.data(), *cy = leaves.cy.data(), *cz = leaves.cz.data(), *radius = leaves.radius.data();
  // The tree's spheres' box, widened by 2^-10 of its size (origins just off
  // a surface stay inside). With huge spheres it is widened by its largest
  // side instead: the shadow rays from a ground around the small spheres
  // start outside their box, and the margin this costs is a few times the
  // box's, not the ground's.
  double lo[3], hi[3];
  const float* c[3] = {cx, cy, cz};
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::numeric_limits<double>::infinity(), hi[k] = -lo[k];
    for (std::size_t i = 0; i < count; ++i)
      lo[k] = std::min(lo[k], double(c[k][i]) - radius[i]), hi[k] = std::max(hi[k], double(c[k][i]) + radius[i]);
  }
  const double side = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  for (int k = 0; k < 3; ++k) {
    const double pad = bvh.huge_count != 0 ? side : (hi[k] - lo[k]) * 0x1p-10 + 1e-30;
    lo[k] -= pad, hi[k] += pad;
  }
  grids.reserve(light_count);
  for (std::size_t l = 0; l < light_count; ++l) {
    const float to_light[3] = {light_x[l], light_y[l], light_z[l]};
    grids.push_back(build_one(leaves, count, to_light, lo, hi));
  }
  return grids;
}

}  // namespace raypack::detail
