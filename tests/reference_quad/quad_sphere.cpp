// __float128 ray/sphere reference: every float input is exact in quad, so the
// only rounding left is at 113 bits, far below anything float can resolve.
#include "quad_sphere.hpp"

#include <quadmath.h>

#include <algorithm>
#include <cmath>

namespace raypack::reference {
namespace {

using Quad = __float128;

struct Q3 {
  Quad v[3];
};

Quad qabs(Quad x) { return x < 0 ? -x : x; }
Quad qdot(const Q3& a, const Q3& b) { return a.v[0] * b.v[0] + a.v[1] * b.v[1] + a.v[2] * b.v[2]; }
Q3 from_float(const float* p) { return {{Quad(p[0]), Quad(p[1]), Quad(p[2])}}; }

// Sphere test from a quad origin. `org_ulp` is the input uncertainty of the
// origin per component (an ulp of the float the origin came from).
RefSphereHit intersect_quad(const Q3& o, const double org_ulp[3], const float* dir, float tnear,
                            float tfar, const RefSphere& s) {
  RefSphereHit out;
  const Q3 d = from_float(dir);
  const Q3 c = from_float(s.center);
  const Quad r = s.radius;
  const Q3 f = {{o.v[0] - c.v[0], o.v[1] - c.v[1], o.v[2] - c.v[2]}};
  const Quad a = qdot(d, d);
  // Foot point of the centre on the ray's line, and the centre's offset from it.
  const Quad t_foot = -qdot(f, d) / a;
  const Q3 perp = {{f.v[0] + d.v[0] * t_foot, f.v[1] + d.v[1] * t_foot, f.v[2] + d.v[2] * t_foot}};
  const Quad p = sqrtq(qdot(perp, perp));
  out.t_foot = double(t_foot);
  out.margin = double(p - r);
  out.origin_inside = qdot(f, f) < r * r;

  // Half-ulp sensitivity of the margin to each input (first order).
  double band = 0.5 * float_ulp(s.radius);
  if (p > 0) {
    for (int i = 0; i < 3; ++i) {
      const double w = double(qabs(perp.v[i]) / p);
      band += 0.5 * w * (org_ulp[i] + float_ulp(s.center[i]) + double(qabs(t_foot)) * float_ulp(dir[i]));
    }
  }
  out.band = band;

  const Quad disc = r * r - qdot(perp, perp);
  out.depth = double(disc / (r * r));
  if (disc < 0) return out;
  const Quad half = sqrtq(disc / a);
  const Quad near_t = t_foot - half, far_t = t_foot + half;
  Quad t;
  if (near_t >= Quad(tnear)) {
    t = near_t;
  } else if (far_t >= Quad(tnear)) {
    t = far_t;
  } else {
    return out;
  }
  if (!(t <= Quad(tfar))) return out;
  out.hit = true;
  out.t = double(t);
  const Quad slack = std::min(qabs(t - Quad(tnear)), qabs(Quad(tfar) - t));
  out.range_slack = double(slack * sqrtq(a));
  // t moves with the origin and centre along the ray, with the direction's
  // length, and (through the half chord) with the margin.
  double along = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double di = std::fabs(double(d.v[i]));
    along += 0.5 * di * (org_ulp[i] + float_ulp(s.center[i]) + std::fabs(out.t) * float_ulp(dir[i]));
  }
  out.t_band = along + (half > 0 ? double(p / (half * sqrtq(a))) * band : HUGE_VAL);
  const Q3 n = {{f.v[0] + d.v[0] * t, f.v[1] + d.v[1] * t, f.v[2] + d.v[2] * t}};
  const Quad len = sqrtq(qdot(n, n));
  for (int i = 0; i < 3; ++i) out.normal[i] = double(n.v[i] / len);
  // Sideways move of the hit point: origin, centre and direction rounding,
  // and t's own band times the sine between the ray and the normal.
  const double dn = double(qdot(d, n) / (len * sqrtq(a)));
  double sideways = out.t_band * std::sqrt(std::max(0.0, 1.0 - dn * dn));
  for (int i = 0; i < 3; ++i)
    sideways += 0.5 * (org_ulp[i] + float_ulp(s.center[i]) + std::fabs(out.t) * float_ulp(dir[i]));
  out.normal_band = sideways / double(r);
  return out;
}

RefNearest nearest_quad(const Q3& o, const double org_ulp[3], const float* dir, float tnear, float tfar,
                        const RefSphere* spheres, std::size_t count, int skip) {
  RefNearest best;
  best.worst_margin_in_bands = HUGE_VAL;
  double best_band_t = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    if (int(i) == skip) continue;
    const RefSphereHit h = intersect_quad(o, org_ulp, dir, tnear, tfar, spheres[i]);
    const double ratio = h.band > 0 ? std::fabs(h.margin) / h.band : HUGE_VAL;
    if (ratio < best.worst_margin_in_bands) best.worst_margin_in_bands = ratio;
    if (ratio <= 1.0) best.undecidable = true;
    if (!h.hit) continue;
    // A tie within both bands (plus a few float ulps of t) cannot be decided either.
    const double tie = h.band + 4.0 * float_ulp(h.t);
    if (best.sphere >= 0 && std::fabs(h.t - best.t) <= tie + best_band_t) best.undecidable = true;
    if (best.sphere < 0 || h.t < best.t) {
      best.sphere = int(i);
      best.t = h.t;
      best.t_band = h.t_band;
      best.normal_band = h.normal_band;
      best.depth = h.depth;
      best.range_slack = h.range_slack;
      best_band_t = tie;
      for (int k = 0; k < 3; ++k) best.normal[k] = h.normal[k];
    }
  }
  return best;
}

}  // namespace

