// The textbook design's objects and render loop (Scratchapixel: "A Minimal
// Ray-Tracer", "Introduction to Shading"), written from scratch for the bench.
#include "textbook.hpp"

#include <atomic>
#include <cmath>
#include <limits>

#include "../suite.hpp"

namespace raypack::bench::textbook {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::max();
// The lesson's shadow bias: the shadow ray starts this far along the normal.
constexpr float kBias = 1e-4f;

/// The lesson's solveQuadratic: the root that avoids cancellation first.
bool solve_quadratic(float a, float b, float c, float& x0, float& x1) {
  const float discr = b * b - 4 * a * c;
  if (discr < 0) return false;
  if (discr == 0) {
    x0 = x1 = -0.5f * b / a;
  } else {
    const float q = (b > 0) ? -0.5f * (b + std::sqrt(discr)) : -0.5f * (b - std::sqrt(discr));
    x0 = q / a;
    x1 = c / q;
  }
  if (x0 > x1) std::swap(x0, x1);
  return true;
}

Vec3f vec(const float* v) { return {v[0], v[1], v[2]}; }

/// The lesson's lookAt: camera-to-world with the camera looking down -z.
Matrix44f look_at(const Vec3f& from, const Vec3f& to, const Vec3f& up) {
  const Vec3f forward = (from - to).normalized();
  const Vec3f right = up.normalized().cross(forward).normalized();
  const Vec3f new_up = forward.cross(right);
  Matrix44f m;
  m.m[0][0] = right.x, m.m[0][1] = right.y, m.m[0][2] = right.z;
  m.m[1][0] = new_up.x, m.m[1][1] = new_up.y, m.m[1][2] = new_up.z;
  m.m[2][0] = forward.x, m.m[2][1] = forward.y, m.m[2][2] = forward.z;
  m.m[3][0] = from.x, m.m[3][1] = from.y, m.m[3][2] = from.z;
  return m;
}

}  // namespace

Sphere::Sphere(const Matrix44f& object_to_world, float radius)
    : Object(object_to_world), radius_(radius), radius2_(radius * radius) {
  center_ = object_to_world_.mult_vec_matrix(Vec3f(0.f));
}

bool Sphere::intersect(const Vec3f& orig, const Vec3f& dir, float& t) const {
  float t0, t1;
  const Vec3f L = orig - center_;
  const float a = dir.dot(dir);
  const float b = 2 * dir.dot(L);
  const float c = L.dot(L) - radius2_;
  if (!solve_quadratic(a, b, c, t0, t1)) return false;
  if (t0 < 0) {
    t0 = t1;  // the origin is inside the sphere: take the far root
    if (t0 < 0) return false;
  }
  t = t0;
  return true;
}

Vec3f Sphere::surface_normal(const Vec3f& hit_point) const { return (hit_point - center_).normalized(); }

Renderer::Renderer(const tools::SceneDesc& scene)
    : background_(vec(scene.background)), fov_deg_(scene.camera.vfov_deg),
      width_(scene.camera.width), height_(scene.camera.height) {
  for (const raypack::Sphere& s : scene.spheres) {
    auto sphere = std::make_unique<Sphere>(Matrix44f::translation(vec(s.center)), s.radius);
    sphere->albedo = vec(s.albedo);
    objects_.push_back(std::move(sphere));
  }
  for (const raypack::DistantLight& l : scene.lights)
    lights_.push_back({vec(l.direction).normalized(), vec(l.color), l.intensity});
  camera_to_world_ = look_at(vec(scene.camera.pos), vec(scene.camera.look_at), vec(scene.camera.up));
}

bool Renderer::trace(const Vec3f& orig, const Vec3f& dir, float& t_near, const Object*& hit) const {
  hit = nullptr;
  t_near = kInfinity;
  for (const auto& object : objects_) {
    float t = kInfinity;
    if (object->intersect(orig, dir, t) && t < t_near) {
      hit = object.get();
      t_near = t;
    }
  }
  return hit != nullptr;
}

bool Renderer::occluded(const Vec3f& orig, const Vec3f& dir) const {
  // Any hit will do for a shadow ray, so stop at the first one.
  for (const auto& object : objects_) {
    float t;
    if (object->intersect(orig, dir, t)) return true;
  }
  return false;
}

Vec3f Renderer::cast_ray(const Vec3f& orig, const Vec3f& dir, bool& hit, uint64_t& shadow_rays) const {
  float t;
  const Object* object;
  hit = trace(orig, dir, t, object);
  if (!hit) return background_;
  const Vec3f p = orig + dir * t;
  const Vec3f n = object->surface_normal(p);
  Vec3f color(0.f);
  for (const DistantLight& light : lights_) {
    const float cos_theta = n.dot(-light.dir);
    if (cos_theta <= 0.f) continue;  // facing away: no shadow ray needed
    ++shadow_rays;
    if (occluded(p + n * kBias, -light.dir)) continue;
    color += object->albedo * light.color * (light.intensity / float(M_PI) * cos_theta);
  }
  return color;
}

FrameStats Renderer::render(unsigned threads, Image* image) const {
  // Every pixel is written below; allocate once, not per frame.
  image->width = width_, image->height = height_;
  image->rgb.resize(std::size_t(width_) * height_ * 3);
  image->hit.resize(std::size_t(width_) * height_);
  const float scale = std::tan(fov_deg_ * 0.5f * float(M_PI) / 180.f);
  const float aspect = float(width_) / float(height_);
  const Vec3f orig = camera_to_world_.mult_vec_matrix(Vec3f(0.f));
  // The workers take everything by value but the total, which sits on a cache
  // line of its own: a worker's write to a shared line would evict the locals
  // the other reads for every pixel.
  struct alignas(64) Total {
    std::atomic<uint64_t> n{0};
  } shadow_total;
  parallel_tiles(width_, height_, threads, [=, &shadow_total](const Tile& tile) {
    uint64_t shadow_rays = 0;
    for (uint32_t j = tile.y0; j < tile.y1; ++j) {
      for (uint32_t i = tile.x0; i < tile.x1; ++i) {
        const float x = (2 * (i + 0.5f) / float(width_) - 1) * aspect * scale;
        const float y = (1 - 2 * (j + 0.5f) / float(height_)) * scale;
        const Vec3f dir = camera_to_world_.mult_dir_matrix(Vec3f(x, y, -1)).normalized();
        bool hit;
        const Vec3f c = cast_ray(orig, dir, hit, shadow_rays);
        const std::size_t k = std::size_t(j) * width_ + i;
        image->rgb[k * 3] = c.x, image->rgb[k * 3 + 1] = c.y, image->rgb[k * 3 + 2] = c.z;
        image->hit[k] = hit;
      }
    }
    shadow_total.n += shadow_rays;
  });
  return {uint64_t(width_) * height_, shadow_total.n.load()};
}

}  // namespace raypack::bench::textbook
