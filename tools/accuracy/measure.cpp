// One method on one ISA over one case: primary rays through raypack::intersect,
// occlusion rays from its hits through raypack::occluded and intersect, each
// answer held against the quad reference.
#include "measure.hpp"

#include "float_bits.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace raypack::accuracy {
namespace {

using reference::RefNearest;

struct Stream {
  std::vector<float> ox, oy, oz, dx, dy, dz, tnear, tfar;
  void push(const RefRay& r) {
    ox.push_back(r.org[0]), oy.push_back(r.org[1]), oz.push_back(r.org[2]);
    dx.push_back(r.dir[0]), dy.push_back(r.dir[1]), dz.push_back(r.dir[2]);
    tnear.push_back(r.tnear), tfar.push_back(r.tfar);
  }
  RayStream view() const {
    return {ox.data(), oy.data(), oz.data(), dx.data(), dy.data(), dz.data(), tnear.data(), tfar.data()};
  }
};

struct Hits {
  std::vector<float> t, nx, ny, nz;
  std::vector<int32_t> sphere;
  explicit Hits(std::size_t n) : t(n), nx(n), ny(n), nz(n), sphere(n) {}
  HitStream view() { return {t.data(), sphere.data(), nx.data(), ny.data(), nz.data()}; }
};

void hash_bytes(uint64_t* h, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) *h = (*h ^ p[i]) * 0x100000001b3ull;
}
template <class T>
void hash_vector(uint64_t* h, const std::vector<T>& v) { hash_bytes(h, v.data(), v.size() * sizeof(T)); }

bool fail(const Status& s, std::string* error) {
  *error = s.message;
  return false;
}

bool build(const AccuracyCase& c, Scene* scene, std::string* error) {
  for (const RefSphere& s : c.spheres) {
    Sphere sphere;
    for (int i = 0; i < 3; ++i) sphere.center[i] = s.center[i];
    sphere.radius = s.radius;
    if (Status st = scene->add_sphere(sphere); !st.ok()) return fail(st, error);
  }
  DistantLight light;
  for (int i = 0; i < 3; ++i) light.direction[i] = c.light_direction[i];
  if (Status st = scene->add_distant_light(light); !st.ok()) return fail(st, error);
  if (Status st = scene->commit(); !st.ok()) return fail(st, error);
  return true;
}

double angle_between(const double a[3], const double b[3]) {
  const double cx = a[1] * b[2] - a[2] * b[1], cy = a[2] * b[0] - a[0] * b[2], cz = a[0] * b[1] - a[1] * b[0];
  return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
}

// Primary rays: classification against the reference, t and normal errors.
void judge_primary(const AccuracyCase& c, const CaseReference& ref, const Hits& hits, CaseResult* out) {
  for (std::size_t i = 0; i < c.rays.size(); ++i) {
    const RefNearest& want = ref[i];
    if (want.sphere >= 0) ++out->reference_hits;
    if (want.undecidable) {
      ++out->undecidable;
      continue;
    }
    const int got = hits.sphere[i];
    bool wrong = false;
    if (got < 0 && want.sphere >= 0) {
      ++out->false_misses, wrong = true;
    } else if (got >= 0 && want.sphere < 0) {
      ++out->false_hits, wrong = true;
    } else if (got >= 0 && got != want.sphere) {
      if (hits.t[i] > want.t) {
        ++out->missed_near_hits;
      } else {
        ++out->false_hits;
      }
      wrong = true;
    }
    if (wrong) {
      out->worst_misclassified_bands = std::max(out->worst_misclassified_bands, want.worst_margin_in_bands);
      continue;
    }
    if (got < 0) continue;
    const double err = std::fabs(double(hits.t[i]) - want.t);
    out->t_ulps.push_back(err / reference::float_ulp(want.t));
    out->t_rel.push_back(want.t != 0 ? err / std::fabs(want.t) : err);
    out->t_cond.push_back(err / (0.5 * reference::float_ulp(want.t) + want.t_band));
    const double n[3] = {hits.nx[i], hits.ny[i], hits.nz[i]};
    const double angle = angle_between(n, want.normal);
    out->normal_rad.push_back(angle);
    out->normal_cond.push_back(angle / (0x1p-24 + want.normal_band));
  }
}

}  // namespace

Spread spread_of(std::vector<double> v) {
  Spread s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v[v.size() / 2];
  s.p99 = v[std::size_t(0.99 * double(v.size() - 1))];
  s.max = v.back();
  return s;
}

CaseReference reference_for(const AccuracyCase& c) {
  CaseReference ref;
  ref.reserve(c.rays.size());
  for (const RefRay& r : c.rays) ref.push_back(reference::ref_nearest(r, c.spheres.data(), c.spheres.size()));
  return ref;
}

