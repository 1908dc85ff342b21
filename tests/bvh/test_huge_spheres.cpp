// Scenes of mixed scales (a ground sphere under small ones, a planet, large
// spheres among small ones, radii over six orders of magnitude): the huge
// spheres are kept out of the BVH's tree and the shadow grids' cells
// (kernel/src/bvh/huge.hpp) and tested on their own, and every path must
// still render brute force's image bit for bit. The reference is scalar
// brute force over the same scene plus 1,100 spheres out of every ray's way,
// which makes it test every sphere for every ray (no tile lists, no shadow
// casters, no beams: the scalar path has none); the ISA-identity tests tie
// scalar to the SIMD paths.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bvh_rays.hpp"
#include "scene.hpp"
#include "scenes/zoo_scenes.hpp"

namespace raypack::testing {
namespace {

/// `desc` plus 1,100 unit spheres 5,000 behind the camera and 5,000 below
/// everything: no camera ray (they are behind it) and no shadow ray (the
/// lights shine downwards, the rays go up) meets them.
tools::SceneDesc with_unseen_spheres(tools::SceneDesc desc) {
  const Camera& c = desc.camera;
  double fwd[3] = {c.look_at[0] - c.pos[0], c.look_at[1] - c.pos[1], c.look_at[2] - c.pos[2]};
  const double len = std::sqrt(fwd[0] * fwd[0] + fwd[1] * fwd[1] + fwd[2] * fwd[2]);
  tools::SplitMix64 rng{99};
  for (int i = 0; i < 1100; ++i) {
    Sphere s;
    for (int k = 0; k < 3; ++k) s.center[k] = float(c.pos[k] - fwd[k] / len * 5000.0 + rng.uniform(-50.f, 50.f));
    s.center[1] = -5000.f + rng.uniform(-50.f, 50.f);
    s.radius = 1.f;
    desc.spheres.push_back(s);
  }
  return desc;
}

std::vector<tools::SceneDesc> zoo() {
  return {tools::rtiow_scene(600, 3, true), tools::planet_scene(400, 4), tools::overlap_scene(600, 5),
          tools::radii_scene(500, 6), tools::clusters_scene(500, 7), tools::line_scene(500, 8)};
}

TEST(HugeSpheres, AreFoundAndKeptOutOfTheTreeAndTheGridCells) {
  const tools::SceneDesc desc = tools::rtiow_scene(2500, 3, true);
  const Scene scene = scene_of(desc);
  const detail::SceneData& d = scene.data();
  ASSERT_EQ(d.huge.size(), 1u);
  EXPECT_EQ(d.huge[0], 0u);  // the ground, the scene's first sphere
  ASSERT_NE(d.bvh, nullptr);
  EXPECT_EQ(d.bvh->huge_count, 1u);
  EXPECT_EQ(d.bvh->tree_count, desc.spheres.size() - 1);
  EXPECT_LT(d.bvh->root_lo[1], 0.01f);
  EXPECT_GT(d.bvh->root_lo[1], -0.01f) << "the root box is the small spheres', not the ground's";
  // The grid's cells are sized by the small spheres: short lists, the ground in the big list.
  ASSERT_EQ(d.shadow_grids.size(), 1u);
  const detail::ShadowGrid& g = d.shadow_grids[0];
  ASSERT_GT(g.nu, 0u);
  EXPECT_GE(std::size_t(g.nu) * g.nv, desc.spheres.size());
  uint32_t longest = 0;
  for (std::size_t c = 0; c + 1 < g.cell_start.size(); ++c) longest = std::max(longest, g.cell_start[c + 1] - g.cell_start[c]);
  EXPECT_LE(longest, 16u);
  ASSERT_EQ(g.big_count, 1u);
  EXPECT_EQ(d.bvh->spheres.id[std::size_t(g.big[0])], 0);
  // Without a ground there is nothing huge.
  EXPECT_TRUE(scene_of(tools::rtiow_scene(2500, 3, false)).data().huge.empty());
  EXPECT_TRUE(scene_of(tools::radii_scene(2000, 3)).data().huge.empty()) << "spread sizes are not outliers";
}

class HugeSpheresOnIsa : public ::testing::TestWithParam<Isa> {};

TEST_P(HugeSpheresOnIsa, EveryPathRendersUnculledBruteForcesImage) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  for (const tools::SceneDesc& desc : zoo()) {
    const Scene scene = scene_of(desc);
    const tools::SceneDesc more = with_unseen_spheres(desc);
    ASSERT_GT(more.spheres.size(), 1024u);  // kTileCullMax: no tile lists
    const Scene unculled = scene_of(more);
    Camera cam = desc.camera;
    cam.width = 128, cam.height = 72;
    for (Method m : kMethods) {
      RenderOptions o;
      o.method = m;
      o.threads = 1;
      o.isa = Isa::Scalar;
      o.accel = Accel::Brute;
      const std::vector<float> every = render_image(unculled, cam, o);
      o.isa = GetParam();
      for (Accel a : {Accel::Brute, Accel::Bvh, Accel::Auto}) {
        o.accel = a;
        const std::vector<float> image = render_image(scene, cam, o);
        ASSERT_EQ(image.size(), every.size());
        EXPECT_EQ(differing_floats(image, every), 0u)
            << desc.name << " " << method_name(m) << " " << accel_name(a) << ": image values differing";
      }
    }
  }
}

/// Rays along the light from points on and above the ground, near the small
/// spheres and far out, and camera rays: through the BVH and the grids they
/// must be brute force's.
TEST_P(HugeSpheresOnIsa, StreamRaysMatchBruteForce) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  const tools::SceneDesc desc = tools::rtiow_scene(900, 4, true);
  const Scene scene = scene_of(desc);
  const float to_light[3] = {0.3f / 1.1180340f, 1.f / 1.1180340f, 0.4f / 1.1180340f};
  StreamRays rays;
  tools::SplitMix64 rng{5};
  for (int i = 0; i < 2000; ++i) {
    // Near the spheres (within 20) or far over the ground (to 200).
    const float reach = i % 2 == 0 ? 20.f : 200.f;
    const float x = rng.uniform(-reach, reach), z = rng.uniform(-reach, reach);
    const float ground = float(std::sqrt(1e6 - double(x) * x - double(z) * z) - 1000.0);
    const float o[3] = {x, ground + rng.uniform(0.f, 0.5f), z};
    rays.add(o, to_light);
  }
  const StreamRays camera = camera_like_rays(48, -15.f, 15.f, 30.f, 6);
  for (Method m : kMethods) {
    const std::size_t hits = expect_bvh_matches_brute(scene, GetParam(), m, rays, desc.name + " rays to the light") +
                             expect_bvh_matches_brute(scene, GetParam(), m, camera, desc.name + " camera rays");
    EXPECT_GT(hits, 100u);
  }
}

INSTANTIATE_TEST_SUITE_P(Isas, HugeSpheresOnIsa, ::testing::ValuesIn(kAllIsas), IsaName());

}  // namespace
}  // namespace raypack::testing
