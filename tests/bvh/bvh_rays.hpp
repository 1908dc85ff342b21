// Ray sets and the brute-vs-BVH comparison shared by the BVH tests.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace raypack::testing {

/// Groups of 16 rays from one origin with nearby directions (what the camera
/// makes: the BVH's beam path), aimed at random points of [lo, hi]^3.
StreamRays camera_like_rays(std::size_t groups, float lo, float hi, float distance, uint64_t seed);
/// Rays from random points in [lo, hi]^3 in random directions (the single-ray path),
/// some with a finite tfar and some starting at tnear > 0.
StreamRays scattered_rays(std::size_t count, float lo, float hi, uint64_t seed);
/// Parallel rays (a distant light's shadow rays) from random points in [lo, hi]^3.
StreamRays parallel_rays(std::size_t count, float lo, float hi, const float dir[3], uint64_t seed);

/// Nearest hits and occlusion through Accel::Brute and Accel::Bvh must be
/// identical: same sphere, same bits of t and of the normal, same flags.
/// Returns how many rays hit (so a test can check it exercised something).
std::size_t expect_bvh_matches_brute(const Scene& scene, Isa isa, Method method, const StreamRays& rays,
                                     const std::string& what);

}  // namespace raypack::testing
