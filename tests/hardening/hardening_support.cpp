// Tracing, cross-path comparison and reference judging for the hardening tests.
#include "hardening_support.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

namespace raypack::testing {

void Rays::add(const RefRay& r) {
  ox.push_back(r.org[0]), oy.push_back(r.org[1]), oz.push_back(r.org[2]);
  dx.push_back(r.dir[0]), dy.push_back(r.dir[1]), dz.push_back(r.dir[2]);
  tnear.push_back(r.tnear), tfar.push_back(r.tfar);
}

RefRay Rays::at(std::size_t i) const {
  return {{ox[i], oy[i], oz[i]}, {dx[i], dy[i], dz[i]}, tnear[i], tfar[i]};
}

RayStream Rays::view() const {
  return {ox.data(), oy.data(), oz.data(), dx.data(), dy.data(), dz.data(), tnear.data(), tfar.data()};
}

RefRay ray(float ox, float oy, float oz, float dx, float dy, float dz, float tnear, float tfar) {
  return {{ox, oy, oz}, {dx, dy, dz}, tnear, tfar};
}

RefSphere sphere(float x, float y, float z, float r) { return {{x, y, z}, r}; }

void build_scene(const std::vector<RefSphere>& spheres, Scene* scene) {
  for (const RefSphere& s : spheres) {
    Sphere sp;
    for (int k = 0; k < 3; ++k) sp.center[k] = s.center[k];
    sp.radius = s.radius;
    const Status st = scene->add_sphere(sp);
    ASSERT_TRUE(st.ok()) << st.message;
  }
  const Status st = scene->commit();
  ASSERT_TRUE(st.ok()) << st.message;
}

Traced trace(const Scene& scene, Isa isa, Method method, const Rays& rays, Accel accel) {
  const std::size_t n = rays.size();
  Traced out;
  out.t.assign(n, -1.f), out.nx.assign(n, -1.f), out.ny.assign(n, -1.f), out.nz.assign(n, -1.f);
  out.sphere.assign(n, -2), out.occluded.assign(n, 0xAB);
  const HitStream hits{out.t.data(), out.sphere.data(), out.nx.data(), out.ny.data(), out.nz.data()};
  const Status a = intersect(scene, isa, method, accel, n, rays.view(), hits);
  EXPECT_TRUE(a.ok()) << isa_name(isa) << " " << method_name(method) << ": " << a.message;
  const Status b = occluded(scene, isa, method, accel, n, rays.view(), out.occluded.data());
  EXPECT_TRUE(b.ok()) << isa_name(isa) << " " << method_name(method) << ": " << b.message;
  return out;
}

Traced trace_both_accels(const Scene& scene, Isa isa, Method method, const Rays& rays) {
  const Traced brute = trace(scene, isa, method, rays, Accel::Brute);
  const Traced bvh = trace(scene, isa, method, rays, Accel::Bvh);
  EXPECT_TRUE(same_bits(brute, bvh)) << isa_name(isa) << " " << method_name(method) << ": BVH differs from brute force";
  return brute;
}

uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

bool same_bits(const Traced& a, const Traced& b) {
  if (a.sphere != b.sphere || a.occluded != b.occluded) return false;
  const std::vector<float>* fa[] = {&a.t, &a.nx, &a.ny, &a.nz};
  const std::vector<float>* fb[] = {&b.t, &b.nx, &b.ny, &b.nz};
  for (int k = 0; k < 4; ++k) {
    if (fa[k]->size() != fb[k]->size()) return false;
    for (std::size_t i = 0; i < fa[k]->size(); ++i)
      if (bits((*fa[k])[i]) != bits((*fb[k])[i])) return false;
  }
  return true;
}

std::vector<Isa> supported_isas() {
  std::vector<Isa> out;
  for (Isa isa : kAllIsas)
    if (isa_supported(isa)) out.push_back(isa);
  return out;
}

namespace {

// Float rounding in the kernels is a few ulps of the largest magnitude
// involved; these thresholds sit orders of magnitude above that and far below
// any geometric error worth the name.
constexpr double kSurfaceTolerance = 1e-4;
constexpr double kClearMargin = 1e-2;

std::string judge_one(const Traced& got, std::size_t i, const RefRay& r,
                      const std::vector<RefSphere>& spheres, bool miss_allowed) {
  std::ostringstream why;
  const reference::RefNearest ref = reference::ref_nearest(r, spheres.data(), spheres.size());
  const long ref_index = ref.sphere;
  const bool ref_hit = ref.sphere >= 0;
  const int32_t id = got.sphere[i];
  const bool occluded = got.occluded[i] == 1;
  if (got.occluded[i] > 1) return "occluded flag is not 0 or 1";
  if (id == -1) {
    if (!std::isinf(got.t[i]) || got.t[i] < 0) why << "miss with t = " << got.t[i] << " (want +inf); ";
    if (got.nx[i] != 0.f || got.ny[i] != 0.f || got.nz[i] != 0.f) why << "miss with a non-zero normal; ";
    // Clear: the ray passes well inside the sphere and the root is well inside the range.
    const double radius = ref_index < 0 ? 0.0 : double(spheres[std::size_t(ref_index)].radius);
    const bool clear = ref_hit && ref.depth > kClearMargin && ref.range_slack > kClearMargin * radius;
    if (clear && !miss_allowed) why << "missed a clear hit on sphere " << ref_index << " at t = " << ref.t << "; ";
    // The same test decides both calls, so occlusion without a nearest hit is wrong.
    if (occluded) why << "occluded although intersect found no hit; ";
    return why.str();
  }
  if (id < 0 || std::size_t(id) >= spheres.size()) return "sphere index " + std::to_string(id) + " out of range";
  const float t = got.t[i];
  if (!(t >= r.tnear && t <= r.tfar)) {
    // The stream scales t by |d| and back; allow the rounding of that round trip.
    const double tol = 4e-7 * std::fabs(double(t));
    if (!(t >= r.tnear - tol && t <= r.tfar + tol)) why << "t = " << t << " outside [tnear, tfar]; ";
  }
  const double err = reference::ref_surface_error(r, spheres[std::size_t(id)], t);
  if (!(err <= kSurfaceTolerance)) why << "hit point off sphere " << id << " by " << err << " (relative); ";
  if (ref_hit && ref.t < double(t)) {
    // A nearer sphere exists: wrong unless the two t agree within rounding.
    const double gap = (double(t) - ref.t) / std::fmax(1e-30, std::fabs(double(t)));
    if (gap > kSurfaceTolerance) why << "nearer hit on sphere " << ref_index << " at t = " << ref.t << "; ";
  }
  const double n2 = double(got.nx[i]) * got.nx[i] + double(got.ny[i]) * got.ny[i] + double(got.nz[i]) * got.nz[i];
  if (!(std::fabs(n2 - 1.0) < 1e-4))
    why << "normal (" << got.nx[i] << ", " << got.ny[i] << ", " << got.nz[i] << ") is not a unit vector; ";
  if (!occluded) why << "nearest hit found but occluded is 0; ";
  return why.str();
}

}  // namespace

std::string judge(const Traced& got, std::size_t i, const RefRay& r,
                  const std::vector<RefSphere>& spheres, bool miss_allowed) {
  const std::string why = judge_one(got, i, r, spheres, miss_allowed);
  if (why.empty()) return why;
  const reference::RefNearest ref = reference::ref_nearest(r, spheres.data(), spheres.size());
  std::ostringstream s;
  s.precision(9);
  s << why << "[ray o=(" << r.org[0] << ", " << r.org[1] << ", " << r.org[2] << ") d=(" << r.dir[0] << ", "
    << r.dir[1] << ", " << r.dir[2] << ") t in [" << r.tnear << ", " << r.tfar << "]: got sphere " << got.sphere[i]
    << " t " << got.t[i] << ", reference sphere " << ref.sphere << " t " << ref.t << "]";
  return s.str();
}

}  // namespace raypack::testing
