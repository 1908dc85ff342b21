// Thread-count invariance: every pixel is computed by the same code whatever
// thread takes its tile, so renders with 1, 2, 3 and 7 threads are identical
// bit for bit, on every ISA path and several scenes.
#include <cstring>

#include "test_support.hpp"

namespace raypack::testing {
namespace {

struct SceneCase {
  const char* name;
  uint32_t width, height;
};

class ThreadsTest : public ::testing::TestWithParam<std::tuple<Isa, SceneCase>> {
 protected:
  void SetUp() override { RAYPACK_SKIP_IF_UNSUPPORTED(std::get<0>(GetParam())); }
};

TEST_P(ThreadsTest, ImageDoesNotDependOnThreadCount) {
  const auto& [isa, c] = GetParam();
  tools::SceneDesc desc;
  ASSERT_TRUE(tools::builtin_scene(c.name, 1, &desc)) << c.name;
  const Scene scene = scene_of(desc);
  Camera camera = desc.camera;
  camera.width = c.width, camera.height = c.height;
  RenderOptions options;
  options.isa = isa;
  options.threads = 1;
  const std::vector<float> want = render_image(scene, camera, options);
  for (unsigned threads : {2u, 3u, 7u}) {
    options.threads = threads;
    const std::vector<float> got = render_image(scene, camera, options);
    ASSERT_EQ(got.size(), want.size());
    EXPECT_EQ(std::memcmp(got.data(), want.data(), got.size() * sizeof(float)), 0) << threads << " threads";
  }
}

// Sizes that are not multiples of the 16-pixel tile leave partial tiles.
const SceneCase kScenes[] = {{"default", 120, 90}, {"random-4096", 40, 30}, {"points-512", 72, 54}};

std::string case_name(const ::testing::TestParamInfo<std::tuple<Isa, SceneCase>>& info) {
  std::string name = std::string(isa_name(std::get<0>(info.param))) + "_" + std::get<1>(info.param).name;
  for (char& ch : name)
    if (ch == '-') ch = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Isas, ThreadsTest, ::testing::Combine(::testing::ValuesIn(kAllIsas), ::testing::ValuesIn(kScenes)),
                         case_name);

}  // namespace
}  // namespace raypack::testing
