// Random scenes, ray streams and the double-precision reference for the
// embedding tests (written from the geometry, not from the kernel's code).
#include "c_api_fixtures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace raypack::testing {

uint64_t Rng::next() {
  uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

float Rng::uniform(float lo, float hi) { return lo + (hi - lo) * (float(next() >> 40) * (1.f / 16777216.f)); }

Spheres random_spheres(std::size_t count, uint64_t seed, float extent) {
  Rng rng{seed};
  Spheres s;
  for (std::size_t i = 0; i < count; ++i) {
    s.cx.push_back(rng.uniform(-extent, extent));
    s.cy.push_back(rng.uniform(-extent, extent));
    s.cz.push_back(rng.uniform(-extent, extent));
    s.radius.push_back(rng.uniform(0.2f, 1.5f));
    s.albedo_r.push_back(rng.uniform(0.f, 1.f));
    s.albedo_g.push_back(rng.uniform(0.f, 1.f));
    s.albedo_b.push_back(rng.uniform(0.f, 1.f));
  }
  return s;
}

RPrays Rays::c_view() const {
  return {org_x.data(), org_y.data(), org_z.data(), dir_x.data(), dir_y.data(), dir_z.data(), tnear.data(),
          tfar.data()};
}

raypack::RayStream Rays::cpp_view() const {
  return {org_x.data(), org_y.data(), org_z.data(), dir_x.data(), dir_y.data(), dir_z.data(), tnear.data(),
          tfar.data()};
}

namespace {

void push_ray(Rays& r, const float o[3], const float d[3], float tnear, float tfar) {
  r.org_x.push_back(o[0]), r.org_y.push_back(o[1]), r.org_z.push_back(o[2]);
  r.dir_x.push_back(d[0]), r.dir_y.push_back(d[1]), r.dir_z.push_back(d[2]);
  r.tnear.push_back(tnear), r.tfar.push_back(tfar);
}

}  // namespace

Rays camera_rays(uint32_t width, uint32_t height) {
  Rays r;
  const float origin[3] = {0.f, 0.f, 20.f};
  const double half_h = std::tan(25.0 * 3.14159265358979323846 / 180.0);
  const double half_w = half_h * width / height;
  for (uint32_t y = 0; y < height; ++y)
    for (uint32_t x = 0; x < width; ++x) {
      const double sx = (2.0 * (x + 0.5) / width - 1.0) * half_w;
      const double sy = (1.0 - 2.0 * (y + 0.5) / height) * half_h;
      const float d[3] = {float(sx), float(sy), -1.f};
      push_ray(r, origin, d, 0.f, std::numeric_limits<float>::infinity());
    }
  return r;
}

Rays random_rays(std::size_t count, uint64_t seed, float extent) {
  Rng rng{seed};
  Rays r;
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < count; ++i) {
    const float o[3] = {rng.uniform(-extent, extent), rng.uniform(-extent, extent), rng.uniform(-extent, extent)};
    float d[3];
    double len2;
    do {
      for (float& v : d) v = rng.uniform(-1.f, 1.f);
      len2 = double(d[0]) * d[0] + double(d[1]) * d[1] + double(d[2]) * d[2];
    } while (len2 < 0.01 || len2 > 1.0);
    const float scale = rng.uniform(0.3f, 3.f) / float(std::sqrt(len2));
    for (float& v : d) v *= scale;
    const float kind = rng.uniform(0.f, 1.f);
    float tnear = 0.f, tfar = inf;
    if (kind < 0.4f) {
      tnear = rng.uniform(-2.f, 5.f);
      tfar = tnear + rng.uniform(0.f, 30.f);
    } else if (kind < 0.45f) {
      tnear = 3.f, tfar = 1.f;  // empty range: never a hit
    }
    push_ray(r, o, d, tnear, tfar);
  }
  return r;
}

Hits::Hits(std::size_t count)
    : t(count, kMarkerFloat), ng_x(count, kMarkerFloat), ng_y(count, kMarkerFloat), ng_z(count, kMarkerFloat),
      sphere(count, kMarkerId) {}

