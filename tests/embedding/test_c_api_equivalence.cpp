// The C API is a thin layer: for every ISA and method its hits, occlusion and
// images are bit for bit those of the C++ API on the same scene and rays.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "c_api_fixtures.hpp"

namespace raypack::testing {
namespace {

class EquivalenceTest : public ::testing::TestWithParam<IsaMethod> {
 protected:
  void SetUp() override {
    if (!rp_isa_supported(GetParam().isa)) GTEST_SKIP() << isa_label(GetParam().isa) << " not supported here";
    spheres_ = random_spheres(30, 21);
    c_scene_ = make_c_scene(spheres_);
    cpp_scene_ = make_cpp_scene(spheres_);
  }
  void TearDown() override { rp_scene_release(c_scene_); }

  raypack::Isa cpp_isa() const { return raypack::Isa(int(GetParam().isa)); }
  raypack::Method cpp_method() const { return raypack::Method(int(GetParam().method)); }

  Spheres spheres_;
  RPscene c_scene_ = nullptr;
  raypack::Scene cpp_scene_;
};

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

TEST_P(EquivalenceTest, IntersectAndOccludedEqualTheCppApi) {
  for (const Rays& rays : {camera_rays(40, 30), random_rays(1001, 22)}) {
    const std::size_t n = rays.size();
    Hits c_hits(n), cpp_hits(n);
    const RPrays view = rays.c_view();
    RPhits out = c_hits.c_view();
    ASSERT_EQ(rp_intersect(c_scene_, GetParam().isa, GetParam().method, n, &view, &out), RP_OK) << rp_last_error();
    const raypack::Status s =
        raypack::intersect(cpp_scene_, cpp_isa(), cpp_method(), n, rays.cpp_view(), cpp_hits.cpp_view());
    ASSERT_TRUE(s.ok()) << s.message;
    EXPECT_TRUE(same_bits(c_hits.t, cpp_hits.t));
    EXPECT_TRUE(same_bits(c_hits.sphere, cpp_hits.sphere));
    EXPECT_TRUE(same_bits(c_hits.ng_x, cpp_hits.ng_x) && same_bits(c_hits.ng_y, cpp_hits.ng_y) &&
                same_bits(c_hits.ng_z, cpp_hits.ng_z));

    std::vector<uint8_t> c_blocked(n, 5), cpp_blocked(n, 6);
    ASSERT_EQ(rp_occluded(c_scene_, GetParam().isa, GetParam().method, n, &view, c_blocked.data()), RP_OK);
    ASSERT_TRUE(raypack::occluded(cpp_scene_, cpp_isa(), cpp_method(), n, rays.cpp_view(), cpp_blocked.data()).ok());
    EXPECT_EQ(c_blocked, cpp_blocked);
  }
}

TEST_P(EquivalenceTest, RenderEqualsTheCppApi) {
  const RPcamera camera = {{1.f, 2.f, 24.f}, {0.f, 0.f, 0.f}, {0.f, 1.f, 0.f}, 45.f, 37, 21};
  raypack::Camera cpp_camera;
  std::memcpy(cpp_camera.pos, camera.pos, sizeof camera.pos);
  std::memcpy(cpp_camera.look_at, camera.look_at, sizeof camera.look_at);
  std::memcpy(cpp_camera.up, camera.up, sizeof camera.up);
  cpp_camera.vfov_deg = camera.vfov_deg;
  cpp_camera.width = camera.width;
  cpp_camera.height = camera.height;
  const std::size_t size = std::size_t(camera.width) * camera.height * 3;
  for (int shadows : {0, 1}) {
    std::vector<float> c_rgb(size, kMarkerFloat), cpp_rgb(size, kMarkerFloat);
    ASSERT_EQ(rp_render(c_scene_, &camera, GetParam().isa, GetParam().method, shadows, 2, c_rgb.data()), RP_OK)
        << rp_last_error();
    raypack::RenderOptions options;
    options.isa = cpp_isa();
    options.method = cpp_method();
    options.shadows = shadows != 0;
    options.threads = 1;
    ASSERT_TRUE(raypack::render(cpp_scene_, cpp_camera, options, cpp_rgb.data()).ok());
    EXPECT_TRUE(same_bits(c_rgb, cpp_rgb)) << "shadows " << shadows;
    // Every pixel written, and the scene is in view: not all background.
    std::size_t background = 0;
    for (std::size_t p = 0; p < size; p += 3) {
      ASSERT_NE(c_rgb[p], kMarkerFloat) << "pixel " << p / 3;
      background += c_rgb[p] == 0.2f && c_rgb[p + 1] == 0.3f && c_rgb[p + 2] == 0.4f;
    }
    EXPECT_LT(background, size / 3);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryIsaAndMethod, EquivalenceTest, ::testing::ValuesIn(isa_method_cases(true)),
                         IsaMethodName());

TEST(CApi, BestIsaAndSupportMatchTheCppApi) {
  EXPECT_EQ(int(rp_best_isa()), int(raypack::best_isa()));
  for (RPisa isa : {RP_ISA_AUTO, RP_ISA_SCALAR, RP_ISA_AVX2, RP_ISA_AVX512})
    EXPECT_EQ(rp_isa_supported(isa) != 0, raypack::isa_supported(raypack::Isa(int(isa)))) << isa_label(isa);
  EXPECT_EQ(rp_isa_supported(RP_ISA_SCALAR), 1);
  EXPECT_STREQ(rp_version(), raypack::version());
}

}  // namespace
}  // namespace raypack::testing
