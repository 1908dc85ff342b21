// Reference ray/sphere intersection in double: the line's closest approach to
// the centre gives the half chord without cancellation against |f|².
#include "reference/ref_intersect.hpp"

#include <algorithm>
#include <cmath>

namespace raypack::reference {

RefScene make_ref_scene(const std::vector<Sphere>& spheres, const std::vector<DistantLight>& lights,
                        const float background[3]) {
  RefScene scene;
  for (const Sphere& s : spheres)
    scene.spheres.push_back({from_floats(s.center), double(s.radius), from_floats(s.albedo)});
  for (const DistantLight& l : lights)
    scene.lights.push_back({normalize(-from_floats(l.direction)), from_floats(l.color) * double(l.intensity)});
  scene.background = from_floats(background);
  return scene;
}

RefRoots ref_roots(const RefRay& ray, const RefSphere& sphere) {
  RefRoots roots;
  const double a = dot(ray.dir, ray.dir);
  const Vec3d f = ray.org - sphere.center;
  // Foot of the perpendicular from the centre onto the line, and its distance.
  const double t_foot = -dot(f, ray.dir) / a;
  const Vec3d perp = f + ray.dir * t_foot;
  const double dist2 = dot(perp, perp);
  const double r2 = sphere.radius * sphere.radius;
  roots.margin = (std::sqrt(dist2) - sphere.radius) / sphere.radius;
  if (dist2 > r2) return roots;
  const double half_chord = std::sqrt((r2 - dist2) / a);
  roots.meets = true;
  roots.t0 = t_foot - half_chord;
  roots.t1 = t_foot + half_chord;
  return roots;
}

namespace {

/// The accepted root of one sphere (nearest in [tnear, tfar]) or +inf.
double accepted_root(const RefRoots& roots, const RefRay& ray) {
  if (!roots.meets) return kInf;
  if (roots.t0 >= ray.tnear && roots.t0 <= ray.tfar) return roots.t0;
  if (roots.t1 >= ray.tnear && roots.t1 <= ray.tfar) return roots.t1;
  return kInf;
}

}  // namespace

RefHit ref_nearest(const std::vector<RefSphere>& spheres, const RefRay& ray) {
  RefHit hit;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const double t = accepted_root(ref_roots(ray, spheres[i]), ray);
    if (t < hit.t) {
      hit.t = t;
      hit.sphere = int(i);
    }
  }
  if (hit.sphere >= 0) {
    const RefSphere& s = spheres[std::size_t(hit.sphere)];
    // P - C without forming P: perp + d (t - t_foot), as exact as double allows.
    const Vec3d f = ray.org - s.center;
    const double t_foot = -dot(f, ray.dir) / dot(ray.dir, ray.dir);
    hit.normal = normalize(f + ray.dir * t_foot + ray.dir * (hit.t - t_foot));
  }
  return hit;
}

bool ref_any_hit(const std::vector<RefSphere>& spheres, const RefRay& ray) {
  for (const RefSphere& s : spheres)
    if (accepted_root(ref_roots(ray, s), ray) < kInf) return true;
  return false;
}

RefDoubt ref_doubt(const std::vector<RefSphere>& spheres, const RefRay& ray, double band) {
  RefDoubt doubt;
  const double len = length(ray.dir);
  double best = kInf, second = kInf, best_scale = 0.0;
  for (const RefSphere& s : spheres) {
    const RefRoots roots = ref_roots(ray, s);
    if (std::fabs(roots.margin) <= band) doubt.tangent = true;
    if (!roots.meets) continue;
    // t's natural size: the distance travelled plus the sphere's size, in t units.
    for (double t : {roots.t0, roots.t1}) {
      const double scale = std::fabs(t) + s.radius / len;
      if (std::fabs(t - ray.tnear) <= band * scale || std::fabs(t - ray.tfar) <= band * scale)
        doubt.boundary = true;
    }
    const double t = accepted_root(roots, ray);
    if (t < best) {
      second = best;
      best = t;
      best_scale = std::fabs(t) + s.radius / len;
    } else if (t < second) {
      second = t;
    }
  }
  if (second < kInf && second - best <= band * std::max(best_scale, std::fabs(second))) doubt.tie = true;
  return doubt;
}

}  // namespace raypack::reference
