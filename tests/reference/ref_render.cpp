// Reference camera and shading in double. Lambert: albedo / pi * intensity *
// colour * max(0, N.L) summed over lights not blocked by another sphere;
// facing ratio: max(0, -N.D).
#include "reference/ref_render.hpp"

#include <algorithm>
#include <cmath>

namespace raypack::reference {

RefCamera make_ref_camera(const Camera& c) {
  RefCamera cam;
  cam.pos = from_floats(c.pos);
  cam.forward = normalize(from_floats(c.look_at) - cam.pos);
  cam.right = normalize(cross(cam.forward, from_floats(c.up)));
  cam.up = cross(cam.right, cam.forward);
  cam.half_height = std::tan(double(c.vfov_deg) * kPi / 360.0);
  cam.half_width = cam.half_height * double(c.width) / double(c.height);
  cam.width = c.width;
  cam.height = c.height;
  return cam;
}

Vec3d ref_pixel_dir(const RefCamera& cam, uint32_t x, uint32_t y) {
  // Normalised device coordinates in [-1, 1]: +1 is the right edge / top edge.
  const double u = (double(x) + 0.5) / cam.width * 2.0 - 1.0;
  const double v = 1.0 - (double(y) + 0.5) / cam.height * 2.0;
  return normalize(cam.forward + cam.right * (u * cam.half_width) + cam.up * (v * cam.half_height));
}

namespace {

// A float kernel cannot place a hit point better than a few ulps of the
// numbers it is built from, |C| + r of the sphere hit (P = C + r·N or
// o + t·d; for the 1000-unit ground sphere that is ~1e-4). Shadow rays that
// pass another sphere within that distance (plus the relative band) have a
// doubtful answer.
constexpr double kPointUlps = 16.0;
constexpr double kFloatEps = 1.0 / 16777216.0;

/// Whether a shadow ray from point p (on sphere `self`) towards the light is
/// blocked, and whether that answer is doubtful. A ray leaving a sphere's
/// surface outwards (N.L > 0) cannot meet that sphere again, so it is skipped.
bool blocked(const RefScene& scene, int self, const Vec3d& p, const Vec3d& to_light, double band,
             bool* doubtful) {
  const RefSphere& from = scene.spheres[std::size_t(self)];
  const double point_error = kPointUlps * kFloatEps * (length(from.center) + from.radius);
  bool hit = false;
  for (std::size_t j = 0; j < scene.spheres.size(); ++j) {
    if (int(j) == self) continue;
    const RefSphere& s = scene.spheres[j];
    const double slack = band * s.radius + point_error;
    const RefRoots roots = ref_roots({p, to_light, 0.0, kInf}, s);
    if (std::fabs(roots.margin) * s.radius <= slack) *doubtful = true;
    if (!roots.meets) continue;
    if (std::fabs(roots.t0) <= slack || std::fabs(roots.t1) <= slack) *doubtful = true;
    if (roots.t1 >= 0.0) hit = true;
  }
  return hit;
}

/// Epsilons of |f| / r a float normal may be off by at normal incidence.
constexpr double kNormalEps = 16.0;

}  // namespace

double ref_normal_error(const RefRay& ray, const RefSphere& sphere, const RefHit& hit) {
  const double cos_incidence = std::fabs(dot(hit.normal, normalize(ray.dir)));
  const double f_over_r = length(ray.org - sphere.center) / sphere.radius;
  return kNormalEps * kFloatEps * (1.0 + f_over_r) / std::max(cos_incidence, 1e-6);
}

RefPixel ref_shade(const RefScene& scene, const RefRay& ray, const RefShadeOptions& options) {
  RefPixel pixel;
  pixel.doubtful = ref_doubt(scene.spheres, ray, options.band).any();
  const RefHit hit = ref_nearest(scene.spheres, ray);
  if (hit.sphere < 0) {
    pixel.rgb = pixel.low = pixel.high = scene.background;
    return pixel;
  }
  const Vec3d n = hit.normal;
  const RefSphere& s = scene.spheres[std::size_t(hit.sphere)];
  // A cosine N.X moves by at most |dN| when N does.
  const double dn = ref_normal_error(ray, s, hit);
  if (options.shading == Shading::Facing) {
    const double facing = std::max(0.0, -dot(n, normalize(ray.dir)));
    pixel.rgb = {facing, facing, facing};
    pixel.low = Vec3d{1, 1, 1} * std::max(0.0, facing - dn);
    pixel.high = Vec3d{1, 1, 1} * (facing + dn);
    return pixel;
  }
  // The hit point from the centre and the normal: no cancellation in o + t d.
  const Vec3d p = s.center + n * s.radius;
  Vec3d sum, low, high;
  for (const RefLight& light : scene.lights) {
    const double cos_theta = dot(n, light.to_light);
    const Vec3d term = light.radiance * (cos_theta / kPi);
    const Vec3d term_low = light.radiance * (std::max(0.0, cos_theta - dn) / kPi);
    const Vec3d term_high = light.radiance * ((cos_theta + dn) / kPi);
    if (cos_theta <= 0.0) {
      // Behind the surface, but a float normal may see it at a grazing angle.
      if (cos_theta + dn > 0.0) high = high + term_high;
      continue;
    }
    bool doubtful = false;
    const bool shadowed = options.shadows && blocked(scene, hit.sphere, p, light.to_light, options.band, &doubtful);
    pixel.shadow_doubtful = pixel.shadow_doubtful || doubtful;
    if (!shadowed) sum = sum + term;
    if (!shadowed && !doubtful) low = low + term_low;
    if (!shadowed || doubtful) high = high + term_high;
  }
  auto reflect = [&](const Vec3d& e) { return Vec3d{s.albedo.x * e.x, s.albedo.y * e.y, s.albedo.z * e.z}; };
  pixel.rgb = reflect(sum), pixel.low = reflect(low), pixel.high = reflect(high);
  return pixel;
}

std::vector<RefPixel> ref_render(const RefScene& scene, const Camera& camera, const RefShadeOptions& options) {
  const RefCamera cam = make_ref_camera(camera);
  std::vector<RefPixel> image;
  image.reserve(std::size_t(cam.width) * cam.height);
  for (uint32_t y = 0; y < cam.height; ++y)
    for (uint32_t x = 0; x < cam.width; ++x)
      image.push_back(ref_shade(scene, {cam.pos, ref_pixel_dir(cam, x, y), 0.0, kInf}, options));
  return image;
}

}  // namespace raypack::reference
