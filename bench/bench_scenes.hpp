// The scenes the suite measures, built once: the shared scene description,
// raypack's committed scene, coherent camera rays, and raypack's reference image.
#pragma once

#include <string>
#include <vector>

#include "image_check.hpp"
#include "raypack/raypack.hpp"
#include "scenes/scene_desc.hpp"

namespace raypack::bench {

/// Rays as SoA arrays, in the layout raypack's RayStream reads.
struct RayArrays {
  std::vector<float> org_x, org_y, org_z, dir_x, dir_y, dir_z, tnear, tfar;
  std::size_t size() const { return org_x.size(); }
  void resize(std::size_t n);
  /// The stream of rays [offset, size()).
  RayStream stream(std::size_t offset = 0) const;
};

/// One ray per pixel, row by row from the top, by the documented camera
/// convention (raypack.hpp, Camera): pixel centres, right = cross(forward, up);
/// computed in double and rounded once, so it shares no code with the kernel.
RayArrays camera_rays(const Camera& camera);

/// The unit vector towards distant light `light` (L = -normalize(direction)).
void to_light(const DistantLight& light, float out[3]);

struct BenchScene {
  std::string name;
  tools::SceneDesc desc;
  Scene scene;
  RayArrays primary;  ///< camera rays, width * height
  /// How the reference is traced: brute force where it finishes in reasonable
  /// time (so the BVH is checked against it too), else raypack's BVH.
  Accel reference_accel = Accel::Brute;
  /// raypack's image (stable method, best ISA, all cores, reference_accel) with
  /// the hit mask of raypack::intersect on `primary`: what every path is checked against.
  const Image& reference(bool shadows = true);
  /// Occlusion rays from the reference hits towards light 0 (lit side only).
  const RayArrays& shadow_rays();
  /// raypack's occluded() flags for shadow_rays() (stable, best ISA).
  const std::vector<uint8_t>& occlusion_reference();

 private:
  void compute_hits();
  bool have_hits_ = false;
  std::vector<uint8_t> hit_;
  std::vector<float> hit_t_, ng_x_, ng_y_, ng_z_;
  bool have_reference_[2] = {false, false};
  Image reference_[2];
  bool have_shadow_rays_ = false;
  RayArrays shadow_;
  bool have_occlusion_ = false;
  std::vector<uint8_t> occlusion_;
};

/// The built-in scene `name` (seed 1, as the tests use), built on first use;
/// `reference_accel` is brute force when `brute_force_ok(name)` says so.
BenchScene& bench_scene(const std::string& name);
/// Only the description of a built-in scene (seed 1, as bench_scene uses),
/// made once: for the build family, which builds its own scenes.
const tools::SceneDesc& bench_scene_desc(const std::string& name);
/// Its sphere count without building it (for deciding what runs).
std::size_t scene_sphere_count(const std::string& name);

/// The description a baseline is built from: the scene's, or with its first
/// sphere dropped when RAYPACK_BENCH_PERTURB=<path>:hits asks for a wrong image.
tools::SceneDesc baseline_desc(const BenchScene& scene, const std::string& path);

}  // namespace raypack::bench
