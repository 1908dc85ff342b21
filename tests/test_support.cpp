// Test helpers: owned ray and hit streams with overrun guards, scene building,
// ulp distances against double references.
#include "test_support.hpp"

#include <cmath>

namespace raypack::testing {

double ulps_from(float got, double expected) {
  if (std::isinf(expected) || std::isinf(got)) return double(got) == expected ? 0.0 : HUGE_VAL;
  const float e = float(expected);
  // ulp of a float near |expected|: the gap to the next float away from zero.
  const double ulp = double(std::nextafter(std::fabs(e), HUGE_VALF)) - double(std::fabs(e));
  return std::fabs(double(got) - expected) / ulp;
}

void StreamRays::add(const float org[3], const float dir[3], float t0, float t1) {
  ox.push_back(org[0]), oy.push_back(org[1]), oz.push_back(org[2]);
  dx.push_back(dir[0]), dy.push_back(dir[1]), dz.push_back(dir[2]);
  tnear.push_back(t0), tfar.push_back(t1);
}

RayStream StreamRays::view() const {
  return {ox.data(), oy.data(), oz.data(), dx.data(), dy.data(), dz.data(), tnear.data(), tfar.data()};
}

reference::RefRay StreamRays::ref(std::size_t i) const {
  return {{ox[i], oy[i], oz[i]}, {dx[i], dy[i], dz[i]}, double(tnear[i]), double(tfar[i])};
}

StreamHits::StreamHits(std::size_t n)
    : count(n),
      t(n + kGuard, kSentinel),
      nx(n + kGuard, kSentinel),
      ny(n + kGuard, kSentinel),
      nz(n + kGuard, kSentinel),
      sphere(n + kGuard, -777) {}

HitStream StreamHits::view(bool normals) {
  HitStream h;
  h.t = t.data();
  h.sphere = sphere.data();
  if (normals) h.ng_x = nx.data(), h.ng_y = ny.data(), h.ng_z = nz.data();
  return h;
}

bool StreamHits::guards_intact() const {
  for (std::size_t i = count; i < count + kGuard; ++i)
    if (t[i] != kSentinel || nx[i] != kSentinel || ny[i] != kSentinel || nz[i] != kSentinel ||
        sphere[i] != -777)
      return false;
  return true;
}

StreamHits intersect_all(const Scene& scene, Isa isa, Method method, const StreamRays& rays) {
  StreamHits hits(rays.size());
  const Status s = intersect(scene, isa, method, rays.size(), rays.view(), hits.view());
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_TRUE(hits.guards_intact()) << "intersect wrote past ray " << rays.size();
  return hits;
}

std::vector<uint8_t> occluded_all(const Scene& scene, Isa isa, Method method, const StreamRays& rays) {
  std::vector<uint8_t> out(rays.size() + StreamHits::kGuard, 0xAB);
  const Status s = occluded(scene, isa, method, rays.size(), rays.view(), out.data());
  EXPECT_TRUE(s.ok()) << s.message;
  for (std::size_t i = rays.size(); i < out.size(); ++i)
    EXPECT_EQ(out[i], 0xAB) << "occluded wrote past ray " << rays.size();
  out.resize(rays.size());
  return out;
}

void build(const std::vector<Sphere>& spheres, const std::vector<DistantLight>& lights,
           const float background[3], Scene* scene) {
  for (const Sphere& s : spheres) {
    const Status st = scene->add_sphere(s);
    ASSERT_TRUE(st.ok()) << st.message;
  }
  for (const DistantLight& l : lights) {
    const Status st = scene->add_distant_light(l);
    ASSERT_TRUE(st.ok()) << st.message;
  }
  Status st = scene->set_background(background[0], background[1], background[2]);
  ASSERT_TRUE(st.ok()) << st.message;
  st = scene->commit();
  ASSERT_TRUE(st.ok()) << st.message;
}

reference::RefScene ref_scene_of(const tools::SceneDesc& desc) {
  return reference::make_ref_scene(desc.spheres, desc.lights, desc.background);
}

Sphere sphere_at(float x, float y, float z, float radius) {
  Sphere s;
  s.center[0] = x, s.center[1] = y, s.center[2] = z;
  s.radius = radius;
  return s;
}

DistantLight light_along(float dx, float dy, float dz, float intensity) {
  DistantLight l;
  l.direction[0] = dx, l.direction[1] = dy, l.direction[2] = dz;
  l.intensity = intensity;
  return l;
}

Scene scene_of(const tools::SceneDesc& desc) {
  Scene scene;
  build(desc.spheres, desc.lights, desc.background, &scene);
  return scene;
}

}  // namespace raypack::testing
