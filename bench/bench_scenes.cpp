// Scene cache, camera rays by the documented convention, reference images.
#include "bench_scenes.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include "families.hpp"
#include "suite.hpp"

namespace raypack::bench {

void RayArrays::resize(std::size_t n) {
  for (auto* v : {&org_x, &org_y, &org_z, &dir_x, &dir_y, &dir_z, &tnear, &tfar}) v->resize(n);
}

RayStream RayArrays::stream(std::size_t o) const {
  return {org_x.data() + o, org_y.data() + o, org_z.data() + o, dir_x.data() + o,
          dir_y.data() + o, dir_z.data() + o, tnear.data() + o, tfar.data() + o};
}

RayArrays camera_rays(const Camera& c) {
  double fwd[3], right[3], up[3];
  for (int k = 0; k < 3; ++k) fwd[k] = double(c.look_at[k]) - c.pos[k];
  auto normalize = [](double* v) {
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; ++k) v[k] /= len;
  };
  normalize(fwd);
  right[0] = fwd[1] * c.up[2] - fwd[2] * c.up[1];
  right[1] = fwd[2] * c.up[0] - fwd[0] * c.up[2];
  right[2] = fwd[0] * c.up[1] - fwd[1] * c.up[0];
  normalize(right);
  up[0] = right[1] * fwd[2] - right[2] * fwd[1];
  up[1] = right[2] * fwd[0] - right[0] * fwd[2];
  up[2] = right[0] * fwd[1] - right[1] * fwd[0];
  const double half_h = std::tan(double(c.vfov_deg) * M_PI / 360.0);
  const double half_w = half_h * c.width / c.height;
  RayArrays r;
  r.resize(std::size_t(c.width) * c.height);
  for (uint32_t y = 0; y < c.height; ++y) {
    for (uint32_t x = 0; x < c.width; ++x) {
      // Image-plane coordinates at distance 1: u to the right, v upwards.
      const double u = (2.0 * (x + 0.5) / c.width - 1.0) * half_w;
      const double v = (1.0 - 2.0 * (y + 0.5) / c.height) * half_h;
      double d[3];
      for (int k = 0; k < 3; ++k) d[k] = fwd[k] + u * right[k] + v * up[k];
      normalize(d);
      const std::size_t i = std::size_t(y) * c.width + x;
      r.org_x[i] = c.pos[0], r.org_y[i] = c.pos[1], r.org_z[i] = c.pos[2];
      r.dir_x[i] = float(d[0]), r.dir_y[i] = float(d[1]), r.dir_z[i] = float(d[2]);
      r.tnear[i] = 0.f;
      r.tfar[i] = std::numeric_limits<float>::infinity();
    }
  }
  return r;
}

void to_light(const DistantLight& l, float out[3]) {
  const double len = std::sqrt(double(l.direction[0]) * l.direction[0] + double(l.direction[1]) * l.direction[1] +
                               double(l.direction[2]) * l.direction[2]);
  for (int k = 0; k < 3; ++k) out[k] = float(-l.direction[k] / len);
}

void BenchScene::compute_hits() {
  if (have_hits_) return;
  const std::size_t n = primary.size();
  std::vector<int32_t> sphere(n);
  hit_t_.resize(n), ng_x_.resize(n), ng_y_.resize(n), ng_z_.resize(n);
  std::string error;
  parallel_chunks(n, 4096, all_cores(), [&](std::size_t b, std::size_t e) {
    const HitStream hits{hit_t_.data() + b, sphere.data() + b, ng_x_.data() + b, ng_y_.data() + b,
                         ng_z_.data() + b};
    if (Status s = intersect(scene, Isa::Auto, Method::Stable, reference_accel, e - b, primary.stream(b), hits); !s.ok())
      error = s.message;
  });
  if (!error.empty()) throw std::runtime_error("reference hits of " + name + ": " + error);
  hit_.resize(n);
  for (std::size_t i = 0; i < n; ++i) hit_[i] = sphere[i] >= 0;
  have_hits_ = true;
}

const Image& BenchScene::reference(bool shadows) {
  Image& ref = reference_[shadows];
  if (have_reference_[shadows]) return ref;
  compute_hits();
  const Camera& cam = desc.camera;
  ref.width = cam.width;
  ref.height = cam.height;
  ref.rgb.resize(std::size_t(cam.width) * cam.height * 3);
  RenderOptions options;
  options.shadows = shadows;
  options.threads = all_cores();
  options.accel = reference_accel;
  if (Status s = render(scene, cam, options, ref.rgb.data()); !s.ok())
    throw std::runtime_error("reference render of " + name + ": " + s.message);
  ref.hit = hit_;
  have_reference_[shadows] = true;
  return ref;
}

