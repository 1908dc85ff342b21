// The scene zoo: mixed scales and uneven layouts, for the benchmarks and
// `raypack render --scene NAME` (names "PREFIX" followed by a sphere count).
#pragma once

#include <string>

#include "scene_desc.hpp"

namespace raypack::tools {

/// Ray Tracing in One Weekend's final-scene layout: a side x side jittered
/// grid (side = round(sqrt(count))) of radius-0.2 spheres, three of radius 1,
/// and (with `ground`) the ground sphere of radius 1000 first; 1200x675,
/// vfov 20 from (13, 2, 3). count 1024 gives 1,028 spheres.
SceneDesc rtiow_scene(std::size_t count, uint64_t seed, bool ground);
/// An Earth-sized sphere seen from 1.7 above its surface, count - 1 small
/// spheres resting on it ahead of the camera.
SceneDesc planet_scene(std::size_t count, uint64_t seed);
/// Sixteen tight balls (radius 4) of spheres, 100 apart.
SceneDesc clusters_scene(std::size_t count, uint64_t seed);
/// Spheres one unit apart along a line, seen from near its start.
SceneDesc line_scene(std::size_t count, uint64_t seed);
/// Four overlapping spheres of radius 3 among count - 4 small ones.
SceneDesc overlap_scene(std::size_t count, uint64_t seed);
/// Radii log-uniform over six orders of magnitude, each sphere 10 to 60
/// radii ahead of the camera.
SceneDesc radii_scene(std::size_t count, uint64_t seed);

/// The zoo's name prefixes, for --help.
const char* zoo_scene_names();
/// The zoo scene `prefix` (e.g. "planet-") with `count` spheres; false if
/// the prefix is not one of the zoo's.
bool zoo_scene(const std::string& prefix, std::size_t count, uint64_t seed, SceneDesc* desc);

}  // namespace raypack::tools
