// Double-precision reference renderer: the pinhole camera of raypack.hpp,
// Lambert shading with shadow rays or the facing ratio, background for misses.
// Written from the conventions in the public header, sharing no kernel code.
#pragma once

#include <cstdint>
#include <vector>

#include "reference/ref_intersect.hpp"

namespace raypack::reference {

/// The camera frame: forward = normalize(look_at - pos), right =
/// normalize(cross(forward, up)), true up = cross(right, forward).
struct RefCamera {
  Vec3d pos, forward, right, up;
  double half_width = 0.0, half_height = 0.0;  ///< tan of the half angles
  uint32_t width = 0, height = 0;
};
RefCamera make_ref_camera(const Camera& camera);

/// Unit direction through the centre (x + 0.5, y + 0.5) of pixel (x, y); row 0 is the top.
Vec3d ref_pixel_dir(const RefCamera& camera, uint32_t x, uint32_t y);

struct RefShadeOptions {
  Shading shading = Shading::Lambert;
  bool shadows = true;
  /// Relative band within which a primary or shadow ray counts as doubtful
  /// (near a silhouette, a shadow edge or a contact point); shadow rays also
  /// allow for the float error of the hit point they start from.
  double band = 1e-4;
};

/// A reference pixel: `rgb` is the exact answer, [low, high] the range a
/// correct float kernel can give. Where a shadow ray passes within the band
/// of a sphere, that light may be seen or blocked: `low` counts it blocked,
/// `high` lit. Both also allow for the float error of the unit normal, which
/// grows towards the silhouette (see ref_normal_error). Where the primary
/// ray itself is doubtful (silhouette, contact of two spheres) no bound
/// holds and `doubtful` is set.
struct RefPixel {
  Vec3d rgb, low, high;
  bool doubtful = false;
  bool shadow_doubtful = false;  ///< some light's visibility is within the band
};

/// Bound on the error of a unit normal a float kernel builds for this hit:
/// a few float epsilons of |o - c| / r (f = o - c is rounded, and the
/// perpendicular part of f is what the normal is made of), divided by the
/// cosine of incidence (the half chord sqrt(r² - |perp|²) loses precision as
/// the ray grazes the sphere).
double ref_normal_error(const RefRay& ray, const RefSphere& sphere, const RefHit& hit);

/// Colour seen along one primary ray (t from 0).
RefPixel ref_shade(const RefScene& scene, const RefRay& ray, const RefShadeOptions& options);
/// The whole image, row by row from the top.
std::vector<RefPixel> ref_render(const RefScene& scene, const Camera& camera, const RefShadeOptions& options);

}  // namespace raypack::reference
