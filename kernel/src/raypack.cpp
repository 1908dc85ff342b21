// Names, parsing and versions of the public API.
#include "raypack/raypack.hpp"

#include <xsimd/config/xsimd_config.hpp>

#include "auto_accel.hpp"
#include "bvh/bvh.hpp"
#include "scene.hpp"

#include <algorithm>

namespace raypack {

const char* method_name(Method method) {
  switch (method) {
    case Method::Stable: return "stable";
    case Method::Naive: return "naive";
    case Method::Geometric: return "geometric";
    case Method::Precise: return "precise";
  }
  return "unknown";
}

bool parse_method(const std::string& name, Method* method) {
  for (Method m : {Method::Stable, Method::Naive, Method::Geometric, Method::Precise})
    if (name == method_name(m)) {
      *method = m;
      return true;
    }
  return false;
}

const char* accel_name(Accel accel) {
  switch (accel) {
    case Accel::Auto: return "auto";
    case Accel::Brute: return "brute";
    case Accel::Bvh: return "bvh";
  }
  return "unknown";
}

bool parse_accel(const std::string& name, Accel* accel) {
  for (Accel a : {Accel::Auto, Accel::Brute, Accel::Bvh})
    if (name == accel_name(a)) {
      *accel = a;
      return true;
    }
  return false;
}

const char* version() { return RAYPACK_VERSION; }

#define RAYPACK_STR2(x) #x
#define RAYPACK_STR(x) RAYPACK_STR2(x)
const char* xsimd_version() {
  return RAYPACK_STR(XSIMD_VERSION_MAJOR) "." RAYPACK_STR(XSIMD_VERSION_MINOR) "." RAYPACK_STR(XSIMD_VERSION_PATCH);
}

namespace {
Isa resolved(Isa isa) {
  if (isa != Isa::Auto) return isa;
  Isa chosen = Isa::Scalar;
  return resolve_isa(Isa::Auto, &chosen).ok() ? chosen : Isa::Scalar;
}
}  // namespace

std::size_t bvh_crossover(Isa isa) { return detail::crossover_for(resolved(isa), detail::Workload::Render); }
std::size_t bvh_stream_crossover(Isa isa) { return detail::crossover_for(resolved(isa), detail::Workload::Stream); }
std::size_t bvh_one_origin_stream_crossover(Isa isa) {
  return detail::crossover_for(resolved(isa), detail::Workload::OneOriginStream);
}

Status scene_shape(const Scene& scene, Isa isa, SceneShape* shape, const Camera* camera) {
  if (shape == nullptr) return {StatusCode::InvalidArgument, "scene_shape: shape is null"};
  if (!scene.committed()) return {StatusCode::NotCommitted, "scene_shape: scene is not committed"};
  const detail::SceneData& d = scene.data();
  SceneShape s;
  s.spheres = d.sphere_count;
  s.huge_spheres = d.huge.size();
  s.typical_radius = detail::typical_radius(d.sphere_count, d.radius.data());
  for (std::size_t i = 0; i < d.sphere_count; ++i) s.largest_radius = std::max(s.largest_radius, d.radius[i]);
  if (d.bvh)
    for (int k = 0; k < 3; ++k) s.box_lo[k] = d.bvh->root_lo[k], s.box_hi[k] = d.bvh->root_hi[k];
  s.lights = d.light_count;
  std::size_t filled = 0, listed = 0;
  for (const detail::ShadowGrid& g : d.shadow_grids) {
    s.grid_cells += std::size_t(g.nu) * g.nv;
    for (std::size_t c = 0; c + 1 < g.cell_start.size(); ++c) {
      const std::size_t n = g.cell_start[c + 1] - g.cell_start[c];
      filled += n != 0, listed += n;
      s.grid_longest_list = std::max(s.grid_longest_list, n);
    }
  }
  s.grid_mean_list = filled != 0 ? double(listed) / double(filled) : 0.0;
  const Isa on = resolved(isa);
  if (camera != nullptr) {
    detail::CameraFrame frame;
    if (Status bad = detail::make_camera_frame(*camera, &frame); !bad.ok()) return bad;
    s.listed_per_tile = detail::listed_per_tile(d, frame);
    s.render_uses_bvh = detail::render_uses_bvh(Accel::Auto, d, frame, on);
  } else {
    s.render_uses_bvh = d.bvh && detail::uses_bvh(Accel::Auto, d.sphere_count, d.huge.size(), on, detail::Workload::Render);
  }
  s.stream_uses_bvh = d.bvh && detail::uses_bvh(Accel::Auto, d.sphere_count, d.huge.size(), on, detail::Workload::Stream);
  s.one_origin_stream_uses_bvh =
      d.bvh && detail::uses_bvh(Accel::Auto, d.sphere_count, d.huge.size(), on, detail::Workload::OneOriginStream);
  *shape = s;
  return {};
}

}  // namespace raypack
