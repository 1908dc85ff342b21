// Fills an IsaKernels table with the kernel templates instantiated for one
// lane type. Included once by each ISA unit, inside its own RAYPACK_ISA namespace.
#pragma once

#include "../methods/geometric.hpp"
#include "../methods/naive.hpp"
#include "../methods/precise.hpp"
#include "../methods/stable.hpp"
#include "../render_tile.hpp"
#include "../stream_kernels.hpp"
#include "kernels.hpp"

namespace raypack::RAYPACK_ISA {

/// Calls fn(MethodType{}) for the run-time method: one switch, outside the loops.
template <class Fn>
inline void with_method(Method method, Fn&& fn) {
  switch (method) {
    case Method::Naive: return fn(NaiveMethod{});
    case Method::Geometric: return fn(GeometricMethod{});
    case Method::Precise: return fn(PreciseMethod{});
    case Method::Stable: break;
  }
  fn(StableMethod{});
}

template <class Lane>
bool render_tile_entry(const detail::SceneView& scene, const detail::CameraFrame& cam,
                       const detail::RenderSettings& settings, const detail::TileRect& tile,
                       float* rgb, uint64_t* shadow_rays) {
  bool background = false;
  with_method(settings.method, [&](auto m) {
    background = render_tile<decltype(m), Lane>(scene, cam, settings, tile, rgb, shadow_rays);
  });
  return background;
}

template <class Lane>
void intersect_entry(const detail::SceneView& scene, Method method, bool one_origin,
                     const detail::SharedOriginSpheres* shared, std::size_t begin, std::size_t end,
                     const RayStream& rays, const HitStream& hits) {
  with_method(method, [&](auto m) {
    stream_nearest<decltype(m), Lane>(scene, one_origin, shared, begin, end, rays, hits);
  });
}

template <class Lane>
void occluded_entry(const detail::SceneView& scene, Method method, bool one_origin, std::size_t begin,
                    std::size_t end, const RayStream& rays, uint8_t* occluded) {
  with_method(method,
              [&](auto m) { stream_occluded<decltype(m), Lane>(scene, one_origin, begin, end, rays, occluded); });
}

template <class Lane>
const detail::IsaKernels& kernel_table(Isa isa) {
  static const detail::IsaKernels table = {isa,
                                           unsigned(kWidth<Lane>),
                                           &render_tile_entry<Lane>,
                                           &fill_background<Lane>,
                                           &intersect_entry<Lane>,
                                           &first_invalid_ray<Lane>,
                                           &occluded_entry<Lane>};
  return table;
}

}  // namespace raypack::RAYPACK_ISA
