// Scene building and validation: what callers add, checked, and laid out as
// padded SoA arrays with r² and light radiance precomputed.
#include "scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <new>
#include <sstream>

namespace raypack {
namespace detail {

SceneView view_of(const SceneData& d, Accel accel, Isa isa, Workload w) {
  const Bvh* bvh = d.bvh && uses_bvh(accel, d.sphere_count, d.huge.size(), isa, w) ? d.bvh.get() : nullptr;
  return SceneView{d.sphere_count, d.padded_count, d.cx.data(), d.cy.data(), d.cz.data(),
                   d.radius.data(), d.radius2.data(), d.albedo_r.data(),
                   d.albedo_g.data(), d.albedo_b.data(), d.light_count, d.light_x.data(),
                   d.light_y.data(), d.light_z.data(), d.radiance_r.data(), d.radiance_g.data(),
                   d.radiance_b.data(), {d.background[0], d.background[1], d.background[2]}, bvh,
                   d.bvh ? d.bvh->root_lo : nullptr, d.bvh ? d.bvh->root_hi : nullptr,
                   bvh ? d.shadow_grids.data() : nullptr, bvh ? d.shadow_grids.size() : 0,
                   d.bvh ? d.huge.data() : nullptr, d.bvh ? d.huge.size() : 0};
}

}  // namespace detail

namespace {

Status invalid(const std::string& message) { return {StatusCode::InvalidArgument, message}; }

std::string describe(float v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

Status check_not_committed(const detail::SceneData& d) {
  if (d.committed)
    return {StatusCode::NotCommitted, "scene: already committed; it is read-only after commit()"};
  return {};
}

}  // namespace

Scene::Scene() : data_(std::make_unique<detail::SceneData>()) {}
Scene::~Scene() = default;
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;

Status Scene::add_spheres(std::size_t count, const float* cx, const float* cy, const float* cz,
                          const float* radius, const float* albedo_r, const float* albedo_g,
                          const float* albedo_b) {
  if (Status s = check_not_committed(*data_); !s.ok()) return s;
  if (count == 0) return {};
  const char* names[] = {"cx", "cy", "cz", "radius"};
  const float* arrays[] = {cx, cy, cz, radius};
  for (int k = 0; k < 4; ++k)
    if (arrays[k] == nullptr) return invalid(std::string("add_spheres: ") + names[k] + " is null");
  const float* albedo[] = {albedo_r, albedo_g, albedo_b};
  const std::size_t first = data_->spheres.size();
  // Check everything before adding anything: a failed call leaves the scene as it was.
  for (std::size_t i = 0; i < count; ++i) {
    // The message is only built for the sphere that fails.
    auto where = [&] { return "sphere " + std::to_string(first + i) + ": "; };
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(arrays[k][i]))
        return invalid(where() + names[k] + " is " + describe(arrays[k][i]) + " (must be finite)");
    // r² must be a normal float, or the kernels' r² underflows to 0 or overflows.
    if (!(radius[i] >= kMinRadius && radius[i] <= kMaxRadius))
      return invalid(where() + "radius is " + describe(radius[i]) + " (must be in [1e-18, 1e18])");
    for (int k = 0; k < 3; ++k)
      if (albedo[k] != nullptr && (!std::isfinite(albedo[k][i]) || albedo[k][i] < 0.f))
        return invalid(where() + "albedo[" + std::to_string(k) + "] is " + describe(albedo[k][i]) +
                       " (must be finite and >= 0)");
  }
  try {
    // Room for the whole call at once, still growing geometrically: adding
    // spheres one call at a time stays linear.
    auto& spheres = data_->spheres;
    if (count > spheres.max_size() - first) throw std::bad_alloc();
    if (spheres.capacity() - first < count) spheres.reserve(std::max(first + count, 2 * spheres.capacity()));
    for (std::size_t i = 0; i < count; ++i) {
      Sphere s;
      s.center[0] = cx[i];
      s.center[1] = cy[i];
      s.center[2] = cz[i];
      s.radius = radius[i];
      for (int k = 0; k < 3; ++k) s.albedo[k] = albedo[k] ? albedo[k][i] : kDefaultAlbedo;
      data_->spheres.push_back(s);
    }
  } catch (const std::bad_alloc&) {
    data_->spheres.resize(first);  // leave the scene as it was
    return {StatusCode::OutOfMemory, "add_spheres: out of memory for " + std::to_string(count) + " spheres"};
  }
  return {};
}

Status Scene::add_sphere(const Sphere& s) {
  return add_spheres(1, &s.center[0], &s.center[1], &s.center[2], &s.radius, &s.albedo[0],
                     &s.albedo[1], &s.albedo[2]);
}

Status Scene::add_distant_light(const DistantLight& light) {
  if (Status s = check_not_committed(*data_); !s.ok()) return s;
  const std::string where = "light " + std::to_string(data_->lights.size()) + ": ";
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(light.direction[k]))
      return invalid(where + "direction[" + std::to_string(k) + "] is " +
                     describe(light.direction[k]) + " (must be finite)");
  const double len2 = double(light.direction[0]) * light.direction[0] +
                      double(light.direction[1]) * light.direction[1] +
                      double(light.direction[2]) * light.direction[2];
  if (!(len2 > 0.0)) return invalid(where + "direction has zero length");
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(light.color[k]) || light.color[k] < 0.f)
      return invalid(where + "color[" + std::to_string(k) + "] is " + describe(light.color[k]) +
                     " (must be finite and >= 0)");
  if (!std::isfinite(light.intensity) || light.intensity < 0.f)
    return invalid(where + "intensity is " + describe(light.intensity) + " (must be finite and >= 0)");
  data_->lights.push_back(light);
  return {};
}

