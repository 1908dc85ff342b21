// Scenes that break naive BVH builders or traversals: coincident spheres
// (ties go to the lowest index), spheres on a line, one or no sphere, and
// radii from 1e-5 to 1e4 in one scene; axis-parallel rays.
#include "bvh_rays.hpp"

namespace raypack::testing {
namespace {

class BvhDegenerate : public ::testing::TestWithParam<Isa> {};

Scene scene_with(const std::vector<Sphere>& spheres) {
  Scene scene;
  const float background[3] = {0.f, 0.f, 0.f};
  build(spheres, {light_along(0.f, -1.f, 0.f)}, background, &scene);
  return scene;
}

void check_all_methods(const Scene& scene, Isa isa, const StreamRays& rays, const std::string& what) {
  for (Method m : kMethods) expect_bvh_matches_brute(scene, isa, m, rays, what);
}

TEST_P(BvhDegenerate, CoincidentSpheresHitTheLowestIndex) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  const Scene scene = scene_with(std::vector<Sphere>(200, sphere_at(0.5f, -0.25f, 1.f, 0.75f)));
  const StreamRays rays = camera_like_rays(20, -0.5f, 1.5f, 5.f, 3);
  check_all_methods(scene, GetParam(), rays, "200 coincident spheres");
  StreamHits hits(rays.size());
  ASSERT_TRUE(intersect(scene, GetParam(), Method::Stable, Accel::Bvh, rays.size(), rays.view(), hits.view()).ok());
  std::size_t hit = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (hits.sphere[i] < 0) continue;
    ++hit;
    EXPECT_EQ(hits.sphere[i], 0) << "ray " << i << ": equal t must go to the lowest index";
  }
  EXPECT_GT(hit, 0u);
}

TEST_P(BvhDegenerate, SameCentreGrowingRadii) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  std::vector<Sphere> spheres;
  for (int i = 0; i < 64; ++i) spheres.push_back(sphere_at(0.f, 0.f, 0.f, 0.05f * float(i + 1)));
  check_all_methods(scene_with(spheres), GetParam(), scattered_rays(500, -4.f, 4.f, 8), "concentric spheres");
}

TEST_P(BvhDegenerate, SpheresOnALineWithAxisParallelRays) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  std::vector<Sphere> spheres;
  for (int i = 0; i < 500; ++i) spheres.push_back(sphere_at(0.5f * float(i), 0.f, 0.f, 0.3f));
  const Scene scene = scene_with(spheres);
  StreamRays rays;
  for (int i = 0; i < 200; ++i) {
    const float y = 0.0037f * float(i - 100);
    const float along[3] = {-3.f, y, 0.f}, dir_x[3] = {1.f, 0.f, 0.f};
    rays.add(along, dir_x);
    const float back[3] = {300.f, 0.f, y}, dir_nx[3] = {-1.f, 0.f, 0.f};
    rays.add(back, dir_nx, 0.f, 40.f);
    const float above[3] = {1.25f * float(i), 5.f, y}, dir_ny[3] = {0.f, -1.f, 0.f};
    rays.add(above, dir_ny);
  }
  check_all_methods(scene, GetParam(), rays, "spheres on a line");
  check_all_methods(scene, GetParam(), scattered_rays(400, -5.f, 250.f, 4), "spheres on a line, scattered rays");
}

TEST_P(BvhDegenerate, OneSphereAndNoSphere) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  const StreamRays rays = scattered_rays(300, -2.f, 2.f, 6);
  check_all_methods(scene_with({sphere_at(0.1f, 0.2f, -0.3f, 0.9f)}), GetParam(), rays, "one sphere");
  const Scene empty = scene_with({});
  check_all_methods(empty, GetParam(), rays, "no sphere");
  StreamHits hits(rays.size());
  ASSERT_TRUE(intersect(empty, GetParam(), Method::Stable, Accel::Bvh, rays.size(), rays.view(), hits.view()).ok());
  for (std::size_t i = 0; i < rays.size(); ++i) EXPECT_EQ(hits.sphere[i], -1) << "ray " << i;
}

TEST_P(BvhDegenerate, HugeAndTinyRadii) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  tools::SplitMix64 rng{77};
  std::vector<Sphere> spheres = {sphere_at(0.f, -1e4f, 0.f, 1e4f), sphere_at(3e4f, 0.f, 0.f, 5e3f)};
  for (int i = 0; i < 400; ++i) {
    const float r = i % 3 == 0 ? 1e-5f : i % 3 == 1 ? 1e-3f : 0.2f;
    spheres.push_back(sphere_at(rng.uniform(-2.f, 2.f), rng.uniform(0.f, 2.f), rng.uniform(-2.f, 2.f), r));
  }
  const Scene scene = scene_with(spheres);
  check_all_methods(scene, GetParam(), camera_like_rays(40, -2.f, 2.f, 6.f, 12), "huge and tiny radii, camera rays");
  check_all_methods(scene, GetParam(), scattered_rays(600, -3.f, 3.f, 13), "huge and tiny radii, scattered rays");
  const float down[3] = {0.3f, -1.f, 0.2f};
  check_all_methods(scene, GetParam(), parallel_rays(600, -2.f, 2.f, down, 14), "huge and tiny radii, parallel rays");
}

TEST_P(BvhDegenerate, FarFromTheOrigin) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  tools::SplitMix64 rng{5};
  std::vector<Sphere> spheres;
  for (int i = 0; i < 300; ++i)
    spheres.push_back(sphere_at(1e5f + rng.uniform(-2.f, 2.f), rng.uniform(-2.f, 2.f), rng.uniform(-2.f, 2.f),
                                rng.uniform(0.05f, 0.3f)));
  const Scene scene = scene_with(spheres);
  StreamRays rays;
  for (int i = 0; i < 400; ++i) {
    const float org[3] = {0.f, rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f)};
    const float dir[3] = {1e5f, rng.uniform(-2.f, 2.f), rng.uniform(-2.f, 2.f)};
    rays.add(org, dir);
  }
  check_all_methods(scene, GetParam(), rays, "spheres 1e5 away");
}

INSTANTIATE_TEST_SUITE_P(Isas, BvhDegenerate, ::testing::ValuesIn(kAllIsas), IsaName());

}  // namespace
}  // namespace raypack::testing
