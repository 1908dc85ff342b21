// Deterministic scenes and ray streams for the intersection tests.
#include "stream_fixtures.hpp"

#include <cmath>

namespace raypack::testing {

namespace {
const float kBlack[3] = {0.f, 0.f, 0.f};

/// A uniformly random unit vector (rejection sampling in the cube).
reference::Vec3d random_unit(tools::SplitMix64& rng) {
  for (;;) {
    const reference::Vec3d v{rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f)};
    const double len2 = dot(v, v);
    if (len2 > 1e-4 && len2 <= 1.0) return v * (1.0 / std::sqrt(len2));
  }
}
}  // namespace

std::vector<Sphere> random_spheres(std::size_t count, uint64_t seed) {
  tools::SplitMix64 rng{seed};
  std::vector<Sphere> spheres;
  for (std::size_t i = 0; i < count; ++i) {
    Sphere s = sphere_at(rng.uniform(-4.f, 4.f), rng.uniform(-4.f, 4.f), rng.uniform(-4.f, 4.f),
                         rng.uniform(0.2f, 0.8f));
    for (float& a : s.albedo) a = rng.uniform(0.05f, 0.95f);
    spheres.push_back(s);
  }
  return spheres;
}

StreamRays random_rays(std::size_t count, uint64_t seed, bool random_range) {
  tools::SplitMix64 rng{seed};
  StreamRays rays;
  for (std::size_t i = 0; i < count; ++i) {
    // Aimed at a random point of the spheres' cube, so most rays meet something.
    const float org[3] = {rng.uniform(-8.f, 8.f), rng.uniform(-8.f, 8.f), rng.uniform(-8.f, 8.f)};
    const reference::Vec3d target{rng.uniform(-4.f, 4.f), rng.uniform(-4.f, 4.f), rng.uniform(-4.f, 4.f)};
    const reference::Vec3d to_target = target - reference::from_floats(org);
    const double len = std::exp2(rng.uniform(-2.f, 2.f));
    const reference::Vec3d d = normalize(to_target) * len;
    const float dir[3] = {float(d.x), float(d.y), float(d.z)};
    float t0 = 0.f, t1 = std::numeric_limits<float>::infinity();
    if (random_range) {
      // In units of the direction: up to the target distance, then a span of up to as much again.
      const double reach = length(to_target) / len;
      t0 = float(rng.uniform(0.f, 1.f) * reach);
      t1 = float(t0 + rng.uniform(0.f, 1.f) * reach);
    }
    rays.add(org, dir, t0, t1);
  }
  return rays;
}

StreamRays grazing_rays(const Sphere& sphere, int steps, double step, uint64_t seed) {
  tools::SplitMix64 rng{seed};
  StreamRays rays;
  const reference::Vec3d c = reference::from_floats(sphere.center);
  for (int k = -steps; k <= steps; ++k) {
    // A random direction d and a unit vector u perpendicular to it: the line
    // through c + u·h (h the wanted distance) along d, started 3 radii back.
    const reference::Vec3d d = random_unit(rng);
    const reference::Vec3d u = normalize(cross(d, random_unit(rng)));
    const double h = double(sphere.radius) * (1.0 + k * step);
    const reference::Vec3d o = c + u * h - d * (3.0 * sphere.radius);
    const float org[3] = {float(o.x), float(o.y), float(o.z)};
    const float dir[3] = {float(d.x), float(d.y), float(d.z)};
    rays.add(org, dir);
  }
  return rays;
}

Scene stream_scene(const std::vector<Sphere>& spheres) {
  Scene scene;
  build(spheres, {light_along(-1.f, -1.f, -1.f)}, kBlack, &scene);
  return scene;
}

reference::RefScene stream_ref_scene(const std::vector<Sphere>& spheres) {
  return reference::make_ref_scene(spheres, {light_along(-1.f, -1.f, -1.f)}, kBlack);
}

}  // namespace raypack::testing
