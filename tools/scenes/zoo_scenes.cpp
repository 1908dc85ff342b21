// The scene zoo: spheres of mixed scales and uneven layouts (a ground sphere
// under small ones, a planet, clusters far apart, a line, large overlapping
// spheres among small ones, radii over six orders of magnitude), each with
// about `count` spheres and deterministic from the seed.
#include <algorithm>
#include <cmath>

#include "scene_parts.hpp"
#include "zoo_scenes.hpp"

namespace raypack::tools {
namespace {

/// A sphere with a random albedo, its channels drawn in order.
Sphere sphere_at(float x, float y, float z, float r, SplitMix64& rng) {
  const float ar = rng.uniform(0.05f, 0.9f), ag = rng.uniform(0.05f, 0.9f), ab = rng.uniform(0.05f, 0.9f);
  return make_sphere(x, y, z, r, ar, ag, ab);
}

std::size_t side_for(std::size_t count) {
  return std::max<std::size_t>(1, std::size_t(std::lround(std::sqrt(double(count)))));
}

/// A random unit vector (uniform on the sphere).
void random_direction(SplitMix64& rng, float (&d)[3]) {
  const float z = rng.uniform(-1.f, 1.f), phi = rng.uniform(0.f, 6.2831853f);
  const float s = std::sqrt(std::max(0.f, 1.f - z * z));
  d[0] = s * std::cos(phi), d[1] = s * std::sin(phi), d[2] = z;
}

}  // namespace

SceneDesc rtiow_scene(std::size_t count, uint64_t seed, bool ground) {
  SceneDesc d;
  const std::size_t side = side_for(count);
  d.name = std::string(ground ? "rtiow-" : "rtiow-bare-") + std::to_string(count);
  SplitMix64 rng{seed};
  d.spheres.reserve(side * side + 4);
  if (ground) {
    d.spheres.push_back(make_sphere(0.f, -1000.f, 0.f, 1000.f, 0.5f, 0.5f, 0.5f));
  }
  // Ray Tracing in One Weekend's final scene: radius 0.2 on a jittered unit
  // grid at height 0.2, three spheres of radius 1 in the middle.
  const int half = int(side / 2);
  for (int a = -half; a < int(side) - half; ++a)
    for (int b = -half; b < int(side) - half; ++b) {
      const float x = float(a) + 0.9f * rng.uniform(), z = float(b) + 0.9f * rng.uniform();
      d.spheres.push_back(sphere_at(x, 0.2f, z, 0.2f, rng));
    }
  for (float x : {0.f, -4.f, 4.f}) d.spheres.push_back(sphere_at(x, 1.f, 0.f, 1.f, rng));
  d.lights = {make_light(-0.3f, -1.f, -0.4f, 6.f)};
  d.camera = make_camera(13.f, 2.f, 3.f, 0.f, 0.f, 0.f, 20.f, 1200, 675);
  return d;
}

SceneDesc planet_scene(std::size_t count, uint64_t seed) {
  SceneDesc d;
  d.name = "planet-" + std::to_string(count);
  SplitMix64 rng{seed};
  // A sphere of the Earth's radius; the camera stands 1.7 above its top.
  constexpr float kPlanet = 6.371e6f;
  d.spheres.push_back(make_sphere(0.f, -kPlanet, 0.f, kPlanet, 0.3f, 0.5f, 0.2f));
  // Small spheres resting on it, on a patch ahead of the camera whose side
  // grows with the count (about four square units each).
  const float patch = 2.f * std::sqrt(float(std::max<std::size_t>(count, 1)));
  for (std::size_t i = 1; i < count; ++i) {
    const float x = rng.uniform(-0.5f, 0.5f) * patch, z = rng.uniform(2.f, 2.f + patch);
    const float r = rng.uniform(0.2f, 0.6f);
    const float drop = (x * x + z * z) / (2.f * kPlanet);  // the surface falls away
    d.spheres.push_back(sphere_at(x, r - drop, z, r, rng));
  }
  d.lights = {make_light(0.4f, -1.f, 0.6f, 6.f)};
  d.camera = make_camera(0.f, 1.7f, 0.f, 0.f, 0.5f, 20.f, 50.f);
  return d;
}

SceneDesc clusters_scene(std::size_t count, uint64_t seed) {
  SceneDesc d;
  d.name = "clusters-" + std::to_string(count);
  SplitMix64 rng{seed};
  // Sixteen balls of radius 4, a 4x4 grid 100 apart; radii shrink with the
  // count so each ball stays about equally full.
  constexpr int kSide = 4;
  constexpr float kBall = 4.f;
  const std::size_t per = std::max<std::size_t>(1, count / (kSide * kSide));
  const float r = std::min(1.2f, kBall * 0.25f * std::cbrt(8.f / float(per)));
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t c = i % (kSide * kSide);
    const float cx = (float(c % kSide) - 1.5f) * 100.f, cy = (float(c / kSide) - 1.5f) * 100.f;
    float dir[3];
    random_direction(rng, dir);
    const float at = kBall * std::cbrt(rng.uniform());
    d.spheres.push_back(sphere_at(cx + dir[0] * at, cy + dir[1] * at, dir[2] * at, r, rng));
  }
  d.lights = {make_light(-1.f, -1.f, -1.f, 6.f)};
  d.camera = make_camera(20.f, 15.f, 380.f, 0.f, 0.f, 0.f, 50.f);
  return d;
}

