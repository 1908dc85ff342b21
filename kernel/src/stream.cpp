// The ray-stream API: checks caller rays, then runs the chosen ISA's stream
// kernels, which cut them into packets.
#include <cmath>
#include <sstream>

#include "dispatch.hpp"

namespace raypack {
namespace {

Status invalid(const std::string& m) { return {StatusCode::InvalidArgument, m}; }

Status check_rays(const char* call, std::size_t count, const RayStream* rays) {
  if (rays == nullptr) return invalid(std::string(call) + ": rays is null");
  const char* names[8] = {"org_x", "org_y", "org_z", "dir_x", "dir_y", "dir_z", "tnear", "tfar"};
  const float* arrays[8] = {rays->org_x, rays->org_y, rays->org_z, rays->dir_x,
                            rays->dir_y, rays->dir_z, rays->tnear, rays->tfar};
  for (int k = 0; k < 8; ++k)
    if (arrays[k] == nullptr) return invalid(std::string(call) + ": rays." + names[k] + " is null");
  auto bad = [&](int k, std::size_t i, const char* why) {
    std::ostringstream s;
    s << call << ": rays." << names[k] << "[" << i << "] is " << arrays[k][i] << " (" << why << ")";
    return invalid(s.str());
  };
  for (std::size_t i = 0; i < count; ++i) {
    for (int k = 0; k < 6; ++k)
      if (!std::isfinite(arrays[k][i])) return bad(k, i, "must be finite");
    for (int k = 6; k < 8; ++k)
      if (std::isnan(arrays[k][i])) return bad(k, i, "must not be NaN");
    const double dx = rays->dir_x[i], dy = rays->dir_y[i], dz = rays->dir_z[i];
    const double len2 = dx * dx + dy * dy + dz * dz;
    // The kernel normalises in float: |d|² must stay a normal, finite float.
    if (!(len2 >= 1e-36) || !(len2 <= 1e36)) {
      std::ostringstream s;
      s << call << ": rays direction " << i << " has length " << std::sqrt(len2)
        << " (must be between 1e-18 and 1e18)";
      return invalid(s.str());
    }
  }
  return {};
}

Status prepare(const char* call, const Scene& scene, Isa isa, Method method, std::size_t count,
               const RayStream* rays, Isa* chosen) {
  if (!scene.committed()) return {StatusCode::NotCommitted, std::string(call) + ": scene is not committed"};
  if (int(method) < 0 || int(method) > int(Method::Precise))
    return invalid(std::string(call) + ": method " + std::to_string(int(method)) + " is unknown");
  if (Status s = resolve_isa(isa, chosen); !s.ok()) return s;
  return check_rays(call, count, rays);
}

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
  if (Status s = prepare("intersect", scene, isa, method, count, &rays, &chosen); !s.ok()) return s;
  if (hits.t == nullptr) return invalid("intersect: hits.t is null");
  if (hits.sphere == nullptr) return invalid("intersect: hits.sphere is null");
  const int normals = (hits.ng_x != nullptr) + (hits.ng_y != nullptr) + (hits.ng_z != nullptr);
  if (normals != 0 && normals != 3)
    return invalid("intersect: hits.ng_x, ng_y and ng_z must be all null or all set");
  if (count == 0) return {};
  detail::kernels(chosen).intersect_stream(detail::view_of(scene.data(), accel), method, 0, count, rays, hits);
  return {};
}

Status occluded(const Scene& scene, Isa isa, Method method, Accel accel, std::size_t count,
                const RayStream& rays, uint8_t* occluded) {
  if (Status s = check_accel("occluded", accel); !s.ok()) return s;
  Isa chosen;
  if (Status s = prepare("occluded", scene, isa, method, count, &rays, &chosen); !s.ok()) return s;
  if (occluded == nullptr) return invalid("occluded: occluded is null");
  if (count == 0) return {};
  detail::kernels(chosen).occluded_stream(detail::view_of(scene.data(), accel), method, 0, count, rays, occluded);
  return {};
}

}  // namespace raypack
