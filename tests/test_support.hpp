// Helpers shared by the test files: the ISA parameter list, ray and hit
// streams as owned SoA arrays, scene building, float bit comparisons.
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "isa_paths.hpp"
#include "raypack/raypack.hpp"
#include "render_image.hpp"
#include "reference/ref_intersect.hpp"
#include "scenes/scene_desc.hpp"

namespace raypack::testing {

inline uint32_t float_bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

/// Number of floats whose bits differ between two images of the same size.
inline std::size_t differing_floats(const std::vector<float>& a, const std::vector<float>& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += float_bits(a[i]) != float_bits(b[i]);
  return n;
}

/// Distance in units in the last place between a float and a double value,
/// measured at the double's magnitude (ulp of float at |expected|).
double ulps_from(float got, double expected);

/// Caller rays as owned SoA arrays; `view()` is what raypack::intersect takes.
struct StreamRays {
  std::vector<float> ox, oy, oz, dx, dy, dz, tnear, tfar;
  std::size_t size() const { return ox.size(); }
  void add(const float org[3], const float dir[3], float t0 = 0.f,
           float t1 = std::numeric_limits<float>::infinity());
  RayStream view() const;
  /// Ray i widened to double, as the reference takes it.
  reference::RefRay ref(std::size_t i) const;
};

/// Hits of one intersect call. Arrays are allocated with kGuard extra
/// entries holding sentinels, so a kernel writing past `count` is caught.
struct StreamHits {
  static constexpr std::size_t kGuard = 32;
  static constexpr float kSentinel = -12345.f;
  std::size_t count = 0;
  std::vector<float> t, nx, ny, nz;
  std::vector<int32_t> sphere;
  explicit StreamHits(std::size_t n);
  HitStream view(bool normals = true);
  bool guards_intact() const;
};

/// Runs raypack::intersect on a path and returns the hits (asserting success).
StreamHits intersect_all(const Scene& scene, Isa isa, Method method, const StreamRays& rays);
/// Runs raypack::occluded; guard bytes past `count` must stay 0xAB.
std::vector<uint8_t> occluded_all(const Scene& scene, Isa isa, Method method, const StreamRays& rays);

/// Adds spheres and lights, sets the background, commits; fails the test on error.
void build(const std::vector<Sphere>& spheres, const std::vector<DistantLight>& lights,
           const float background[3], Scene* scene);
reference::RefScene ref_scene_of(const tools::SceneDesc& desc);

Sphere sphere_at(float x, float y, float z, float radius);
DistantLight light_along(float dx, float dy, float dz, float intensity = 1.f);

/// A committed raypack::Scene from a description; fails the test on error.
Scene scene_of(const tools::SceneDesc& desc);

}  // namespace raypack::testing