double float_ulp(double x) {
  x = std::fabs(x);
  if (!(x >= 0x1p-126)) return 0x1p-149;
  int e;
  std::frexp(x, &e);  // x = m 2^e, m in [0.5, 1)
  return std::ldexp(1.0, e - 24);
}

RefSphereHit ref_ray_sphere(const RefRay& ray, const RefSphere& sphere) {
  const double ulps[3] = {float_ulp(ray.org[0]), float_ulp(ray.org[1]), float_ulp(ray.org[2])};
  return intersect_quad(from_float(ray.org), ulps, ray.dir, ray.tnear, ray.tfar, sphere);
}

RefNearest ref_nearest(const RefRay& ray, const RefSphere* spheres, std::size_t count, int skip) {
  const double ulps[3] = {float_ulp(ray.org[0]), float_ulp(ray.org[1]), float_ulp(ray.org[2])};
  return nearest_quad(from_float(ray.org), ulps, ray.dir, ray.tnear, ray.tfar, spheres, count, skip);
}

double ref_surface_error(const RefRay& ray, const RefSphere& s, float t) {
  Quad p2 = 0, f2 = 0, o2 = 0, c2 = 0, td2 = 0;
  for (int k = 0; k < 3; ++k) {
    const Quad f = Quad(ray.org[k]) - Quad(s.center[k]);
    const Quad p = f + Quad(t) * Quad(ray.dir[k]);
    p2 += p * p;
    f2 += f * f;
    o2 += Quad(ray.org[k]) * Quad(ray.org[k]);
    c2 += Quad(s.center[k]) * Quad(s.center[k]);
    td2 += Quad(t) * Quad(ray.dir[k]) * Quad(t) * Quad(ray.dir[k]);
  }
  // Float coordinates cannot place a point finer than their own spacing
  // (2^-23 relative): a tiny sphere far from the origin is judged at that scale.
  const Quad resolution = (sqrtq(o2) + sqrtq(c2) + sqrtq(td2)) / Quad(1 << 20);
  const Quad scale = std::max(std::max(Quad(s.radius), sqrtq(f2)), resolution);
  return double(qabs(sqrtq(p2) - Quad(s.radius)) / scale);
}

RefNearest ref_ideal_shadow(const RefRay& primary, const RefSphere* spheres, std::size_t count, int from,
                            const float light[3]) {
  const RefSphereHit h = ref_ray_sphere(primary, spheres[from]);
  if (!h.hit) return {};
  const Q3 o = from_float(primary.org);
  const Q3 d = from_float(primary.dir);
  const Quad t = h.t;  // t to double loses < 2^-53 relative: far below float ulps
  const Q3 p = {{o.v[0] + d.v[0] * t, o.v[1] + d.v[1] * t, o.v[2] + d.v[2] * t}};
  // The hit point is known at best to float precision: that is its input band.
  const double ulps[3] = {float_ulp(double(p.v[0])), float_ulp(double(p.v[1])), float_ulp(double(p.v[2]))};
  return nearest_quad(p, ulps, light, 0.0f, HUGE_VALF, spheres, count, from);
}

}  // namespace raypack::reference
