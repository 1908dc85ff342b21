// Thread-count invariance: every pixel is computed by the same code whatever
// thread takes its tile, so renders with 1, 2, 3 and 7 threads are identical
// bit for bit, on every ISA path and several scenes. And the worker pool the
// renders share (kernel/src/workers.hpp): callers on many threads at once,
// and a forked child, still get the whole image.
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <thread>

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

/// The default scene at 96x72, rendered with the pool's threads.
class WorkerPool : public ::testing::Test {
 protected:
  void SetUp() override {
    tools::SceneDesc desc;
    ASSERT_TRUE(tools::builtin_scene("default", 1, &desc));
    scene_ = scene_of(desc);
    camera_ = desc.camera;
    camera_.width = 96, camera_.height = 72;
    want_ = image(1, &want_shadow_);
  }
  /// The image on `threads` threads, with its shadow-ray count.
  std::vector<float> image(unsigned threads, uint64_t* shadow_rays) const {
    RenderOptions options;
    options.threads = threads;
    std::vector<float> rgb(std::size_t(camera_.width) * camera_.height * 3, -1.f);
    RenderStats stats;
    EXPECT_TRUE(render(scene_, camera_, options, rgb.data(), &stats).ok());
    *shadow_rays = stats.shadow_rays;
    return rgb;
  }
  /// Whether a render on `threads` threads gives the one-thread image and count.
  bool same_as_one_thread(unsigned threads) const {
    uint64_t shadow = 0;
    const std::vector<float> got = image(threads, &shadow);
    return shadow == want_shadow_ && std::memcmp(got.data(), want_.data(), got.size() * sizeof(float)) == 0;
  }

  Scene scene_;
  Camera camera_;
  std::vector<float> want_;
  uint64_t want_shadow_ = 0;
};

TEST_F(WorkerPool, ManyCallersAtOnceEachGetTheWholeImage) {
  // Four callers, each asking for 3 workers, 25 frames each: while one holds
  // the pool the others start threads of their own.
  std::vector<int> wrong(4, 0);
  std::vector<std::thread> callers;
  for (int c = 0; c < 4; ++c)
    callers.emplace_back([&, c] {
      for (int frame = 0; frame < 25; ++frame)
        if (!same_as_one_thread(3)) ++wrong[c];
    });
  for (std::thread& t : callers) t.join();
  for (int c = 0; c < 4; ++c) EXPECT_EQ(wrong[c], 0) << "caller " << c;
}

TEST_F(WorkerPool, ForkedChildRendersTheSameImage) {
  ASSERT_TRUE(same_as_one_thread(2));  // the pool exists now
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    alarm(60);  // a hang becomes SIGALRM, not a stuck test
    _exit(same_as_one_thread(2) ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "child ended by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the child's image differs";
}

}  // namespace
}  // namespace raypack::testing