const RayArrays& BenchScene::shadow_rays() {
  if (have_shadow_rays_) return shadow_;
  compute_hits();
  float light[3] = {0.f, 1.f, 0.f};
  if (!desc.lights.empty()) to_light(desc.lights[0], light);
  for (std::size_t i = 0; i < primary.size(); ++i) {
    if (!hit_[i]) continue;
    const float n[3] = {ng_x_[i], ng_y_[i], ng_z_[i]};
    if (n[0] * light[0] + n[1] * light[1] + n[2] * light[2] <= 0.f) continue;
    const float p[3] = {primary.org_x[i] + hit_t_[i] * primary.dir_x[i],
                        primary.org_y[i] + hit_t_[i] * primary.dir_y[i],
                        primary.org_z[i] + hit_t_[i] * primary.dir_z[i]};
    // A small offset along the normal, scaled with the hit point's magnitude.
    const float offset = 1e-4f * (1.f + std::fmax(std::fabs(p[0]), std::fmax(std::fabs(p[1]), std::fabs(p[2]))));
    shadow_.org_x.push_back(p[0] + n[0] * offset);
    shadow_.org_y.push_back(p[1] + n[1] * offset);
    shadow_.org_z.push_back(p[2] + n[2] * offset);
    shadow_.dir_x.push_back(light[0]);
    shadow_.dir_y.push_back(light[1]);
    shadow_.dir_z.push_back(light[2]);
    shadow_.tnear.push_back(0.f);
    shadow_.tfar.push_back(std::numeric_limits<float>::infinity());
  }
  have_shadow_rays_ = true;
  return shadow_;
}

const std::vector<uint8_t>& BenchScene::occlusion_reference() {
  if (have_occlusion_) return occlusion_;
  const RayArrays& rays = shadow_rays();
  occlusion_.assign(rays.size(), 0);
  std::string error;
  parallel_chunks(rays.size(), 4096, all_cores(), [&](std::size_t b, std::size_t e) {
    if (Status s = occluded(scene, Isa::Auto, Method::Stable, reference_accel, e - b, rays.stream(b), occlusion_.data() + b); !s.ok())
      error = s.message;
  });
  if (!error.empty()) throw std::runtime_error("reference occlusion of " + name + ": " + error);
  have_occlusion_ = true;
  return occlusion_;
}

namespace {

/// As tools::build_scene, but all spheres in one add_spheres call: adding a
/// million spheres one add_sphere at a time takes quadratic time in raypack 0.1
/// (each call reserves exactly one more sphere).
Status build_in_one_call(const tools::SceneDesc& desc, Scene* scene) {
  const std::size_t n = desc.spheres.size();
  std::vector<float> soa[7];
  for (auto& v : soa) v.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const raypack::Sphere& sp = desc.spheres[i];
    soa[0][i] = sp.center[0], soa[1][i] = sp.center[1], soa[2][i] = sp.center[2], soa[3][i] = sp.radius;
    soa[4][i] = sp.albedo[0], soa[5][i] = sp.albedo[1], soa[6][i] = sp.albedo[2];
  }
  if (Status st = scene->add_spheres(n, soa[0].data(), soa[1].data(), soa[2].data(), soa[3].data(), soa[4].data(),
                                     soa[5].data(), soa[6].data());
      !st.ok())
    return st;
  for (const DistantLight& l : desc.lights)
    if (Status st = scene->add_distant_light(l); !st.ok()) return st;
  if (Status st = scene->set_background(desc.background[0], desc.background[1], desc.background[2]); !st.ok())
    return st;
  return scene->commit();
}

}  // namespace

BenchScene& bench_scene(const std::string& name) {
  static std::map<std::string, std::unique_ptr<BenchScene>> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return *it->second;
  auto s = std::make_unique<BenchScene>();
  s->name = name;
  if (!tools::builtin_scene(name, 1, &s->desc)) throw std::runtime_error("unknown scene " + name);
  if (Status st = build_in_one_call(s->desc, &s->scene); !st.ok())
    throw std::runtime_error("scene " + name + ": " + st.message);
  s->primary = camera_rays(s->desc.camera);
  s->reference_accel = reference_brute_force_ok(name) ? Accel::Brute : Accel::Bvh;
  return *cache.emplace(name, std::move(s)).first->second;
}

const tools::SceneDesc& bench_scene_desc(const std::string& name) {
  static std::map<std::string, tools::SceneDesc> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  tools::SceneDesc desc;
  if (!tools::builtin_scene(name, 1, &desc)) throw std::runtime_error("unknown scene " + name);
  return cache.emplace(name, std::move(desc)).first->second;
}

std::size_t scene_sphere_count(const std::string& name) {
  if (name == "default") return tools::default_scene().spheres.size();
  const std::size_t dash = name.rfind('-');
  return dash == std::string::npos ? 0 : std::stoul(name.substr(dash + 1));
}

tools::SceneDesc baseline_desc(const BenchScene& scene, const std::string& path) {
  tools::SceneDesc d = scene.desc;
  if (perturb_hits(path) && !d.spheres.empty()) d.spheres.erase(d.spheres.begin());
  return d;
}

}  // namespace raypack::bench
