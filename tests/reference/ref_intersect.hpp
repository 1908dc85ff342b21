// Double-precision reference for ray/sphere hits: both roots, the nearest hit,
// any hit, and a judgement of how far float rounding could move the answer.
// Independent of the kernel: textbook geometry in double, no shared code.
#pragma once

#include <limits>
#include <vector>

#include "raypack/raypack.hpp"
#include "reference/ref_math.hpp"

namespace raypack::reference {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct RefSphere {
  Vec3d center;
  double radius = 1.0;
  Vec3d albedo{0.18, 0.18, 0.18};
};

/// L points towards the light (unit); radiance is intensity * colour (no 1/pi).
struct RefLight {
  Vec3d to_light;
  Vec3d radiance;
};

struct RefScene {
  std::vector<RefSphere> spheres;
  std::vector<RefLight> lights;
  Vec3d background;
};

/// The scene's float inputs, widened to double (exactly).
RefScene make_ref_scene(const std::vector<Sphere>& spheres, const std::vector<DistantLight>& lights,
                        const float background[3]);

/// A ray with any non-zero direction; t is in units of that direction, and
/// the accepted range [tnear, tfar] is closed.
struct RefRay {
  Vec3d org, dir;
  double tnear = 0.0;
  double tfar = kInf;
};

/// Where a ray's line meets a sphere. `margin` = (distance of the line from
/// the centre - r) / r: negative for lines through the sphere, about 0 for
/// tangent ones, positive for misses.
struct RefRoots {
  bool meets = false;
  double t0 = kInf, t1 = kInf;  ///< t0 <= t1
  double margin = kInf;
};
RefRoots ref_roots(const RefRay& ray, const RefSphere& sphere);

struct RefHit {
  int sphere = -1;  ///< -1: no hit
  double t = kInf;
  Vec3d normal;  ///< unit, outward
};

/// Nearest root in [tnear, tfar] over all spheres; among equal t the lowest index.
RefHit ref_nearest(const std::vector<RefSphere>& spheres, const RefRay& ray);
/// True if any sphere has a root in [tnear, tfar].
bool ref_any_hit(const std::vector<RefSphere>& spheres, const RefRay& ray);

/// Reasons a float kernel may legitimately disagree with the reference:
/// `tangent`: the line passes within band·r of some sphere's surface;
/// `boundary`: a root lies within band·scale of tnear or tfar;
/// `tie`: two spheres' accepted roots lie within band·scale of each other.
struct RefDoubt {
  bool tangent = false, boundary = false, tie = false;
  bool any() const { return tangent || boundary || tie; }
};
RefDoubt ref_doubt(const std::vector<RefSphere>& spheres, const RefRay& ray, double band);

}  // namespace raypack::reference
