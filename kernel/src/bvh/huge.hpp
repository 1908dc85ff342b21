// Spheres far larger than the rest of their scene (a ground sphere under
// small ones, a planet): kept out of the BVH's tree and the shadow grids'
// cells and tested on their own by every ray, so the boxes, cells and error
// margins are sized by the spheres that are many, not by the one that is big.
//
// Baseline code (no xsimd, no ISA flags): run at commit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace raypack::detail {

/// A sphere is huge when its radius is more than kHugeFactor times the
/// scene's typical radius: the radius below which kTypicalShare of the
/// spheres lie (so a scene of many small spheres and a few big ones types by
/// the small ones).
inline constexpr float kHugeFactor = 64.f;
inline constexpr double kTypicalShare = 0.875;
/// At most this many spheres are huge (every ray tests each of them); a
/// scene with more candidates has none: its sizes are spread, not outlying.
inline constexpr std::size_t kMaxHuge = 8;

/// The scene indices (ascending) of the huge spheres among radius[0, count).
std::vector<uint32_t> find_huge_spheres(std::size_t count, const float* radius);

/// The typical radius (see kTypicalShare) of radius[0, count); 0 when empty.
float typical_radius(std::size_t count, const float* radius);

}  // namespace raypack::detail
