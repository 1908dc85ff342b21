// Built-in scenes shared by the command line, the tests and the benchmarks.
#include <cmath>
#include <cstdlib>

#include "scene_desc.hpp"
#include "scene_parts.hpp"
#include "zoo_scenes.hpp"

namespace raypack::tools {

Status build_scene(const SceneDesc& desc, Scene* scene) {
  for (const Sphere& s : desc.spheres)
    if (Status st = scene->add_sphere(s); !st.ok()) return st;
  for (const DistantLight& l : desc.lights)
    if (Status st = scene->add_distant_light(l); !st.ok()) return st;
  if (Status st = scene->set_background(desc.background[0], desc.background[1], desc.background[2]); !st.ok())
    return st;
  return scene->commit();
}

SceneDesc default_scene() {
  SceneDesc d;
  d.name = "default";
  d.spheres = {
      make_sphere(0.f, -1000.f, 0.f, 1000.f),  // ground
      make_sphere(-2.2f, 1.f, -0.5f, 1.f),
      make_sphere(0.f, 1.f, 0.f, 1.f, 0.8f, 0.25f, 0.1f),  // the coloured one
      make_sphere(2.2f, 1.f, -0.5f, 1.f),
      make_sphere(-1.1f, 0.4f, 1.8f, 0.4f),
      make_sphere(1.2f, 0.5f, 2.0f, 0.5f),
  };
  d.lights = {make_light(-1.f, -1.5f, -1.f, 8.f)};
  d.camera = make_camera(0.f, 2.2f, 7.5f, 0.f, 0.8f, 0.f, 40.f);
  return d;
}

SceneDesc random_scene(std::size_t count, uint64_t seed) {
  SceneDesc d;
  d.name = "random-" + std::to_string(count);
  SplitMix64 rng{seed};
  // Keep the expected coverage of the view similar for every count: spheres
  // in [-2, 2]^3 with radii scaling like count^(-1/2) of a 64-sphere scene.
  const float scale = std::sqrt(64.f / float(count > 0 ? count : 1));
  d.spheres.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const float x = rng.uniform(-2.f, 2.f), y = rng.uniform(-2.f, 2.f), z = rng.uniform(-2.f, 2.f);
    const float r = std::fmin(rng.uniform(0.1f, 0.4f) * scale, 0.4f);
    d.spheres.push_back(make_sphere(x, y, z, r, rng.uniform(0.05f, 0.9f), rng.uniform(0.05f, 0.9f),
                                    rng.uniform(0.05f, 0.9f)));
  }
  d.lights = {make_light(-1.f, -1.f, -1.f, 6.f)};
  d.camera = make_camera(0.f, 0.f, 7.f, 0.f, 0.f, 0.f, 45.f);
  return d;
}

SceneDesc points_scene(std::size_t count, uint64_t seed) {
  SceneDesc d;
  d.name = "points-" + std::to_string(count);
  SplitMix64 rng{seed};
  d.spheres.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const float x = rng.uniform(-2.f, 2.f), y = rng.uniform(-2.f, 2.f), z = rng.uniform(-2.f, 2.f);
    d.spheres.push_back(make_sphere(x, y, z, rng.uniform(0.02f, 0.15f)));
  }
  d.lights = {make_light(1.f, -1.f, -1.f, 4.f)};
  d.background[0] = d.background[1] = d.background[2] = 0.f;
  d.camera = make_camera(1.5f, 1.5f, -1.5f, 0.f, 0.f, 0.f, 90.f);
  return d;
}

const char* builtin_scene_names() {
  static const std::string names =
      std::string("default, random-N, points-N, ") + zoo_scene_names() + " (N spheres)";
  return names.c_str();
}

bool builtin_scene(const std::string& name, uint64_t seed, SceneDesc* desc) {
  if (name == "default") {
    *desc = default_scene();
    return true;
  }
  // Longest prefixes first: "rtiow-bare-" before "rtiow-".
  for (const char* prefix : {"random-", "points-", "rtiow-bare-", "rtiow-", "planet-", "clusters-", "line-",
                             "overlap-", "radii-"}) {
    const std::string p(prefix);
    if (name.compare(0, p.size(), p) != 0) continue;
    const std::string digits = name.substr(p.size());
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
      return false;
    const std::size_t n = std::strtoul(digits.c_str(), nullptr, 10);
    if (p == "random-") *desc = random_scene(n, seed);
    else if (p == "points-") *desc = points_scene(n, seed);
    else return zoo_scene(p, n, seed, desc);
    return true;
  }
  return false;
}

}  // namespace raypack::tools
