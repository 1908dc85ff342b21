// The profile's cut renders (raypack/profile.hpp): the uncut render is
// render() bit for bit; a render cut before the store writes nothing but
// one number a tile; the occlusion rays are cast exactly when their stage
// runs, as many as render() casts. On every ISA, through brute force (the
// two-pass casting tiles), the BVH and the facing-ratio path.
#include <cstring>

#include "raypack/profile.hpp"
#include "test_support.hpp"

namespace raypack::testing {
namespace {

struct ProfileCase {
  const char* name;
  const char* scene;
  Accel accel;
  Shading shading;
  uint32_t width, height;
};

const ProfileCase kCases[] = {
    {"default_brute", "default", Accel::Brute, Shading::Lambert, 120, 90},
    {"random4096_bvh", "random-4096", Accel::Bvh, Shading::Lambert, 64, 48},
    {"points512_facing", "points-512", Accel::Auto, Shading::Facing, 72, 54},
};

class ProfileTest : public ::testing::TestWithParam<std::tuple<Isa, ProfileCase>> {
 protected:
  void SetUp() override {
    RAYPACK_SKIP_IF_UNSUPPORTED(std::get<0>(GetParam()));
    const ProfileCase& c = std::get<1>(GetParam());
    tools::SceneDesc desc;
    ASSERT_TRUE(tools::builtin_scene(c.scene, 1, &desc)) << c.scene;
    scene_ = scene_of(desc);
    camera_ = desc.camera;
    camera_.width = c.width, camera_.height = c.height;
    options_.isa = std::get<0>(GetParam());
    options_.accel = c.accel;
    options_.shading = c.shading;
    options_.threads = 2;
  }
  std::vector<float> blank() const { return std::vector<float>(std::size_t(camera_.width) * camera_.height * 3, -1.f); }

  Scene scene_;
  Camera camera_;
  RenderOptions options_;
};

TEST_P(ProfileTest, UncutRenderIsRender) {
  std::vector<float> want = blank(), got = blank();
  RenderStats want_stats, got_stats;
  ASSERT_TRUE(render(scene_, camera_, options_, want.data(), &want_stats).ok());
  ASSERT_TRUE(render_through(scene_, camera_, options_, RenderStage::Store, got.data(), &got_stats).ok());
  EXPECT_EQ(differing_floats(want, got), 0u);
  EXPECT_EQ(want_stats.shadow_rays, got_stats.shadow_rays);
}

TEST_P(ProfileTest, CutsBeforeTheStoreWriteOneNumberATile) {
  for (int k = 0; k < int(RenderStage::Store); ++k) {
    std::vector<float> rgb = blank();
    ASSERT_TRUE(render_through(scene_, camera_, options_, RenderStage(k), rgb.data()).ok());
    std::size_t written = 0;
    for (uint32_t y = 0; y < camera_.height; ++y)
      for (uint32_t x = 0; x < camera_.width; ++x)
        for (int ch = 0; ch < 3; ++ch) {
          const bool tile_first = x % 16 == 0 && y % 16 == 0 && ch == 0;
          const float v = rgb[(std::size_t(y) * camera_.width + x) * 3 + ch];
          if (!tile_first) written += float_bits(v) != float_bits(-1.f);
        }
    EXPECT_EQ(written, 0u) << "cut after " << stage_name(RenderStage(k));
  }
}

TEST_P(ProfileTest, OcclusionRaysAreCastOnlyFromTheirStage) {
  RenderStats full;
  std::vector<float> rgb = blank();
  ASSERT_TRUE(render(scene_, camera_, options_, rgb.data(), &full).ok());
  if (options_.shading == Shading::Lambert) {
    ASSERT_GT(full.shadow_rays, 0u);
  } else {
    ASSERT_EQ(full.shadow_rays, 0u);
  }
  for (int k = 0; k < kRenderStageCount; ++k) {
    RenderStats stats;
    ASSERT_TRUE(render_through(scene_, camera_, options_, RenderStage(k), rgb.data(), &stats).ok());
    EXPECT_EQ(stats.primary_rays, full.primary_rays);
    const uint64_t want = k >= int(RenderStage::OcclusionRays) ? full.shadow_rays : 0u;
    EXPECT_EQ(stats.shadow_rays, want) << "cut after " << stage_name(RenderStage(k));
  }
}

TEST(Profile, UnknownStageIsRefused) {
  tools::SceneDesc desc;
  ASSERT_TRUE(tools::builtin_scene("random-1", 1, &desc));
  const Scene scene = scene_of(desc);
  std::vector<float> rgb(std::size_t(desc.camera.width) * desc.camera.height * 3);
  const Status s = render_through(scene, desc.camera, RenderOptions{}, RenderStage(kRenderStageCount), rgb.data());
  EXPECT_EQ(s.code, StatusCode::InvalidArgument);
  EXPECT_THAT(s.message, ::testing::HasSubstr("stage 8"));
}

std::string case_name(const ::testing::TestParamInfo<std::tuple<Isa, ProfileCase>>& info) {
  return std::string(isa_name(std::get<0>(info.param))) + "_" + std::get<1>(info.param).name;
}

INSTANTIATE_TEST_SUITE_P(Isas, ProfileTest, ::testing::Combine(::testing::ValuesIn(kAllIsas), ::testing::ValuesIn(kCases)),
                         case_name);

}  // namespace
}  // namespace raypack::testing
