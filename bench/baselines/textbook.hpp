// Baseline 1, the textbook design: what most people write first, after
// Scratchapixel's minimal ray tracer and shading lessons. A list of virtual
// objects, each with its object-to-world matrix; one ray at a time, AoS vectors.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "../image_check.hpp"
#include "scenes/scene_desc.hpp"
#include "textbook_math.hpp"

namespace raypack::bench::textbook {

class Object {
 public:
  explicit Object(const Matrix44f& object_to_world)
      : object_to_world_(object_to_world), world_to_object_(object_to_world.inverse()) {}
  virtual ~Object() = default;
  /// Nearest t >= 0 where the world-space ray meets the object.
  virtual bool intersect(const Vec3f& orig, const Vec3f& dir, float& t) const = 0;
  /// Unit normal at a world-space point on the surface.
  virtual Vec3f surface_normal(const Vec3f& hit_point) const = 0;
  Vec3f albedo{0.18f};

 protected:
  Matrix44f object_to_world_, world_to_object_;
};

/// A sphere placed by its matrix (its centre is the object-space origin),
/// intersected in world space with the analytic quadratic, as in the lesson.
class Sphere : public Object {
 public:
  Sphere(const Matrix44f& object_to_world, float radius);
  bool intersect(const Vec3f& orig, const Vec3f& dir, float& t) const override;
  Vec3f surface_normal(const Vec3f& hit_point) const override;

 private:
  float radius_, radius2_;
  Vec3f center_;
};

struct DistantLight {
  Vec3f dir;  ///< the way the light travels
  Vec3f color;
  float intensity;
};

/// The whole program: objects, lights, camera, and the render loop.
class Renderer {
 public:
  explicit Renderer(const tools::SceneDesc& scene);
  /// Renders the scene's camera view on `threads` threads (16x16 tiles).
  FrameStats render(unsigned threads, Image* image) const;

 private:
  bool trace(const Vec3f& orig, const Vec3f& dir, float& t_near, const Object*& hit) const;
  bool occluded(const Vec3f& orig, const Vec3f& dir) const;
  Vec3f cast_ray(const Vec3f& orig, const Vec3f& dir, bool& hit, uint64_t& shadow_rays) const;

  std::vector<std::unique_ptr<Object>> objects_;
  std::vector<DistantLight> lights_;
  Vec3f background_;
  Matrix44f camera_to_world_;
  float fov_deg_;
  uint32_t width_, height_;
};

}  // namespace raypack::bench::textbook
