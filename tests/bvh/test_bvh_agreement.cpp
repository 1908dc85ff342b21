// The BVH against brute force on random scenes: every method, every ISA,
// camera-like, scattered and parallel rays, and whole rendered images. A
// double-precision reference checks that the agreed hits are real hits.
#include <cmath>

#include "bvh_rays.hpp"

namespace raypack::testing {
namespace {

const Method kMethods[] = {Method::Stable, Method::Naive, Method::Geometric, Method::Precise};

class BvhAgreement : public ::testing::TestWithParam<Isa> {};

void check_scene(const tools::SceneDesc& desc, Isa isa, uint64_t seed) {
  const Scene scene = scene_of(desc);
  const StreamRays camera = camera_like_rays(48, -2.f, 2.f, 7.f, seed);
  const StreamRays scattered = scattered_rays(600, -2.5f, 2.5f, seed + 1);
  const float light[3] = {-0.577f, -0.577f, -0.578f};
  const StreamRays parallel = parallel_rays(600, -2.5f, 2.5f, light, seed + 2);
  for (Method m : kMethods) {
    const std::size_t hits = expect_bvh_matches_brute(scene, isa, m, camera, desc.name + " camera rays") +
                             expect_bvh_matches_brute(scene, isa, m, scattered, desc.name + " scattered rays") +
                             expect_bvh_matches_brute(scene, isa, m, parallel, desc.name + " parallel rays");
    if (desc.spheres.size() >= 100) {
      EXPECT_GT(hits, 100u) << desc.name << ": the rays should hit something";
    }
  }
}

TEST_P(BvhAgreement, RandomScenes) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  for (std::size_t n : {1, 2, 9, 40, 300, 2500}) check_scene(tools::random_scene(n, 7 + n), GetParam(), 100 + n);
}

TEST_P(BvhAgreement, PointsScenes) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  for (std::size_t n : {17, 1000, 4000}) check_scene(tools::points_scene(n, 3 + n), GetParam(), 200 + n);
}

TEST_P(BvhAgreement, AutoMatchesBothAboveAndBelowTheCrossover) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  for (std::size_t n : {3, 3000}) {
    const Scene scene = scene_of(tools::random_scene(n, 11));
    const StreamRays rays = camera_like_rays(16, -2.f, 2.f, 7.f, 5);
    StreamHits a(rays.size()), b(rays.size());
    ASSERT_TRUE(intersect(scene, GetParam(), Method::Stable, rays.size(), rays.view(), a.view()).ok());
    ASSERT_TRUE(intersect(scene, GetParam(), Method::Stable, Accel::Brute, rays.size(), rays.view(), b.view()).ok());
    for (std::size_t i = 0; i < rays.size(); ++i) {
      EXPECT_EQ(a.sphere[i], b.sphere[i]) << "ray " << i;
      EXPECT_EQ(float_bits(a.t[i]), float_bits(b.t[i])) << "ray " << i;
    }
  }
}

TEST_P(BvhAgreement, RenderedImagesAreIdentical) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  for (const tools::SceneDesc& desc : {tools::random_scene(500, 3), tools::points_scene(2000, 4), tools::default_scene()}) {
    const Scene scene = scene_of(desc);
    Camera cam = desc.camera;
    cam.width = 96, cam.height = 72;
    for (Method m : kMethods) {
      RenderOptions o;
      o.isa = GetParam();
      o.method = m;
      o.threads = 1;
      o.accel = Accel::Brute;
      const std::vector<float> brute = render_image(scene, cam, o);
      o.accel = Accel::Bvh;
      const std::vector<float> bvh = render_image(scene, cam, o);
      ASSERT_EQ(brute.size(), bvh.size());
      std::size_t differ = 0;
      for (std::size_t i = 0; i < brute.size(); ++i) differ += float_bits(brute[i]) != float_bits(bvh[i]);
      EXPECT_EQ(differ, 0u) << desc.name << " " << method_name(m) << ": image values differing";
    }
  }
}

// Independent of the kernel: on rays the double reference finds clear of
// tangents and ties, the sphere the BVH reports is the reference's nearest.
TEST_P(BvhAgreement, HitsAreTheReferenceNearest) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  const tools::SceneDesc desc = tools::random_scene(2000, 21);
  const Scene scene = scene_of(desc);
  const reference::RefScene ref = ref_scene_of(desc);
  const StreamRays rays = camera_like_rays(64, -2.f, 2.f, 7.f, 9);
  StreamHits hits(rays.size());
  ASSERT_TRUE(intersect(scene, GetParam(), Method::Stable, Accel::Bvh, rays.size(), rays.view(), hits.view()).ok());
  std::size_t checked = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const reference::RefRay r = rays.ref(i);
    if (reference::ref_doubt(ref.spheres, r, 1e-4).any()) continue;
    const reference::RefHit h = reference::ref_nearest(ref.spheres, r);
    ++checked;
    EXPECT_EQ(hits.sphere[i], h.sphere) << "ray " << i;
    if (h.sphere >= 0) {
      const double len = std::sqrt(double(rays.dx[i]) * rays.dx[i] + double(rays.dy[i]) * rays.dy[i] +
                                   double(rays.dz[i]) * rays.dz[i]);
      EXPECT_NEAR(hits.t[i], h.t, 1e-4 * (h.t + len)) << "ray " << i;
    }
  }
  EXPECT_GT(checked, rays.size() / 2);
}

TEST(BvhApi, UnknownAccelIsRejected) {
  const Scene scene = scene_of(tools::random_scene(10, 1));
  const StreamRays rays = scattered_rays(4, -1.f, 1.f, 1);
  StreamHits hits(rays.size());
  const Status s = intersect(scene, Isa::Auto, Method::Stable, Accel(7), rays.size(), rays.view(), hits.view());
  EXPECT_EQ(s.code, StatusCode::InvalidArgument);
  EXPECT_NE(s.message.find("accel"), std::string::npos) << s.message;
  RenderOptions o;
  o.accel = Accel(-1);
  std::vector<float> rgb(16 * 3);
  Camera cam;
  cam.width = 4, cam.height = 4;
  EXPECT_EQ(render(scene, cam, o, rgb.data()).code, StatusCode::InvalidArgument);
}

TEST(BvhApi, AccelNamesRoundTrip) {
  for (Accel a : {Accel::Auto, Accel::Brute, Accel::Bvh}) {
    Accel parsed;
    ASSERT_TRUE(parse_accel(accel_name(a), &parsed));
    EXPECT_EQ(parsed, a);
  }
  Accel parsed;
  EXPECT_FALSE(parse_accel("kdtree", &parsed));
}

INSTANTIATE_TEST_SUITE_P(Isas, BvhAgreement, ::testing::ValuesIn(kAllIsas), IsaName());

}  // namespace
}  // namespace raypack::testing
