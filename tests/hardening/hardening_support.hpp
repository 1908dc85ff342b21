// Helpers of the hardening tests: one ray stream traced on every path and
// method, results compared bit for bit across paths and judged against the
// __float128 reference (tests/reference_quad) ("a miss or a right hit, never a wrong hit").
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "isa_paths.hpp"
#include "quad_sphere.hpp"
#include "raypack/raypack.hpp"
#include "render_image.hpp"

namespace raypack::testing {

using reference::RefRay;
using reference::RefSphere;

inline constexpr float kInf = std::numeric_limits<float>::infinity();
inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
/// Rays as owned SoA arrays.
struct Rays {
  std::vector<float> ox, oy, oz, dx, dy, dz, tnear, tfar;
  void add(const RefRay& r);
  RefRay at(std::size_t i) const;
  std::size_t size() const { return ox.size(); }
  RayStream view() const;
};

/// What one path returned for a stream: nearest hits with normals, and occlusion.
struct Traced {
  std::vector<float> t, nx, ny, nz;
  std::vector<int32_t> sphere;
  std::vector<uint8_t> occluded;
};

RefRay ray(float ox, float oy, float oz, float dx, float dy, float dz, float tnear = 0.f,
            float tfar = kInf);
RefSphere sphere(float x, float y, float z, float r);

/// Adds the spheres (asserting success) and commits.
void build_scene(const std::vector<RefSphere>& spheres, Scene* scene);

/// Traces on one path; asserts that both calls succeed.
Traced trace(const Scene& scene, Isa isa, Method method, const Rays& rays, Accel accel = Accel::Auto);

/// Traces with brute force and with the BVH and expects the same bits
/// (raypack.hpp promises it); returns the brute-force result.
Traced trace_both_accels(const Scene& scene, Isa isa, Method method, const Rays& rays);

/// True if every field is the same bit pattern.
bool same_bits(const Traced& a, const Traced& b);

/// The paths this CPU runs (scalar always).
std::vector<Isa> supported_isas();

/// Judges one path's result for ray i against the reference: a hit must be
/// in range, on the sphere, the nearest, with a finite unit normal, and the
/// occlusion flag must agree; a miss is wrong only where the reference hit is
/// clear (margin and range slack well above float rounding) and `miss_allowed`
/// is false. Returns "" if fine, else what is wrong.
std::string judge(const Traced& got, std::size_t i, const RefRay& ray,
                  const std::vector<RefSphere>& spheres, bool miss_allowed);

/// Bit pattern of a float (for messages and bit-exact comparisons).
uint32_t bits(float f);

}  // namespace raypack::testing
