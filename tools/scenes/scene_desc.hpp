// A scene as plain data (spheres, lights, camera, background) before it
// becomes a raypack::Scene: what JSON files and built-in scenes produce.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "raypack/raypack.hpp"

namespace raypack::tools {

/// Scratchapixel's default background colour, used where a scene names none.
inline constexpr float kDefaultBackground[3] = {0.235294f, 0.67451f, 0.843137f};

struct SceneDesc {
  std::string name;
  std::vector<Sphere> spheres;
  std::vector<DistantLight> lights;
  float background[3] = {kDefaultBackground[0], kDefaultBackground[1], kDefaultBackground[2]};
  Camera camera;
};

/// Adds everything to `scene` and commits it.
Status build_scene(const SceneDesc& desc, Scene* scene);

/// Built-in scenes: "default" (the lesson's setting), "random-N" (N spheres,
/// deterministic from `seed`), "points-N" (Embree's point_geometry tutorial
/// layout: radius 0.02 to 0.15 in [-2, 2]^3). False if the name is unknown.
bool builtin_scene(const std::string& name, uint64_t seed, SceneDesc* desc);
/// Names for --help.
const char* builtin_scene_names();

/// The lesson's setting: a handful of grey (0.18) spheres and one coloured
/// sphere on a large ground sphere, one distant light.
SceneDesc default_scene();
/// `count` spheres scattered in a cube that grows with the count, radii
/// shrinking so the image stays about equally full; deterministic from seed.
SceneDesc random_scene(std::size_t count, uint64_t seed);
/// Embree's point_geometry tutorial layout with `count` spheres.
SceneDesc points_scene(std::size_t count, uint64_t seed);

/// splitmix64: a small, fast generator with the same stream on every platform.
struct SplitMix64 {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  /// Uniform float in [0, 1) with 24 random bits.
  float uniform() { return float(next() >> 40) * (1.f / 16777216.f); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
};

}  // namespace raypack::tools
