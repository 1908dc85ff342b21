// Ray/sphere reference in __float128 from the exact float inputs: hit or miss,
// t, normal, and the band of rays the float inputs themselves cannot decide.
// The accuracy tests, the `raypack accuracy` harness and the hardening tests
// all judge the kernel against it.
//
// The interface uses only float and double, so callers need no quadmath.
#pragma once

#include <cstddef>

namespace raypack::reference {

/// A ray exactly as the caller hands it to the kernel (any direction length).
struct RefRay {
  float org[3];
  float dir[3];
  float tnear;
  float tfar;
};

struct RefSphere {
  float center[3];
  float radius;
};

/// One sphere, computed in quad and rounded to double at the end.
///
/// margin = |perp| - radius, where perp is the centre's offset from the ray's
/// line; the ray's line meets the sphere iff margin <= 0.
/// band = first-order change of margin when every float input (origin,
/// direction, centre, radius) moves by half an ulp in the worst direction:
///   band = 1/2 sum_i |perp_i|/|perp| (ulp(o_i) + ulp(c_i) + |t_foot| ulp(d_i)) + 1/2 ulp(r).
/// |margin| <= band means real-valued scenes that round to these same floats
/// include both a hit and a miss: the inputs cannot decide, so neither answer
/// is wrong.
struct RefSphereHit {
  bool hit = false;            ///< a root lies in [tnear, tfar]
  double t = 0.0;              ///< the nearest such root
  double normal[3] = {0, 0, 0};  ///< unit outward normal at that root
  double margin = 0.0;
  double band = 0.0;
  double t_foot = 0.0;         ///< parameter of the point closest to the centre
  /// First-order change of t under the same half-ulp input moves: how far the
  /// float inputs themselves pin t down (large near tangency, where dt/dmargin
  /// = |perp| / half-chord, and where t is small against |o| and |c|).
  double t_band = 0.0;
  /// The same for the normal's direction (radians): the hit point's sideways
  /// move over the radius.
  double normal_band = 0.0;
  bool origin_inside = false;  ///< |o - c| < r, exactly
  /// (r² - |perp|²) / r²: 1 through the centre, 0 tangent, negative for a miss.
  double depth = 0.0;
  /// For a hit, the distance (t units times |dir|) from t to the nearer end
  /// of [tnear, tfar]; infinite ends give infinity.
  double range_slack = 0.0;
};

RefSphereHit ref_ray_sphere(const RefRay& ray, const RefSphere& sphere);

/// Nearest hit over spheres (`skip` is left out, -1 for none).
struct RefNearest {
  int sphere = -1;
  double t = 0.0;
  double normal[3] = {0, 0, 0};
  double t_band = 0.0;       ///< the hit sphere's t_band
  double normal_band = 0.0;  ///< the hit sphere's normal_band
  double depth = 0.0;        ///< the hit sphere's depth
  double range_slack = 0.0;  ///< the hit sphere's range_slack
  /// Some sphere's hit/miss lies inside its band, or two spheres' hits are
  /// closer in t than their bands: the float inputs cannot decide the answer.
  bool undecidable = false;
  /// Only the hit/miss decision of the sphere found (or, for a miss, of the
  /// spheres whose silhouette is nearest) lies in its band.
  double worst_margin_in_bands = 0.0;  ///< min over spheres of |margin| / band
};

RefNearest ref_nearest(const RefRay& ray, const RefSphere* spheres, std::size_t count, int skip = -1);

/// The ideal shadow ray: from the exact (quad) point where `primary` meets
/// sphere `from` (its reference root), along `light` (unit, float), every
/// sphere but `from`, t in (0, inf). `sphere` >= 0 when blocked.
RefNearest ref_ideal_shadow(const RefRay& primary, const RefSphere* spheres, std::size_t count,
                            int from, const float light[3]);

/// | |o + t·d - c| - r | relative to max(r, |o - c|, coordinate spacing): how
/// far a hit point the kernel reported at float t lies from the sphere's surface.
double ref_surface_error(const RefRay& ray, const RefSphere& sphere, float t);

/// One unit in the last place of float at |x| (2^-149 for zero).
double float_ulp(double x);

}  // namespace raypack::reference
