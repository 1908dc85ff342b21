// Scene and call validation through the public API: each mistake comes back
// as a status whose code and message name the argument, index and value.
#include <cmath>
#include <limits>

#include "test_support.hpp"

namespace raypack::testing {
namespace {

using ::testing::HasSubstr;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

void expect_invalid(const Status& s, const std::vector<std::string>& parts) {
  EXPECT_EQ(s.code, StatusCode::InvalidArgument) << s.message;
  for (const std::string& p : parts) EXPECT_THAT(s.message, HasSubstr(p));
}

TEST(SceneApi, NanCentreIsRejectedWithIndexAndField) {
  Scene scene;
  ASSERT_TRUE(scene.add_sphere(sphere_at(0, 0, 0, 1)).ok());
  ASSERT_TRUE(scene.add_sphere(sphere_at(1, 0, 0, 1)).ok());
  expect_invalid(scene.add_sphere(sphere_at(0, kNaN, 0, 1)), {"sphere 2", "cy", "nan"});
  EXPECT_EQ(scene.sphere_count(), 2u) << "a rejected sphere must not be added";
  expect_invalid(scene.add_sphere(sphere_at(kInf, 0, 0, 1)), {"sphere 2", "cx", "inf"});
}

TEST(SceneApi, ZeroAndNegativeRadiusAreRejected) {
  Scene scene;
  expect_invalid(scene.add_sphere(sphere_at(0, 0, 0, 0.f)), {"sphere 0", "radius is 0"});
  expect_invalid(scene.add_sphere(sphere_at(0, 0, 0, -2.5f)), {"sphere 0", "radius", "-2.5"});
  expect_invalid(scene.add_sphere(sphere_at(0, 0, 0, kNaN)), {"radius", "nan"});
  expect_invalid(scene.add_sphere(sphere_at(0, 0, 0, kInf)), {"radius", "inf"});
  EXPECT_EQ(scene.sphere_count(), 0u);
}

TEST(SceneApi, BatchIsCheckedBeforeAnythingIsAdded) {
  Scene scene;
  const float cx[3] = {0, 1, 2}, cy[3] = {0, 0, 0}, cz[3] = {0, 0, 0}, r[3] = {1, 1, -1};
  expect_invalid(scene.add_spheres(3, cx, cy, cz, r), {"sphere 2", "radius", "-1"});
  EXPECT_EQ(scene.sphere_count(), 0u);
  expect_invalid(scene.add_spheres(3, cx, nullptr, cz, r), {"cy", "null"});
}

TEST(SceneApi, NegativeAlbedoIsRejected) {
  Scene scene;
  Sphere s = sphere_at(0, 0, 0, 1);
  s.albedo[1] = -0.5f;
  expect_invalid(scene.add_sphere(s), {"albedo[1]", "-0.5"});
}

TEST(SceneApi, LightDirectionMustBeNonZeroAndFinite) {
  Scene scene;
  ASSERT_TRUE(scene.add_distant_light(light_along(0, -1, 0)).ok());
  expect_invalid(scene.add_distant_light(light_along(0, 0, 0)), {"light 1", "direction", "zero length"});
  expect_invalid(scene.add_distant_light(light_along(0, kNaN, 0)), {"light 1", "direction[1]", "nan"});
  DistantLight l = light_along(0, -1, 0);
  l.intensity = -1.f;
  expect_invalid(scene.add_distant_light(l), {"light 1", "intensity", "-1"});
  l = light_along(0, -1, 0);
  l.color[2] = kInf;
  expect_invalid(scene.add_distant_light(l), {"light 1", "color[2]"});
  EXPECT_EQ(scene.light_count(), 1u);
}

TEST(SceneApi, BackgroundMustBeFinite) {
  Scene scene;
  expect_invalid(scene.set_background(0, kNaN, 0), {"background[1]"});
}

TEST(SceneApi, RenderBeforeCommitIsNotCommitted) {
  Scene scene;
  ASSERT_TRUE(scene.add_sphere(sphere_at(0, 0, -5, 1)).ok());
  Camera camera;
  camera.width = 4, camera.height = 4;
  std::vector<float> rgb(4 * 4 * 3);
  const Status s = render(scene, camera, RenderOptions{}, rgb.data());
  EXPECT_EQ(s.code, StatusCode::NotCommitted);
  EXPECT_THAT(s.message, HasSubstr("commit"));
}

TEST(SceneApi, StreamsBeforeCommitAreNotCommitted) {
  Scene scene;
  StreamRays rays;
  const float o[3] = {0, 0, 0}, d[3] = {0, 0, -1};
  rays.add(o, d);
  StreamHits hits(1);
  EXPECT_EQ(intersect(scene, Isa::Scalar, Method::Stable, 1, rays.view(), hits.view()).code, StatusCode::NotCommitted);
  uint8_t blocked = 0;
  EXPECT_EQ(occluded(scene, Isa::Scalar, Method::Stable, 1, rays.view(), &blocked).code, StatusCode::NotCommitted);
}

TEST(SceneApi, CommittedSceneIsReadOnly) {
  Scene scene;
  ASSERT_TRUE(scene.commit().ok());
  EXPECT_EQ(scene.add_sphere(sphere_at(0, 0, 0, 1)).code, StatusCode::NotCommitted);
  EXPECT_EQ(scene.add_distant_light(light_along(0, -1, 0)).code, StatusCode::NotCommitted);
  EXPECT_EQ(scene.commit().code, StatusCode::NotCommitted);
}

TEST(SceneApi, BadCameraIsRejected) {
  Scene scene;
  ASSERT_TRUE(scene.commit().ok());
  std::vector<float> rgb(16 * 3);
  Camera camera;
  camera.width = 4, camera.height = 4;
  Camera c = camera;
  c.vfov_deg = 0.f;
  expect_invalid(render(scene, c, RenderOptions{}, rgb.data()), {"vfov"});
  c = camera;
  c.look_at[0] = c.pos[0], c.look_at[1] = c.pos[1], c.look_at[2] = c.pos[2];
  expect_invalid(render(scene, c, RenderOptions{}, rgb.data()), {"look_at"});
  c = camera;
  c.up[0] = 0, c.up[1] = 0, c.up[2] = -3;  // parallel to the view direction
  expect_invalid(render(scene, c, RenderOptions{}, rgb.data()), {"up"});
  c = camera;
  c.width = 0;
  expect_invalid(render(scene, c, RenderOptions{}, rgb.data()), {"width"});
  c = camera;
  c.pos[2] = kNaN;
  expect_invalid(render(scene, c, RenderOptions{}, rgb.data()), {"pos[2]"});
  expect_invalid(render(scene, camera, RenderOptions{}, nullptr), {"rgb"});
}

TEST(SceneApi, BadStreamRaysAreRejected) {
  Scene scene;
  ASSERT_TRUE(scene.commit().ok());
  StreamRays rays;
  const float o[3] = {0, 0, 0}, d[3] = {0, 0, -1}, zero[3] = {0, 0, 0}, nan_dir[3] = {0, kNaN, 1};
  rays.add(o, d), rays.add(o, zero), rays.add(o, nan_dir);
  StreamHits hits(3);
  expect_invalid(intersect(scene, Isa::Scalar, Method::Stable, 2, rays.view(), hits.view()), {"direction 1", "length"});
  expect_invalid(intersect(scene, Isa::Scalar, Method::Stable, 3, rays.view(), hits.view()), {"direction 1"});
  RayStream no_org = rays.view();
  no_org.org_y = nullptr;
  expect_invalid(intersect(scene, Isa::Scalar, Method::Stable, 1, no_org, hits.view()), {"org_y", "null"});
  HitStream partial_normals = hits.view(false);
  partial_normals.ng_x = hits.nx.data();
  expect_invalid(intersect(scene, Isa::Scalar, Method::Stable, 1, rays.view(), partial_normals), {"ng_"});
  expect_invalid(occluded(scene, Isa::Scalar, Method::Stable, 1, rays.view(), nullptr), {"occluded"});
}

// Forcing a path the CPU lacks is an error, not a silent fallback. Skipped on
// a CPU that has the path (run the suite under qemu -cpu Nehalem or Haswell
// to exercise it).
class UnsupportedIsaTest : public ::testing::TestWithParam<Isa> {};

TEST_P(UnsupportedIsaTest, ForcedIsaTheCpuLacksIsRefused) {
  const Isa isa = GetParam();
  if (isa_supported(isa)) GTEST_SKIP() << isa_name(isa) << " is supported here; nothing to refuse";
  Scene scene;
  ASSERT_TRUE(scene.add_sphere(sphere_at(0, 0, -5, 1)).ok());
  ASSERT_TRUE(scene.commit().ok());
  Camera camera;
  camera.width = 8, camera.height = 8;
  std::vector<float> rgb(8 * 8 * 3, 7.f);
  RenderOptions options;
  options.isa = isa;
  const Status s = render(scene, camera, options, rgb.data());
  EXPECT_EQ(s.code, StatusCode::UnsupportedIsa);
  EXPECT_THAT(s.message, HasSubstr(isa_name(isa)));
  EXPECT_EQ(rgb[0], 7.f) << "nothing may be rendered";
  StreamRays rays;
  const float o[3] = {0, 0, 0}, d[3] = {0, 0, -1};
  rays.add(o, d);
  StreamHits hits(1);
  EXPECT_EQ(intersect(scene, isa, Method::Stable, 1, rays.view(), hits.view()).code, StatusCode::UnsupportedIsa);
  Isa chosen = Isa::Auto;
  EXPECT_EQ(resolve_isa(isa, &chosen).code, StatusCode::UnsupportedIsa);
}

INSTANTIATE_TEST_SUITE_P(Isas, UnsupportedIsaTest, ::testing::Values(Isa::Avx2, Isa::Avx512), IsaName());

}  // namespace
}  // namespace raypack::testing
