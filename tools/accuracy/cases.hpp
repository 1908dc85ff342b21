// The accuracy stress suite: spheres, one distant light and primary rays per
// case, all as plain floats so the kernel and the quad reference see the same inputs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "quad_sphere.hpp"

namespace raypack::accuracy {

using reference::RefRay;
using reference::RefSphere;

/// How a case's primary ray directions are handed to the kernel.
enum class Directions {
  Unit,    ///< nudged by ulps until their float length is exactly 1 (the kernel's normalisation is the identity)
  Given,   ///< the float rounding of the unit vector, as a caller computes it (float length 1 only by chance)
  Scaled,  ///< the float rounding of the unit vector times a length 10^U(-3, 3), per ray
};
const char* directions_name(Directions d);

struct AccuracyCase {
  std::string name;             ///< the geometry's name, with "/given" or "/scaled" for those directions
  std::string group;            ///< far, tangent, ground, planet, far_origin, inside, shell, touching, terminator
  Directions directions = Directions::Unit;
  double distance_ratio = 0.0;  ///< camera-to-centre distance / radius (0 where not meaningful)
  /// Ray origins a small fraction of a radius from a sphere's surface: a huge
  /// sphere seen from near it, or the gap of a thin shell. No float formula
  /// holds t to a few ulps here (|f|² - r² rounds at ulp(r²), far above
  /// 2 r t ulp(t)); the targets judge `precise` on these.
  bool near_surface = false;
  std::vector<RefSphere> spheres;
  /// Direction the light travels, chosen so the unit vector the scene stores
  /// (-direction / |direction|, rounded to float) has float length exactly 1.
  float light_direction[3] = {0.f, -1.f, 0.f};
  std::vector<RefRay> rays;
};

/// Every case, `rays_per_case` primary rays each, deterministic from `seed`,
/// once per Directions: the same origins, spheres and (up to the rounding of
/// the direction) the same rays. Unit directions have float length exactly 1
/// (sqrt of the float dot product); given and scaled ones are what callers
/// pass. The reference judges each ray from its floats as the kernel gets them.
std::vector<AccuracyCase> build_suite(std::size_t rays_per_case, uint64_t seed);

/// The unit vector raypack::Scene::commit stores for a light direction.
void light_vector(const float direction[3], float out[3]);

}  // namespace raypack::accuracy
