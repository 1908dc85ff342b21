// An independent ray/sphere reference in __float128 for the hardening tests:
// exact enough to judge hostile inputs (huge, tiny, far) that float and double
// formulas cannot, and sharing no code with the kernel.
#pragma once

#include <cstddef>
#include <vector>

namespace raypack::hardening {

using Quad = __float128;

struct QuadRay {
  float org[3], dir[3];
  float tnear, tfar;  ///< inclusive range, in units of dir (as the stream API)
};

struct QuadSphere {
  float center[3];
  float radius;
};

/// The entry or exit of a ray into one sphere, and how far from the decision
/// the inputs are: `margin` is the discriminant over r² (1 through the centre,
/// 0 tangent), `t_slack` the distance of t from the nearest range end, in t units.
struct QuadHit {
  bool hit = false;
  Quad t = 0;
  double margin = 0;
  double t_slack = 0;
};

Quad quad_sqrt(Quad v);

/// Nearest root of |o + t·d - c| = r with t in [tnear, tfar] (the far root when
/// the origin is inside), or no hit.
QuadHit quad_intersect(const QuadRay& ray, const QuadSphere& sphere);

/// Nearest over all spheres; `index` gets the lowest index among exactly equal t.
QuadHit quad_nearest(const QuadRay& ray, const std::vector<QuadSphere>& spheres, long* index);

/// | |o + t·d - c| - r | relative to max(r, |o - c|, coordinate spacing): how far a reported hit
/// point lies from the sphere's surface.
double quad_surface_error(const QuadRay& ray, const QuadSphere& sphere, float t);

}  // namespace raypack::hardening