RPhits Hits::c_view(bool normals) {
  return {t.data(), sphere.data(), normals ? ng_x.data() : nullptr, normals ? ng_y.data() : nullptr,
          normals ? ng_z.data() : nullptr};
}

raypack::HitStream Hits::cpp_view(bool normals) {
  return {t.data(), sphere.data(), normals ? ng_x.data() : nullptr, normals ? ng_y.data() : nullptr,
          normals ? ng_z.data() : nullptr};
}

bool Hits::untouched() const {
  auto marked = [](const std::vector<float>& v) {
    return std::all_of(v.begin(), v.end(), [](float x) { return x == kMarkerFloat; });
  };
  return marked(t) && marked(ng_x) && marked(ng_y) && marked(ng_z) &&
         std::all_of(sphere.begin(), sphere.end(), [](int32_t id) { return id == kMarkerId; });
}

RPscene make_c_scene(const Spheres& s) {
  RPscene scene = rp_scene_new();
  if (scene == nullptr || rp_scene_add_spheres(scene, s.size(), s.cx.data(), s.cy.data(), s.cz.data(),
                                               s.radius.data(), s.albedo_r.data(), s.albedo_g.data(),
                                               s.albedo_b.data()) != RP_OK ||
      rp_scene_add_distant_light(scene, -1.f, -2.f, -0.5f, 1.f, 0.9f, 0.8f, 3.f) != RP_OK ||
      rp_scene_set_background(scene, 0.2f, 0.3f, 0.4f) != RP_OK || rp_scene_commit(scene) != RP_OK)
    throw std::runtime_error(std::string("make_c_scene: ") + rp_last_error());
  return scene;
}

raypack::Scene make_cpp_scene(const Spheres& s) {
  raypack::Scene scene;
  raypack::DistantLight light;
  light.direction[0] = -1.f, light.direction[1] = -2.f, light.direction[2] = -0.5f;
  light.color[0] = 1.f, light.color[1] = 0.9f, light.color[2] = 0.8f;
  light.intensity = 3.f;
  for (const raypack::Status& st :
       {scene.add_spheres(s.size(), s.cx.data(), s.cy.data(), s.cz.data(), s.radius.data(), s.albedo_r.data(),
                          s.albedo_g.data(), s.albedo_b.data()),
        scene.add_distant_light(light), scene.set_background(0.2f, 0.3f, 0.4f), scene.commit()})
    if (!st.ok()) throw std::runtime_error("make_cpp_scene: " + st.message);
  return scene;
}

namespace {

/// One sphere as the ray sees it, in long double and in the caller's t units.
struct Crossing {
  bool hit;      ///< the line meets the sphere
  bool tangent;  ///< so close to the silhouette that float arithmetic may decide either way
  long double t0, t1;  ///< the roots (when hit)
  long double foot;    ///< t of the point nearest the centre
};

Crossing cross(const Spheres& s, std::size_t k, const Rays& r, std::size_t i) {
  using LD = long double;
  const LD f[3] = {LD(r.org_x[i]) - s.cx[k], LD(r.org_y[i]) - s.cy[k], LD(r.org_z[i]) - s.cz[k]};
  const LD d[3] = {r.dir_x[i], r.dir_y[i], r.dir_z[i]};
  const LD a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const LD b = f[0] * d[0] + f[1] * d[1] + f[2] * d[2];
  const LD f2 = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
  LD perp2 = 0;
  for (int j = 0; j < 3; ++j) {
    const LD p = f[j] - d[j] * (b / a);
    perp2 += p * p;
  }
  const LD r2 = LD(s.radius[k]) * s.radius[k];
  const LD disc = r2 - perp2;  // squared half-chord, world units
  Crossing c;
  // float32 work with |f| ~ 20 errs by a few 1e-7 of |f|^2 + r^2 (more for the
  // naive formula); the margin is generous so only true near-misses are skipped.
  c.tangent = std::fabs(disc) < 2e-3L * r2 + 2e-5L * (f2 + r2);
  c.hit = disc >= 0;
  c.foot = -b / a;
  const LD half = c.hit ? std::sqrt(a * disc) : 0;
  c.t0 = (-b - half) / a;
  c.t1 = (-b + half) / a;
  return c;
}

/// True when a root is so close to an end of [tnear, tfar] that rounding decides.
bool near_limits(const Crossing& c, float tnear, float tfar) {
  const long double scale = 1e-4L * (std::fabs(c.t0) + std::fabs(c.t1) + 1);
  for (long double t : {c.t0, c.t1})
    for (float limit : {tnear, tfar})
      if (std::isfinite(limit) && std::fabs(t - limit) <= scale) return true;
  return false;
}

}  // namespace