void shadow_origin(const RefSphere& s, const float n[3], float out[3]) {
  // The kernel's own rounding bound (occlusion_origin uses the same one).
  const float g5 = detail::rounding_gamma(5), g3 = detail::rounding_gamma(3);
  float on[3], p[3], err[3];
  for (int i = 0; i < 3; ++i) {
    on[i] = n[i] * s.radius;
    p[i] = s.center[i] + on[i];
    err[i] = g5 * std::fabs(on[i]) + g3 * (std::fabs(s.center[i]) + std::fabs(on[i]));
  }
  const float offset = std::fabs(n[0]) * err[0] + std::fabs(n[1]) * err[1] + std::fabs(n[2]) * err[2];
  for (int i = 0; i < 3; ++i) out[i] = p[i] + n[i] * offset;
}

bool measure_case(const AccuracyCase& c, const CaseReference& ref, Method method, Isa isa, CaseResult* out,
                  std::string* error) {
  const auto start = std::chrono::steady_clock::now();
  out->case_name = c.name, out->group = c.group, out->distance_ratio = c.distance_ratio;
  out->directions = c.directions;
  out->near_surface = c.near_surface, out->method = method, out->isa = isa;
  out->rays = c.rays.size();
  Scene scene;
  if (!build(c, &scene, error)) return false;

  Stream primary;
  for (const RefRay& r : c.rays) primary.push(r);
  Hits hits(c.rays.size());
  if (Status s = intersect(scene, isa, method, c.rays.size(), primary.view(), hits.view()); !s.ok())
    return fail(s, error);
  judge_primary(c, ref, hits, out);

  // Occlusion rays from every lit kernel hit, built as the renderer builds them.
  float light[3];
  light_vector(c.light_direction, light);
  Stream shadow;
  std::vector<std::size_t> from;  // primary ray index of each shadow ray
  for (std::size_t i = 0; i < c.rays.size(); ++i) {
    if (hits.sphere[i] < 0) continue;
    const float n[3] = {hits.nx[i], hits.ny[i], hits.nz[i]};
    if (!(n[0] * light[0] + n[1] * light[1] + n[2] * light[2] > 0.f)) continue;
    RefRay r;
    shadow_origin(c.spheres[std::size_t(hits.sphere[i])], n, r.org);
    for (int k = 0; k < 3; ++k) r.dir[k] = light[k];
    r.tnear = 0.f, r.tfar = HUGE_VALF;
    shadow.push(r);
    from.push_back(i);
  }
  const std::size_t m = from.size();
  out->shadow_rays = m;
  std::vector<uint8_t> blocked(m);
  Hits blocker(m);
  if (m > 0) {
    if (Status s = occluded(scene, isa, method, m, shadow.view(), blocked.data()); !s.ok()) return fail(s, error);
    if (Status s = intersect(scene, isa, method, m, shadow.view(), blocker.view()); !s.ok()) return fail(s, error);
  }
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t i = from[j];
    const int own = hits.sphere[i];
    const RefRay r = {{shadow.ox[j], shadow.oy[j], shadow.oz[j]}, {light[0], light[1], light[2]}, 0.f, HUGE_VALF};
    const reference::RefSphereHit own_ref = reference::ref_ray_sphere(r, c.spheres[std::size_t(own)]);
    const RefNearest want = reference::ref_nearest(r, c.spheres.data(), c.spheres.size());
    if (own_ref.origin_inside) ++out->origin_inside;
    if (want.sphere >= 0 && want.sphere != own) ++out->reference_blocked;
    if (own_ref.origin_inside || blocker.sphere[j] == own) {
      ++out->self_intersections;
    } else if (want.undecidable) {
      ++out->shadow_undecidable;
    } else if (blocked[j] && want.sphere < 0) {
      ++out->false_occlusions;
    } else if (!blocked[j] && want.sphere >= 0) {
      ++out->missed_occlusions;
    }
    // The ideal ray from the exact hit point: did the offset jump over a blocker?
    if (!blocked[j] && own == ref[i].sphere && !ref[i].undecidable) {
      const RefNearest ideal = reference::ref_ideal_shadow(c.rays[i], c.spheres.data(), c.spheres.size(), own, light);
      if (ideal.sphere >= 0 && !ideal.undecidable) ++out->gaps_swallowed;
    }
  }
  uint64_t h = 0xcbf29ce484222325ull;
  for (const Hits* k : {&hits, &blocker}) {
    hash_vector(&h, k->t), hash_vector(&h, k->sphere);
    hash_vector(&h, k->nx), hash_vector(&h, k->ny), hash_vector(&h, k->nz);
  }
  hash_vector(&h, blocked);
  out->answer_hash = h;
  out->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return true;
}

}  // namespace raypack::accuracy
