// The __float128 ray/sphere reference: perpendicular-distance discriminant and
// both roots, all in quad precision from the float inputs.
#include "quad_reference.hpp"

#include <cmath>

namespace raypack::hardening {
namespace {

Quad qabs(Quad v) { return v < 0 ? -v : v; }
Quad qmax(Quad a, Quad b) { return a > b ? a : b; }

}  // namespace

Quad quad_sqrt(Quad v) {
  if (!(v > 0)) return 0;
  // Newton from the double root; quadratic convergence reaches 113 bits in 3 steps.
  // (Inputs here stay inside double's range: squares of floats.)
  Quad x = std::sqrt(double(v));
  for (int i = 0; i < 4; ++i) x = (x + v / x) / 2;
  return x;
}

QuadHit quad_intersect(const QuadRay& ray, const QuadSphere& s) {
  Quad f[3], d[3];
  for (int k = 0; k < 3; ++k) f[k] = Quad(ray.org[k]) - Quad(s.center[k]), d[k] = ray.dir[k];
  const Quad dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const Quad fd = f[0] * d[0] + f[1] * d[1] + f[2] * d[2];
  // Foot point of the centre on the ray at t = -fd/dd; perp from it to the centre.
  Quad perp2 = 0;
  for (int k = 0; k < 3; ++k) {
    const Quad p = f[k] - d[k] * (fd / dd);
    perp2 += p * p;
  }
  const Quad r2 = Quad(s.radius) * Quad(s.radius);
  const Quad disc = r2 - perp2;
  QuadHit out;
  out.margin = double(disc / r2);
  if (disc < 0) return out;
  const Quad half = quad_sqrt(disc / dd);
  const Quad foot = -fd / dd;
  const Quad roots[2] = {foot - half, foot + half};
  const Quad t0 = ray.tnear, t1 = ray.tfar;
  for (Quad t : roots) {
    if (t >= t0 && t <= t1) {
      out.hit = true;
      out.t = t;
      const Quad len = quad_sqrt(dd);
      const Quad slack = qabs(t - t0) < qabs(t1 - t) ? qabs(t - t0) : qabs(t1 - t);
      out.t_slack = double(slack * len);  // in distance units; infinite ends give inf
      return out;
    }
  }
  return out;
}

QuadHit quad_nearest(const QuadRay& ray, const std::vector<QuadSphere>& spheres, long* index) {
  QuadHit best;
  *index = -1;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const QuadHit h = quad_intersect(ray, spheres[i]);
    if (h.hit && (!best.hit || h.t < best.t)) best = h, *index = long(i);
  }
  return best;
}

double quad_surface_error(const QuadRay& ray, const QuadSphere& s, float t) {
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
  const Quad resolution = (quad_sqrt(o2) + quad_sqrt(c2) + quad_sqrt(td2)) / Quad(1 << 20);
  const Quad scale = qmax(qmax(Quad(s.radius), quad_sqrt(f2)), resolution);
  return double(qabs(quad_sqrt(p2) - Quad(s.radius)) / scale);
}

}  // namespace raypack::hardening
