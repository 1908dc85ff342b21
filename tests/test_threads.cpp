// The worker pool the renders share (kernel/src/workers.hpp): callers on many
// threads at once, and a forked child, still get the whole image. That the
// image does not depend on the thread count is DeterminismTest's
// (tests/hardening/test_determinism.cpp).
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <thread>

#include "test_support.hpp"

namespace raypack::testing {
namespace {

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
