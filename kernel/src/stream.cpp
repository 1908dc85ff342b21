// The ray-stream API: checks caller rays, then runs the chosen ISA's stream
// kernels, which cut them into packets.
#include <cmath>
#include <new>
#include <sstream>
#include <vector>

#include "dispatch.hpp"

namespace raypack {
namespace {

Status invalid(const std::string& m) { return {StatusCode::InvalidArgument, m}; }

/// Checks the stream's pointers, then its rays with the ISA's one vector pass;
/// only a bad ray is looked at again here, to say which field is wrong.
Status check_rays(const char* call, const detail::IsaKernels& k, std::size_t count, const RayStream* rays,
                  bool* shared_origin) {
  if (rays == nullptr) return invalid(std::string(call) + ": rays is null");
  const char* names[8] = {"org_x", "org_y", "org_z", "dir_x", "dir_y", "dir_z", "tnear", "tfar"};
  const float* arrays[8] = {rays->org_x, rays->org_y, rays->org_z, rays->dir_x,
                            rays->dir_y, rays->dir_z, rays->tnear, rays->tfar};
  for (int a = 0; a < 8; ++a)
    if (arrays[a] == nullptr) return invalid(std::string(call) + ": rays." + names[a] + " is null");
  const std::size_t i = k.first_invalid_ray(count, *rays, shared_origin);
  if (i == count) return {};
  std::ostringstream s;
  s << call << ": ";
  for (int a = 0; a < 8; ++a) {
    const float v = arrays[a][i];
    if (a < 6 ? !std::isfinite(v) : std::isnan(v)) {
      s << "rays." << names[a] << "[" << i << "] is " << v << (a < 6 ? " (must be finite)" : " (must not be NaN)");
      return invalid(s.str());
    }
  }
  const float dx = rays->dir_x[i], dy = rays->dir_y[i], dz = rays->dir_z[i];
  s << "rays direction " << i << " has length " << std::sqrt(double(dx) * dx + double(dy) * dy + double(dz) * dz)
    << " (must be between 1e-18 and 1e18)";
  return invalid(s.str());
}

Status prepare(const char* call, const Scene& scene, Isa isa, Method method, std::size_t count,
               const RayStream* rays, Isa* chosen, bool* shared_origin) {
  if (!scene.committed()) return {StatusCode::NotCommitted, std::string(call) + ": scene is not committed"};
  if (int(method) < 0 || int(method) > int(Method::Precise))
    return invalid(std::string(call) + ": method " + std::to_string(int(method)) + " is unknown");
  if (Status s = resolve_isa(isa, chosen); !s.ok()) return s;
  return check_rays(call, detail::kernels(*chosen), count, rays, shared_origin);
}

/// Streams at least this long whose rays share one origin get the per-sphere
/// constants the renderer uses for camera rays (building them costs O(spheres)).
constexpr std::size_t kSharedOriginMinRays = 64;

Status check_accel(const char* call, Accel accel) {
  if (int(accel) < 0 || int(accel) > int(Accel::Bvh))
    return invalid(std::string(call) + ": accel " + std::to_string(int(accel)) + " is unknown");
  return {};
}

}  // namespace

Status intersect(const Scene& scene, Isa isa, Method method, std::size_t count,
                 const RayStream& rays, const HitStream& hits) {
  return intersect(scene, isa, method, Accel::Auto, count, rays, hits);
}

Status occluded(const Scene& scene, Isa isa, Method method, std::size_t count,
                const RayStream& rays, uint8_t* occluded) {
  return raypack::occluded(scene, isa, method, Accel::Auto, count, rays, occluded);
}

Status intersect(const Scene& scene, Isa isa, Method method, Accel accel, std::size_t count,
                 const RayStream& rays, const HitStream& hits) {
  if (Status s = check_accel("intersect", accel); !s.ok()) return s;
  Isa chosen;
  bool shared_origin = false;
  if (Status s = prepare("intersect", scene, isa, method, count, &rays, &chosen, &shared_origin); !s.ok())
    return s;
  if (hits.t == nullptr) return invalid("intersect: hits.t is null");
  if (hits.sphere == nullptr) return invalid("intersect: hits.sphere is null");
  const int normals = (hits.ng_x != nullptr) + (hits.ng_y != nullptr) + (hits.ng_z != nullptr);
  if (normals != 0 && normals != 3)
    return invalid("intersect: hits.ng_x, ng_y and ng_z must be all null or all set");
  if (count == 0) return {};
  const detail::SceneView view = detail::view_of(scene.data(), accel, chosen, detail::Workload::Stream);
  detail::SharedOriginStorage storage;
  detail::SharedOriginSpheres spheres;
  const detail::SharedOriginSpheres* shared = nullptr;
  if (shared_origin && count >= kSharedOriginMinRays && view.bvh == nullptr && view.sphere_count > 0) {
    try {
      const float origin[3] = {rays.org_x[0], rays.org_y[0], rays.org_z[0]};
      detail::fill_shared_origin(view, origin, method, storage, &spheres);
      shared = &spheres;
    } catch (const std::bad_alloc&) {
      // Without the constants the stream is traced the general way.
    }
  }
  detail::kernels(chosen).intersect_stream(view, method, shared, 0, count, rays, hits);
  return {};
}

Status occluded(const Scene& scene, Isa isa, Method method, Accel accel, std::size_t count,
                const RayStream& rays, uint8_t* occluded) {
  if (Status s = check_accel("occluded", accel); !s.ok()) return s;
  Isa chosen;
  bool shared_origin = false;
  if (Status s = prepare("occluded", scene, isa, method, count, &rays, &chosen, &shared_origin); !s.ok())
    return s;
  if (occluded == nullptr) return invalid("occluded: occluded is null");
  if (count == 0) return {};
  detail::kernels(chosen).occluded_stream(detail::view_of(scene.data(), accel, chosen, detail::Workload::Stream), method, 0, count, rays, occluded);
  return {};
}

}  // namespace raypack