SceneDesc line_scene(std::size_t count, uint64_t seed) {
  SceneDesc d;
  d.name = "line-" + std::to_string(count);
  SplitMix64 rng{seed};
  // Spheres one unit apart along x, seen from beside its start.
  for (std::size_t i = 0; i < count; ++i)
    d.spheres.push_back(sphere_at(float(i), rng.uniform(-0.1f, 0.1f), rng.uniform(-0.1f, 0.1f), rng.uniform(0.3f, 0.5f), rng));
  d.lights = {make_light(0.3f, -1.f, -0.5f, 6.f)};
  d.camera = make_camera(-4.f, 2.f, 6.f, 12.f, 0.f, 0.f, 50.f);
  return d;
}

SceneDesc overlap_scene(std::size_t count, uint64_t seed) {
  SceneDesc d;
  d.name = "overlap-" + std::to_string(count);
  SplitMix64 rng{seed};
  // Four spheres of radius 3 overlapping about the origin, small ones around
  // and inside them in [-6, 6]^3.
  const float big[4][3] = {{-1.5f, 0.f, 0.f}, {1.5f, 0.f, 0.f}, {0.f, 1.8f, -1.f}, {0.f, -1.2f, 1.f}};
  for (const auto& c : big) d.spheres.push_back(sphere_at(c[0], c[1], c[2], 3.f, rng));
  const float r = std::min(0.2f, 0.2f * std::sqrt(256.f / float(std::max<std::size_t>(count, 1))));
  for (std::size_t i = 4; i < count; ++i)
    d.spheres.push_back(sphere_at(rng.uniform(-6.f, 6.f), rng.uniform(-6.f, 6.f), rng.uniform(-6.f, 6.f),
                                  r * rng.uniform(0.5f, 1.f), rng));
  d.lights = {make_light(-1.f, -1.f, -0.5f, 6.f)};
  d.camera = make_camera(0.f, 2.f, 17.f, 0.f, 0.f, 0.f, 50.f);
  return d;
}

SceneDesc radii_scene(std::size_t count, uint64_t seed) {
  SceneDesc d;
  d.name = "radii-" + std::to_string(count);
  SplitMix64 rng{seed};
  // Radii log-uniform over [1e-3, 1e3]; each sphere 10 to 60 radii from the
  // camera, in a cone ahead of it, so every scale shows at a similar size.
  for (std::size_t i = 0; i < count; ++i) {
    const float r = 1e-3f * std::pow(10.f, 6.f * rng.uniform());
    const float dist = r * rng.uniform(10.f, 60.f);
    const float x = rng.uniform(-0.6f, 0.6f), y = rng.uniform(-0.45f, 0.45f);
    const float len = std::sqrt(x * x + y * y + 1.f);
    d.spheres.push_back(sphere_at(x / len * dist, y / len * dist, -dist / len, r, rng));
  }
  d.lights = {make_light(-0.5f, -1.f, -0.8f, 6.f)};
  d.camera = make_camera(0.f, 0.f, 0.f, 0.f, 0.f, -1.f, 60.f);
  return d;
}

const char* zoo_scene_names() {
  return "rtiow-N, rtiow-bare-N, planet-N, clusters-N, line-N, overlap-N, radii-N";
}

bool zoo_scene(const std::string& prefix, std::size_t count, uint64_t seed, SceneDesc* desc) {
  if (prefix == "rtiow-") *desc = rtiow_scene(count, seed, true);
  else if (prefix == "rtiow-bare-") *desc = rtiow_scene(count, seed, false);
  else if (prefix == "planet-") *desc = planet_scene(count, seed);
  else if (prefix == "clusters-") *desc = clusters_scene(count, seed);
  else if (prefix == "line-") *desc = line_scene(count, seed);
  else if (prefix == "overlap-") *desc = overlap_scene(count, seed);
  else if (prefix == "radii-") *desc = radii_scene(count, seed);
  else return false;
  return true;
}

}  // namespace raypack::tools
