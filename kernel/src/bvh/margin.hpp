// How far outside a sphere's exact surface a method may report a hit, as a
// fraction of the distance from the ray origin: the traversal widens every
// box by that much, so the BVH never culls a sphere the method would hit.
#pragma once

#include "../methods/naive.hpp"
#include "../methods/precise.hpp"
#include "../methods/stable.hpp"

namespace raypack::RAYPACK_ISA {

/// Unknown methods get the widest margin. The quadratic and the lesson's
/// geometric form cancel in c = |f|² - r² (d² = L·L - tca²): a hit can be
/// reported up to sqrt(3·2^-24)·|f| ≈ 2^-11·|f| off the sphere (and the root,
/// a square root of that error, moves t by as much), so 2^-8 leaves 8x room.
template <class Method>
struct BvhMargin {
  static constexpr float kRelative = 1.f / 256.f;
};

/// The perpendicular form errs by a few ulp of |f| across the ray; along the
/// ray a near-tangent root errs by sqrt(ulp)·r but stays in the tangent plane,
/// which leaves the box by only about ulp·r. 2^-16 covers both many times.
template <>
struct BvhMargin<StableMethod> {
  static constexpr float kRelative = 1.f / 65536.f;
};
/// Double arithmetic, t rounded once: tighter than stable.
template <>
struct BvhMargin<PreciseMethod> {
  static constexpr float kRelative = 1.f / 65536.f;
};

}  // namespace raypack::RAYPACK_ISA
