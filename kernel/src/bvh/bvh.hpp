// The wide BVH over spheres as plain data: 8-child nodes with SoA child boxes,
// leaves as runs of SoA sphere rows in tree order, and the brute/BVH choice.
//
// Baseline code (no xsimd, no ISA flags): built by build.cpp at commit, read by
// the ISA traversal in traverse.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "../memory.hpp"
#include "raypack/raypack.hpp"

namespace raypack::detail {

/// Children per node: one AVX2 register of child boxes, half an AVX-512 one.
inline constexpr std::size_t kBvhWidth = 8;
/// Most spheres in one leaf (the builder's SAH usually stops well below).
inline constexpr std::size_t kBvhMaxLeaf = 8;
/// Deepest node level the traversal stack is sized for (the builder switches
/// to median splits before SAH could make a deeper tree).
inline constexpr std::size_t kBvhMaxDepth = 96;

/// A child reference: an inner node index, or (top bit set) a leaf holding
/// spheres [first, first + count) of Bvh::spheres.
struct BvhRef {
  static constexpr uint32_t kLeafBit = 0x80000000u;
  static constexpr uint32_t kCountShift = 27;  // 4 bits of count - 1
  static constexpr uint32_t kFirstMask = (1u << kCountShift) - 1;
  static uint32_t leaf(uint32_t first, uint32_t count) {
    return kLeafBit | ((count - 1) << kCountShift) | first;
  }
  static bool is_leaf(uint32_t ref) { return (ref & kLeafBit) != 0; }
  static uint32_t first(uint32_t ref) { return ref & kFirstMask; }
  static uint32_t count(uint32_t ref) { return ((ref >> kCountShift) & 15u) + 1; }
};

/// One node: the boxes of up to 8 children as SoA rows, so a SIMD register
/// holds one bound of every child. Boxes are rounded outward (they contain
/// every point of their spheres exactly); unused slots past `count` are
/// never read.
struct alignas(64) BvhNode {
  float lo_x[kBvhWidth], hi_x[kBvhWidth];
  float lo_y[kBvhWidth], hi_y[kBvhWidth];
  float lo_z[kBvhWidth], hi_z[kBvhWidth];
  uint32_t child[kBvhWidth];
  uint32_t count;  ///< children in use, 1..8
};

/// The spheres of the leaves in tree order, as SoA rows: the same floats as
/// the scene's arrays (so a method computes bit-identical results) and each
/// sphere's scene index. A leaf is a run [first, first + count) of every row;
/// each row has kPad spare entries after the last sphere, so a leaf reads as
/// one full-width load from its first sphere (lanes past count are unused).
struct BvhLeafSpheres {
  static constexpr std::size_t kPad = 16;
  FloatArray cx, cy, cz, radius, radius2;
  BigVector<int32_t> id;  ///< the builder appends here; the rows follow at the end
  std::size_t count = 0;    ///< spheres, without the padding

  std::size_t bytes() const {
    return (cx.capacity() + cy.capacity() + cz.capacity() + radius.capacity() + radius2.capacity()) *
               sizeof(float) +
           id.capacity() * sizeof(int32_t);
  }
};

struct Bvh {
  BigVector<BvhNode> nodes;  ///< nodes[0] is the root (if any sphere)
  /// Rows [0, tree_count) are the tree's leaves; rows [tree_count,
  /// tree_count + huge_count) the huge spheres (bvh/huge.hpp), which no node
  /// holds and every traversal tests on its own.
  BvhLeafSpheres spheres;
  std::size_t tree_count = 0, huge_count = 0;
  /// The box of the tree's spheres (without the huge ones).
  float root_lo[3] = {0.f, 0.f, 0.f}, root_hi[3] = {0.f, 0.f, 0.f};
  /// Half the radius below which an eighth of the tree's spheres lie: a
  /// packet whose margin over the root box exceeds it widens each box by
  /// its own reach instead (traverse.hpp box_frame).
  float local_margin_above = 0.f;
  std::size_t depth = 0;  ///< node levels, root = 1

  std::size_t bytes() const { return nodes.capacity() * sizeof(BvhNode) + spheres.bytes(); }
};

/// Builds the tree over spheres [0, count) of SoA arrays (binned SAH) on up
/// to `threads` threads (0: all cores), leaving out the huge spheres
/// huge[0, huge_count) (ascending scene indices), whose rows follow the
/// tree's. The tree is the same bytes for any thread count. Throws
/// std::bad_alloc when memory runs out.
std::unique_ptr<Bvh> build_bvh(std::size_t count, const float* cx, const float* cy,
                               const float* cz, const float* radius, const float* radius2,
                               unsigned threads, const uint32_t* huge = nullptr, std::size_t huge_count = 0);

/// What a call does with the scene: renders cull per 16x16 tile (brute
/// force: tile_cull.hpp and shadow/tile_casters.hpp; the BVH: tile scenes,
/// tile_scene.hpp), ray streams do not; streams whose rays all share one
/// origin take brute force's per-sphere constants seen from it
/// (shared_origin.hpp) and the BVH's groups (stream_groups.hpp), the others
/// the BVH's walk (stream_walk.hpp). So each crosses at its own size.
enum class Workload { Render, Stream, OneOriginStream };

/// Renders of scenes with more spheres than this are faster through the BVH,
/// per ISA: the sphere count where random-N renders (1024x768, Lambert and
/// shadows, one thread) through brute force and through the BVH take the same
/// time. Wider lanes keep brute force ahead for longer, because a tile's
/// culled list and shadow casters leave it few spheres a packet.
inline constexpr std::size_t kBvhCrossoverAvx512 = 768;
inline constexpr std::size_t kBvhCrossoverAvx2 = 512;
inline constexpr std::size_t kBvhCrossoverScalar = 128;
/// Ray streams (intersect, occluded) cull nothing per tile, so every ray
/// tests every sphere by brute force and the BVH pays off at far fewer
/// spheres than in a render: for scattered rays, where uniformly random
/// rays through random-N's box take the same time both ways (one thread);
/// for rays from one origin, where a 1024x200 grid of camera rays does.
inline constexpr std::size_t kStreamCrossoverSimd = 16;
inline constexpr std::size_t kOneOriginStreamCrossoverSimd = 64;
inline constexpr std::size_t kStreamCrossoverScalar = 16;

inline std::size_t crossover_for(Isa isa, Workload w = Workload::Render) {
  if (w == Workload::Stream) return isa == Isa::Scalar ? kStreamCrossoverScalar : kStreamCrossoverSimd;
  if (w == Workload::OneOriginStream) return isa == Isa::Scalar ? kStreamCrossoverScalar : kOneOriginStreamCrossoverSimd;
  return isa == Isa::Scalar ? kBvhCrossoverScalar : isa == Isa::Avx2 ? kBvhCrossoverAvx2 : kBvhCrossoverAvx512;
}

/// Whether `accel` uses the BVH. Auto looks at the scene's shape: the
/// spheres other than the huge ones (bvh/huge.hpp), which brute force and
/// the BVH both test on their own for every ray, against the crossover of
/// the ISA the call runs on and what it does.
inline bool uses_bvh(Accel accel, std::size_t sphere_count, std::size_t huge_count, Isa isa, Workload w) {
  if (accel == Accel::Brute) return false;
  if (accel == Accel::Bvh) return true;
  return sphere_count - huge_count > crossover_for(isa, w);
}

}  // namespace raypack::detail