ReferenceHit reference_nearest(const Spheres& s, const Rays& r, std::size_t i) {
  const long double inf = std::numeric_limits<long double>::infinity();
  const float tnear = r.tnear[i], tfar = r.tfar[i];
  ReferenceHit best;
  long double best_t = inf, second_t = inf, grazing_t = inf;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Crossing c = cross(s, k, r, i);
    if (c.tangent) {
      // A grazing sphere may or may not count; it matters if it could be nearest.
      if (c.foot >= tnear - 1e-3L * (std::fabs(c.foot) + 1) && c.foot <= tfar) grazing_t = std::min(grazing_t, c.foot);
      continue;
    }
    if (!c.hit) continue;
    if (near_limits(c, tnear, tfar)) best.clear = false;
    const long double t = c.t0 >= tnear ? c.t0 : c.t1;
    if (!(t >= tnear && t <= tfar)) continue;
    if (t < best_t) {
      second_t = best_t;
      best_t = t;
      best.sphere = int32_t(k);
    } else {
      second_t = std::min(second_t, t);
    }
  }
  if (best.sphere < 0) {
    if (std::isfinite(grazing_t)) best.clear = false;
  } else {
    const long double slack = 1e-3L * (std::fabs(best_t) + 1);
    if (grazing_t <= best_t + slack || second_t - best_t <= slack) best.clear = false;
  }
  best.t = double(best_t);
  return best;
}

ReferenceHit reference_occluded(const Spheres& s, const Rays& r, std::size_t i) {
  const float tnear = r.tnear[i], tfar = r.tfar[i];
  ReferenceHit any;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Crossing c = cross(s, k, r, i);
    if (c.tangent) {
      if (c.foot >= tnear - 1e-3L * (std::fabs(c.foot) + 1) && c.foot <= tfar) any.clear = false;
      continue;
    }
    if (!c.hit) continue;
    if (near_limits(c, tnear, tfar)) any.clear = false;
    const bool inside = (c.t0 >= tnear && c.t0 <= tfar) || (c.t1 >= tnear && c.t1 <= tfar);
    if (inside && any.sphere < 0) any.sphere = int32_t(k), any.t = double(c.t0 >= tnear ? c.t0 : c.t1);
  }
  return any;
}

const char* isa_label(RPisa isa) {
  switch (isa) {
    case RP_ISA_AUTO: return "auto";
    case RP_ISA_SCALAR: return "scalar";
    case RP_ISA_AVX2: return "avx2";
    case RP_ISA_AVX512: return "avx512";
  }
  return "?";
}

const char* method_label(RPmethod method) {
  switch (method) {
    case RP_METHOD_STABLE: return "stable";
    case RP_METHOD_NAIVE: return "naive";
    case RP_METHOD_GEOMETRIC: return "geometric";
    case RP_METHOD_PRECISE: return "precise";
  }
  return "?";
}

std::vector<IsaMethod> isa_method_cases(bool with_auto) {
  std::vector<IsaMethod> cases;
  if (with_auto)
    for (RPmethod method : kAllMethods) cases.push_back({RP_ISA_AUTO, method});
  for (RPisa isa : kAllIsas)
    for (RPmethod method : kAllMethods) cases.push_back({isa, method});
  return cases;
}

std::string isa_method_label(const IsaMethod& c) {
  return std::string(isa_label(c.isa)) + "_" + method_label(c.method);
}

}  // namespace raypack::testing
