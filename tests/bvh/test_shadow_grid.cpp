// Shadow grids (kernel/src/shadow/): rays along a scene light are answered
// from the spheres listed in their grid cell, and those answers must be brute
// force's, including rays that graze a silhouette by a millionth of a radius
// on either side (where a margin too small would drop a sphere). The scalar
// grid code is checked directly (and that it really serves the rays), every
// ISA through the public occluded() call.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "bvh_rays.hpp"
#include "scene.hpp"

#define RAYPACK_ISA shadow_grid_test
#include "intersect.hpp"
#include "shadow/occluded.hpp"

namespace raypack::testing {
namespace {

struct Ray {
  float org[3], dir[3];
};

tools::SceneDesc with_lights(tools::SceneDesc desc, const std::vector<std::vector<float>>& directions) {
  desc.lights.clear();
  for (const std::vector<float>& d : directions) {
    DistantLight l;
    for (int k = 0; k < 3; ++k) l.direction[k] = d[std::size_t(k)];
    desc.lights.push_back(l);
  }
  return desc;
}

/// Shadow-like rays along `to_light` (unit): from just above sphere surfaces,
/// grazing silhouettes at r·(1 + delta) for deltas down to ±1e-6, and from
/// random points among the spheres.
std::vector<Ray> shadow_like_rays(const tools::SceneDesc& desc, const float to_light[3], uint64_t seed) {
  tools::SplitMix64 rng{seed};
  const double L[3] = {to_light[0], to_light[1], to_light[2]};
  auto unit_across = [&](double w[3]) {  // random unit vector orthogonal to L
    for (;;) {
      double v[3] = {rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f)};
      const double along = v[0] * L[0] + v[1] * L[1] + v[2] * L[2];
      for (int k = 0; k < 3; ++k) v[k] -= along * L[k];
      const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (len < 1e-3) continue;
      for (int k = 0; k < 3; ++k) w[k] = v[k] / len;
      return;
    }
  };
  const double deltas[] = {-1e-3, -1e-5, -1e-6, 0.0, 1e-6, 1e-5, 1e-3};
  std::vector<Ray> rays;
  const std::size_t n = desc.spheres.size();
  for (int i = 0; i < 1500; ++i) {
    const Sphere& s = desc.spheres[std::size_t(rng.next() % n)];
    Ray r;
    for (int k = 0; k < 3; ++k) r.dir[k] = to_light[k];
    double w[3];
    unit_across(w);
    if (i % 3 == 0) {
      // Leaving the surface on the lit side: p = c + r·(0.6 w + 0.8 L)·(1 + 1e-6).
      for (int k = 0; k < 3; ++k) r.org[k] = float(s.center[k] + s.radius * (0.6 * w[k] + 0.8 * L[k]) * (1.0 + 1e-6));
    } else if (i % 3 == 1) {
      // Passing the silhouette at r·(1 + delta), starting 1.5 to 4 radii before the centre.
      const double delta = deltas[std::size_t(i / 3) % (sizeof deltas / sizeof deltas[0])];
      const double back = s.radius * (1.5 + 2.5 * rng.uniform());
      for (int k = 0; k < 3; ++k) r.org[k] = float(s.center[k] + s.radius * (1.0 + delta) * w[k] - back * L[k]);
    } else {
      // Near a sphere, anywhere.
      for (int k = 0; k < 3; ++k) r.org[k] = s.center[k] + rng.uniform(-4.f, 4.f) * s.radius;
    }
    rays.push_back(r);
  }
  return rays;
}

const std::vector<std::vector<float>> kLights = {{-1.f, -1.5f, -1.f}, {0.f, -1.f, 0.f}, {0.3f, -1.f, 1e-4f}};

std::vector<tools::SceneDesc> scenes() {
  return {with_lights(tools::random_scene(300, 5), kLights), with_lights(tools::random_scene(3000, 6), kLights),
          with_lights(tools::points_scene(2000, 7), kLights)};
}

template <class Method>
void expect_grid_matches_brute(const detail::SceneView& view, const std::vector<Ray>& rays, const std::string& what,
                               std::size_t* blocked, std::size_t* served) {
  namespace k = raypack::shadow_grid_test;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Ray& q = rays[i];
    const k::RayPacket<float> r = {{q.org[0], q.org[1], q.org[2]}, {q.dir[0], q.dir[1], q.dir[2]}, 0.f,
                                   std::numeric_limits<float>::infinity()};
    const detail::ShadowGrid* g = k::shadow_grid_for<Method>(view, r, true);
    const bool brute = k::brute_occluded<Method>(view, r);
    if (g == nullptr) continue;
    ++*served;
    EXPECT_EQ(k::grid_occluded<Method>(*g, view, r, true, -1), brute)
        << what << ", ray " << i << " from (" << q.org[0] << ", " << q.org[1] << ", " << q.org[2] << ")";
    *blocked += brute;
  }
}

