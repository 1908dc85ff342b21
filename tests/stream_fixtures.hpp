// Deterministic scenes and ray streams for the intersection tests: random
// spheres, random rays of any length, rays grazing a sphere.
#pragma once

#include <vector>

#include "test_support.hpp"

namespace raypack::testing {

/// `count` spheres in [-4, 4]^3 with radii in [0.2, 0.8] (overlaps allowed).
std::vector<Sphere> random_spheres(std::size_t count, uint64_t seed);

/// `count` rays from [-8, 8]^3 towards random points of [-4, 4]^3, with
/// directions of length 0.25 to 4; t range [0, +inf) unless `random_range`,
/// then a random [tnear, tfar] around the distance to that point.
StreamRays random_rays(std::size_t count, uint64_t seed, bool random_range = false);

/// Rays whose line passes the sphere's centre at distance radius·(1 + k·step)
/// for k in [-steps, steps], from random directions: tangent and nearly so.
StreamRays grazing_rays(const Sphere& sphere, int steps, double step, uint64_t seed);

/// A committed scene of these spheres with one light and a black background.
Scene stream_scene(const std::vector<Sphere>& spheres);
reference::RefScene stream_ref_scene(const std::vector<Sphere>& spheres);

}  // namespace raypack::testing
