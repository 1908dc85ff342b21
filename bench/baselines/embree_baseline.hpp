// Baseline 2, Embree 3: the same scenes as RTC_GEOMETRY_TYPE_SPHERE_POINT,
// traced with rtcIntersect1/8/16 and rtcOccluded1/8/16, shaded like raypack.
// Only compiled when CMake finds Embree (RAYPACK_BENCH_HAVE_EMBREE).
#pragma once

#include <memory>
#include <string>

#include "../bench_scenes.hpp"
#include "../image_check.hpp"

namespace raypack::bench::embree {

/// Packet width of the Embree calls: rtcIntersect1/rtcOccluded1, ...8, ...16.
enum class Api { One = 1, Eight = 8, Sixteen = 16 };
/// "rtc1", "rtc8", "rtc16".
std::string api_name(Api api);
const char* version();

class EmbreeScene {
 public:
  /// Builds Embree's BVH over the spheres with a device of `build_threads` threads.
  EmbreeScene(const tools::SceneDesc& desc, unsigned build_threads);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  /// The whole frame from the given camera rays (one per pixel, row-major):
  /// nearest hits, Lambert shading over the lights with one occlusion ray per
  /// lit point, in 16x16 tiles on `threads` threads; packets cover 4x2 (8) or
  /// 4x4 (16) pixel blocks as raypack's do.
  FrameStats render(Api api, const RayArrays& primary, unsigned threads, Image* image) const;
  /// Nearest hit of rays [begin, end): t (inf for a miss) and sphere index (-1).
  /// `coherent` sets RTC_INTERSECT_CONTEXT_FLAG_COHERENT (camera rays), else
  /// the context is Embree's default, incoherent (bounce and random rays).
  void intersect(Api api, const RayArrays& rays, std::size_t begin, std::size_t end, float* t,
                 int32_t* sphere, bool coherent = true) const;
  /// occluded[i] = 1 if rays[i] hits anything in [tnear, tfar].
  void occluded(Api api, const RayArrays& rays, std::size_t begin, std::size_t end, uint8_t* out) const;

  double build_seconds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace raypack::bench::embree