TEST(ShadowGrid, ScalarGridAnswersAreBruteForcesAndItServesTheRays) {
  for (const tools::SceneDesc& desc : scenes()) {
    const Scene scene = scene_of(desc);
    const detail::SceneView view = detail::view_of(scene.data(), Accel::Bvh, Isa::Scalar, detail::Workload::Stream);
    ASSERT_EQ(view.shadow_grid_count, kLights.size()) << desc.name;
    for (std::size_t l = 0; l < kLights.size(); ++l) {
      const float to_light[3] = {view.light_x[l], view.light_y[l], view.light_z[l]};
      const std::vector<Ray> rays = shadow_like_rays(desc, to_light, 40 + l);
      const std::string what = desc.name + ", light " + std::to_string(l);
      std::size_t blocked = 0, served = 0;
      expect_grid_matches_brute<raypack::shadow_grid_test::StableMethod>(view, rays, what + ", stable", &blocked, &served);
      expect_grid_matches_brute<raypack::shadow_grid_test::PreciseMethod>(view, rays, what + ", precise", &blocked, &served);
      // Nearly every ray starts inside the scene's box, so the grid serves it;
      // both answers occur.
      EXPECT_GT(served, 2 * rays.size() * 9 / 10) << what;
      EXPECT_GT(blocked, served / 10) << what;
      EXPECT_LT(blocked, served * 9 / 10) << what;
      // Methods with a wider error margin than the grid's never use it.
      const raypack::shadow_grid_test::RayPacket<float> r = {
          {rays[0].org[0], rays[0].org[1], rays[0].org[2]}, {to_light[0], to_light[1], to_light[2]}, 0.f, 1.f};
      EXPECT_EQ(raypack::shadow_grid_test::shadow_grid_for<raypack::shadow_grid_test::NaiveMethod>(view, r, true), nullptr);
    }
  }
}

TEST(ShadowGrid, EverySphereIsListedWhereItsCentreProjects) {
  const tools::SceneDesc desc = with_lights(tools::random_scene(5000, 9), kLights);
  const Scene scene = scene_of(desc);
  const detail::SceneData& d = scene.data();
  ASSERT_NE(d.bvh, nullptr);
  const detail::BvhLeafSpheres& leaves = d.bvh->spheres;
  ASSERT_EQ(d.shadow_grids.size(), kLights.size());
  for (const detail::ShadowGrid& g : d.shadow_grids) {
    // Lists hold leaf positions; each leaf sphere is listed once in its centre's cell or in the big list.
    std::vector<bool> big(leaves.count, false);
    for (std::size_t j = 0; j < g.big_count; ++j) big[std::size_t(g.big[j])] = true;
    for (std::size_t j = 0; j < leaves.count; ++j) {
      if (big[j]) continue;
      const double x = leaves.cx[j], y = leaves.cy[j], z = leaves.cz[j];
      const double cu = std::floor((x * g.e1[0] + y * g.e1[1] + z * g.e1[2] - g.u0) * g.inv_cell);
      const double cv = std::floor((x * g.e2[0] + y * g.e2[1] + z * g.e2[2] - g.v0) * g.inv_cell);
      ASSERT_TRUE(cu >= 0 && cv >= 0 && cu < g.nu && cv < g.nv) << "sphere " << leaves.id[j] << " projects outside the grid";
      const std::size_t cell = std::size_t(cv) * g.nu + std::size_t(cu);
      int listed = 0;
      for (uint32_t k = g.cell_start[cell]; k < g.cell_start[cell + 1]; ++k) listed += g.ids[k] == int32_t(j);
      EXPECT_EQ(listed, 1) << "sphere " << leaves.id[j] << " in its own cell";
    }
  }
}

class ShadowGridOnIsa : public ::testing::TestWithParam<Isa> {};

TEST_P(ShadowGridOnIsa, OccludedAlongTheLightsMatchesBruteForce) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  for (const tools::SceneDesc& desc : scenes()) {
    const Scene scene = scene_of(desc);
    const detail::SceneView view = detail::view_of(scene.data(), Accel::Bvh, GetParam(), detail::Workload::Stream);
    for (std::size_t l = 0; l < kLights.size(); ++l) {
      const float to_light[3] = {view.light_x[l], view.light_y[l], view.light_z[l]};
      StreamRays rays;
      for (const Ray& r : shadow_like_rays(desc, to_light, 70 + l)) rays.add(r.org, r.dir);
      for (Method m : {Method::Stable, Method::Precise, Method::Naive, Method::Geometric})
        expect_bvh_matches_brute(scene, GetParam(), m, rays, desc.name + ", light " + std::to_string(l));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Isas, ShadowGridOnIsa, ::testing::ValuesIn(kAllIsas), IsaName());

}  // namespace
}  // namespace raypack::testing
