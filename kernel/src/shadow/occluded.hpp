// Any-hit of shadow packets through a shadow grid (grid.hpp): each ray looks
// up its cell and runs the method's exact test on that cell's spheres and the
// big ones, 8 spheres at a time. The grid lists every sphere whose disc the
// ray's point could fall in (discs widened by twice the BVH's margin), so the
// answer is the brute-force answer.
#pragma once

#include "../hit_epilog.hpp"
#include "../bvh/interval.hpp"
#include "../bvh/margin.hpp"
#include "../bvh/single.hpp"
#include "../methods/sphere_lanes.hpp"
#include "grid.hpp"

namespace raypack::RAYPACK_ISA {

/// The grid that serves packet `r`, or null: every live ray must go in the
/// grid's direction (to kDirectionTolerance) and start inside its box, and the method's
/// error must be covered by the grid's margin.
template <class Method, class Lane>
inline const detail::ShadowGrid* shadow_grid_for(const detail::SceneView& s, const RayPacket<Lane>& r,
                                                 const MaskOf<Lane>& live) {
  if constexpr (double(BvhMargin<Method>::kRelative) > detail::ShadowGrid::kRelativeMargin) {
    return nullptr;
  } else {
    for (std::size_t l = 0; l < s.shadow_grid_count; ++l) {
      const detail::ShadowGrid& g = s.shadow_grids[l];
      if (g.nu == 0) continue;  // not built: too many listings for 32-bit offsets
      // Within kDirectionTolerance per component (NaN never is): the stream
      // API renormalises directions, which can move the light's vector an ulp.
      using xsimd::abs;
      const Lane tol(detail::ShadowGrid::kDirectionTolerance);
      const MaskOf<Lane> same = ((abs(r.dir.x - Lane(g.dir[0])) <= tol) && (abs(r.dir.y - Lane(g.dir[1])) <= tol)) &&
                                (abs(r.dir.z - Lane(g.dir[2])) <= tol);
      if (!all(same || lanes_not(live))) continue;
      const MaskOf<Lane> inside =
          ((r.org.x >= Lane(g.box_lo[0]) && r.org.x <= Lane(g.box_hi[0])) &&
           (r.org.y >= Lane(g.box_lo[1]) && r.org.y <= Lane(g.box_hi[1]))) &&
          (r.org.z >= Lane(g.box_lo[2]) && r.org.z <= Lane(g.box_hi[2]));
      return all(inside || lanes_not(live)) ? &g : nullptr;
    }
    return nullptr;
  }
}

/// Whether some sphere at leaf positions pos[0, count) other than scene
/// sphere `skip` lies in [tmin, tmax) of one ray.
template <class Method, class C>
inline bool grid_list_occluded(const detail::BvhLeafSpheres& l, const int32_t* pos, std::size_t count,
                            const RayPacket<C>& ray, int32_t skip) {
  constexpr std::size_t CW = kWidth<C>;
  for (std::size_t k = 0; k < count; k += CW) {
    // The positions as int32 bits in float lanes, the form gather() takes.
    const C at = load<C>(reinterpret_cast<const float*>(pos + k));
    const SphereLanes<C> sphere = {{gather(l.cx.data(), at), gather(l.cy.data(), at), gather(l.cz.data(), at)},
                                   gather(l.radius.data(), at), gather(l.radius2.data(), at)};
    C t = ray.tmax;
    MaskOf<C> m = Method::intersect(ray, sphere, ray.tmax, t);
    m = m && first_lanes<C>(count - k);
    if (!any(m)) continue;
    for (uint32_t bits = mask_bits(m); bits != 0; bits &= bits - 1)
      if (l.id[std::size_t(pos[k + unsigned(__builtin_ctz(bits))])] != skip) return true;
  }
  return false;
}

/// A packet whose lanes' cells list at most this many spheres a lane, all
/// told, is tested as a packet (grid_occluded).
inline constexpr std::size_t kPacketCandidates = 4;

/// Lanes of `r` (whose grid is `g`, see shadow_grid_for) for which some
/// sphere other than `skip` lies in [tmin, tmax).
template <class Method, class Lane>
inline MaskOf<Lane> grid_occluded(const detail::ShadowGrid& g, const detail::SceneView& s,
                                  const RayPacket<Lane>& r, const MaskOf<Lane>& live, int32_t skip) {
  using C = ChildLane<Lane>;  // candidates 8 at a time (cells hold a few)
  const detail::BvhLeafSpheres& leaves = s.bvh->spheres;
  constexpr std::size_t W = kWidth<Lane>;
  alignas(64) float ox[W], oy[W], oz[W], dx[W], dy[W], dz[W], tmin[W], tmax[W], on[W], out[W];
  store(r.org.x, ox), store(r.org.y, oy), store(r.org.z, oz), store(r.tmin, tmin), store(r.tmax, tmax);
  store(r.dir.x, dx), store(r.dir.y, dy), store(r.dir.z, dz);
  store(select(live, Lane(1.f), Lane(0.f)), on);
  // Each lane's cell (a point outside the grid's rectangle, where no listed
  // disc can hold it, takes the nearest edge cell: a few needless tests,
  // no wrong answer). The lanes then go in three rounds, each
  // prefetching what the next reads (cell bounds, then the lists, then the
  // spheres), so the cache misses of a packet's rays overlap instead of
  // queueing: a million-sphere grid does not fit in cache.
  std::size_t cell[W];
  uint32_t first[W], last[W];
  for (std::size_t l = 0; l < W; ++l) {
    first[l] = last[l] = 0;
    if (on[l] == 0.f) continue;
    const double x = ox[l], y = oy[l], z = oz[l];
    const uint32_t cu = detail::shadow_grid_cell(detail::shadow_grid_project(g.e1, x, y, z), g.u0, g.inv_cell, g.nu);
    const uint32_t cv = detail::shadow_grid_cell(detail::shadow_grid_project(g.e2, x, y, z), g.v0, g.inv_cell, g.nv);
    cell[l] = std::size_t(cv) * g.nu + cu;
    __builtin_prefetch(g.cell_start.data() + cell[l]);
  }
  for (std::size_t l = 0; l < W; ++l) {
    if (on[l] == 0.f) continue;
    first[l] = g.cell_start[cell[l]], last[l] = g.cell_start[cell[l] + 1];
    __builtin_prefetch(g.ids.data() + first[l]);
  }
  if constexpr (W > 1) {
    // Neighbouring rays mostly share a cell or two. When the lanes' lists
    // are short together, the whole packet is tested against each of their
    // spheres broadcast: a sphere that blocks a lane blocks it in brute force
    // too (the same exact test), and every lane's own list is among them, so
    // the answer is the per-ray one, without a gather per candidate.
    std::size_t cells[W], distinct = 0, listed = 0;
    for (std::size_t l = 0; l < W; ++l) {
      if (on[l] == 0.f) continue;
      std::size_t k = 0;
      while (k < distinct && cells[k] != cell[l]) ++k;
      if (k < distinct) continue;
      cells[distinct++] = cell[l];
      listed += last[l] - first[l];
    }
    if (listed <= kPacketCandidates * W) {
      const MaskOf<Lane> inactive = lanes_not(live);
      MaskOf<Lane> blocked = no_lanes<Lane>();
      auto test = [&](const int32_t* pos, std::size_t count) {
        for (std::size_t k = 0; k < count; ++k) {
          const std::size_t at = std::size_t(pos[k]);
          if (leaves.id[at] == skip) continue;
          const SphereLanes<Lane> sphere = {{Lane(leaves.cx[at]), Lane(leaves.cy[at]), Lane(leaves.cz[at])},
                                            Lane(leaves.radius[at]), Lane(leaves.radius2[at])};
          Lane t = r.tmax;
          const MaskOf<Lane> m = Method::intersect(r, sphere, r.tmax, t);
          if (!any(m)) continue;
          if (occluded_epilog(m, inactive, blocked)) return true;
        }
        return false;
      };
      if (test(g.big.data(), g.big_count)) return blocked;
      for (std::size_t k = 0; k < distinct; ++k) {
        const uint32_t begin = g.cell_start[cells[k]], end = g.cell_start[cells[k] + 1];
        if (test(g.ids.data() + begin, end - begin)) break;
      }
      return blocked;
    }
  }
  for (std::size_t l = 0; l < W; ++l) {
    if (first[l] == last[l]) continue;
    const std::size_t p = std::size_t(g.ids[first[l]]);
    for (const detail::FloatArray* row : {&leaves.cx, &leaves.cy, &leaves.cz, &leaves.radius, &leaves.radius2})
      __builtin_prefetch(row->data() + p);
  }
  for (std::size_t l = 0; l < W; ++l) {
    out[l] = 0.f;
    if (on[l] == 0.f) continue;
    // The ray's own direction (within kDirectionTolerance of the grid's), as brute force tests it.
    const RayPacket<C> ray = {{C(ox[l]), C(oy[l]), C(oz[l])}, {C(dx[l]), C(dy[l]), C(dz[l])}, C(tmin[l]), C(tmax[l])};
    const bool blocked = grid_list_occluded<Method>(leaves, g.big.data(), g.big_count, ray, skip) ||
                         grid_list_occluded<Method>(leaves, g.ids.data() + first[l], last[l] - first[l], ray, skip);
    out[l] = blocked ? 1.f : 0.f;
  }
  return load<Lane>(out) != Lane(0.f);
}

}  // namespace raypack::RAYPACK_ISA