Status Scene::set_background(float r, float g, float b) {
  if (Status s = check_not_committed(*data_); !s.ok()) return s;
  const float rgb[3] = {r, g, b};
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(rgb[k]))
      return invalid("background[" + std::to_string(k) + "] is " + describe(rgb[k]) + " (must be finite)");
  for (int k = 0; k < 3; ++k) data_->background[k] = rgb[k];
  return {};
}

Status Scene::commit() { return commit(0); }

Status Scene::commit(unsigned build_threads) {
  if (Status s = check_not_committed(*data_); !s.ok()) return s;
  detail::SceneData& d = *data_;
  const std::size_t n = d.spheres.size();
  const std::size_t padded = (n + detail::kSpherePadding - 1) / detail::kSpherePadding * detail::kSpherePadding;
  try {
    for (detail::FloatArray* a : {&d.cx, &d.cy, &d.cz, &d.radius, &d.radius2,
                                  &d.albedo_r, &d.albedo_g, &d.albedo_b})
      a->assign(padded == 0 ? detail::kSpherePadding : padded, 0.f);
    for (detail::FloatArray* a : {&d.light_x, &d.light_y, &d.light_z, &d.radiance_r,
                                  &d.radiance_g, &d.radiance_b})
      a->assign(d.lights.size(), 0.f);
  } catch (const std::bad_alloc&) {
    return {StatusCode::OutOfMemory, "commit: out of memory laying out " + std::to_string(n) + " spheres"};
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Sphere& s = d.spheres[i];
    d.cx[i] = s.center[0];
    d.cy[i] = s.center[1];
    d.cz[i] = s.center[2];
    d.radius[i] = s.radius;
    d.radius2[i] = s.radius * s.radius;
    d.albedo_r[i] = s.albedo[0];
    d.albedo_g[i] = s.albedo[1];
    d.albedo_b[i] = s.albedo[2];
  }
  // Padding: r² = -1 makes every method's discriminant negative, so no ray hits.
  for (std::size_t i = n; i < d.radius2.size(); ++i) d.radius2[i] = -1.f;
  constexpr double kInvPi = 0.318309886183790671537767526745;
  for (std::size_t i = 0; i < d.lights.size(); ++i) {
    const DistantLight& l = d.lights[i];
    const double x = l.direction[0], y = l.direction[1], z = l.direction[2];
    const double len = std::sqrt(x * x + y * y + z * z);
    d.light_x[i] = float(-x / len);
    d.light_y[i] = float(-y / len);
    d.light_z[i] = float(-z / len);
    // Saturated at FLT_MAX: a light too bright for float is the brightest one.
    const double top = double(std::numeric_limits<float>::max());
    d.radiance_r[i] = float(std::min(top, double(l.intensity) * l.color[0] * kInvPi));
    d.radiance_g[i] = float(std::min(top, double(l.intensity) * l.color[1] * kInvPi));
    d.radiance_b[i] = float(std::min(top, double(l.intensity) * l.color[2] * kInvPi));
  }
  try {
    d.huge = detail::find_huge_spheres(n, d.radius.data());
    if (n > 0) d.bvh = detail::build_bvh(n, d.cx.data(), d.cy.data(), d.cz.data(), d.radius.data(),
                                         d.radius2.data(), build_threads, d.huge.data(), d.huge.size());
    if (d.bvh && d.bvh->huge_count != d.huge.size()) d.huge.clear();
  } catch (const std::bad_alloc&) {
    return {StatusCode::OutOfMemory, "commit: out of memory building the BVH over " + std::to_string(n) + " spheres"};
  }
  try {
    if (d.bvh)
      d.shadow_grids = detail::build_shadow_grids(*d.bvh, d.lights.size(), d.light_x.data(),
                                                  d.light_y.data(), d.light_z.data());
  } catch (const std::bad_alloc&) {
    d.bvh.reset();
    return {StatusCode::OutOfMemory, "commit: out of memory building the shadow grids over " + std::to_string(n) + " spheres"};
  }
  d.sphere_count = n;
  d.padded_count = padded;
  d.light_count = d.lights.size();
  d.spheres.clear();
  d.spheres.shrink_to_fit();
  d.committed = true;
  return {};
}

bool Scene::committed() const { return data_->committed; }
std::size_t Scene::accel_bytes() const {
  std::size_t bytes = data_->bvh ? data_->bvh->bytes() : 0;
  for (const detail::ShadowGrid& g : data_->shadow_grids) bytes += g.bytes();
  return bytes;
}
std::size_t Scene::sphere_count() const {
  return data_->committed ? data_->sphere_count : data_->spheres.size();
}
std::size_t Scene::light_count() const { return data_->lights.size(); }

}  // namespace raypack
