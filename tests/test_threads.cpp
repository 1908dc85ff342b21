// The worker pool the renders share (kernel/src/workers.hpp): callers on many
// threads at once, and a forked child, still get the whole image; a pool
// thread is the same worker call after call, and the home shares hand every
// item out once, its own share to each worker first. That the image does not
// depend on the thread count is DeterminismTest's
// (tests/hardening/test_determinism.cpp).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include "raypack/profile.hpp"
#include "scene.hpp"
#include "test_support.hpp"
#include "tile_balance.hpp"
#include "workers.hpp"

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

TEST(WorkerPoolSlots, APoolThreadIsTheSameWorkerEveryCall) {
  // Worker 0 (the caller) waits until the others have come, so every call
  // has all three; each of workers 1 and 2 must be one thread throughout.
  constexpr unsigned kThreads = 3;
  std::thread::id first[kThreads];
  for (int call = 0; call < 20; ++call) {
    std::atomic<unsigned> came{0};
    std::thread::id id[kThreads];
    detail::run_workers(kThreads, [&](unsigned w) {
      id[w] = std::this_thread::get_id();
      came.fetch_add(1);
      if (w == 0) {
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (came.load() < kThreads && std::chrono::steady_clock::now() < give_up) std::this_thread::yield();
      }
    });
    ASSERT_EQ(came.load(), kThreads) << "call " << call << ": the pool's threads did not come";
    for (unsigned w = 1; w < kThreads; ++w) {
      if (call == 0) first[w] = id[w];
      EXPECT_EQ(id[w], first[w]) << "call " << call << ": worker " << w << " ran on another thread";
    }
  }
}

/// The items each worker of `workers` takes when only those in `come` run,
/// one after another, in that order; a take hands out at most `most`.
std::vector<std::vector<uint64_t>> taken_in_turn(uint64_t count, unsigned workers, const std::vector<unsigned>& come,
                                                 uint64_t most = 1,
                                                 detail::ShareOrder order = detail::ShareOrder::Forward) {
  detail::Shares shares(count, workers, most, order);
  std::vector<std::vector<uint64_t>> taken(workers);
  for (unsigned w : come) shares.run(w, [&](uint64_t i) { taken[w].push_back(i); });
  return taken;
}

TEST(Shares, AWorkerTakesItsOwnShareFirstThenTheOthersFromTheirBack) {
  // 10 items, 2 workers: shares [0, 5) and [5, 10). Worker 1 alone takes its
  // own from the front, then worker 0's from the back.
  EXPECT_THAT(taken_in_turn(10, 2, {1})[1], ::testing::ElementsAre(5, 6, 7, 8, 9, 4, 3, 2, 1, 0));
  // 7 items, 3 workers: [0, 3), [3, 5), [5, 7), the larger shares first.
  const auto taken = taken_in_turn(7, 3, {0, 1, 2});
  EXPECT_THAT(taken[0], ::testing::ElementsAre(0, 1, 2, 4, 3, 6, 5));
  EXPECT_TRUE(taken[1].empty() && taken[2].empty());
}

TEST(Shares, PartnersWorkTowardsEachOtherThenHelpTheOthersFromTheirBack) {
  constexpr auto kTowards = detail::ShareOrder::Towards;
  // 10 items, 2 workers: shares [0, 5) and [5, 10). Worker 0 alone takes its
  // own from the front, then its partner's from the front; worker 1 alone
  // its own from the back, then its partner's from the back.
  EXPECT_THAT(taken_in_turn(10, 2, {0}, 1, kTowards)[0], ::testing::ElementsAre(0, 1, 2, 3, 4, 5, 6, 7, 8, 9));
  EXPECT_THAT(taken_in_turn(10, 2, {1}, 1, kTowards)[1], ::testing::ElementsAre(9, 8, 7, 6, 5, 4, 3, 2, 1, 0));
  // 7 items, 3 workers: [0, 3), [3, 5), [5, 7), the larger shares first.
  // Worker 0, its partner's share, then worker 2's (who has no partner) from the back.
  const auto taken = taken_in_turn(7, 3, {0, 1, 2}, 1, kTowards);
  EXPECT_THAT(taken[0], ::testing::ElementsAre(0, 1, 2, 3, 4, 6, 5));
  EXPECT_TRUE(taken[1].empty() && taken[2].empty());
  // Worker 2 alone: its own share from the front, then the others' from their back.
  EXPECT_THAT(taken_in_turn(7, 3, {2}, 1, kTowards)[2], ::testing::ElementsAre(5, 6, 2, 1, 0, 4, 3));
}

TEST(Shares, TakesShrinkAsAShareRunsOut) {
  // 20 items, 2 workers, at most 4 a take: worker 1's share [10, 20) from
  // the back, each take at most a quarter (2 x 2 workers) of what is left:
  // [18, 20), [16, 18), then single items; each take's items in order.
  EXPECT_THAT(taken_in_turn(20, 2, {1}, 4, detail::ShareOrder::Towards)[1],
              ::testing::ElementsAre(18, 19, 16, 17, 15, 14, 13, 12, 11, 10, 8, 9, 6, 7, 5, 4, 3, 2, 1, 0));
  // Where a quarter of what is left is more than `most`, a take is `most`:
  // 100 items, 2 workers, at most 4; worker 1's share [50, 100) from the back.
  const auto capped = taken_in_turn(100, 2, {1}, 4, detail::ShareOrder::Towards)[1];
  ASSERT_GE(capped.size(), 8u);
  EXPECT_THAT(std::vector<uint64_t>(capped.begin(), capped.begin() + 8),
              ::testing::ElementsAre(96, 97, 98, 99, 92, 93, 94, 95));
  // One worker, at most 10 a take (and at most half of what is left): every
  // item once, in order.
  const auto alone = taken_in_turn(100, 1, {0}, 10)[0];
  ASSERT_EQ(alone.size(), 100u);
  for (uint64_t i = 0; i < 100; ++i) EXPECT_EQ(alone[i], i);
}

TEST(Shares, PartnersMeetAtOnePointWhateverTheTiming) {
  // Two workers on threads, their items slowed at random: each one's items
  // are one contiguous stretch, worker 0's below worker 1's.
  for (int round = 0; round < 50; ++round) {
    detail::Shares shares(96, 2, 8, detail::ShareOrder::Towards);
    std::vector<std::atomic<int>> by(96);
    std::vector<std::thread> threads;
    for (unsigned w = 0; w < 2; ++w)
      threads.emplace_back([&, w] {
        std::minstd_rand spin(unsigned(round * 2 + w + 1));
        shares.run(w, [&](uint64_t i) {
          by[i].store(int(w) + 1);
          for (volatile unsigned k = spin() % 2000; k > 0; k = k - 1) {
          }
        });
      });
    for (std::thread& t : threads) t.join();
    uint64_t meet = 0;
    while (meet < 96 && by[meet].load() == 1) ++meet;
    for (uint64_t i = meet; i < 96; ++i)
      ASSERT_EQ(by[i].load(), 2) << "round " << round << ": item " << i << " after worker 0's stretch [0, " << meet
                                 << ")";
  }
}

TEST(Shares, SharesTakeTheSizesGivenWhereTheyAddUp) {
  // 10 items, shares of 3 and 7: worker 1 alone takes its own [3, 10) from
  // the front, then worker 0's from the back.
  const uint64_t sizes[2] = {3, 7};
  detail::Shares forward(10, 2, 1, detail::ShareOrder::Forward, sizes);
  std::vector<uint64_t> got;
  forward.run(1, [&](uint64_t i) { got.push_back(i); });
  EXPECT_THAT(got, ::testing::ElementsAre(3, 4, 5, 6, 7, 8, 9, 2, 1, 0));
  // Towards, 40 items in shares of 10 and 30, at most 8 a take: worker 1's
  // first take is a quarter of its 30, from the back, [33, 40), and the
  // next a quarter of the 23 left, [28, 33).
  const uint64_t towards_sizes[2] = {10, 30};
  detail::Shares towards(40, 2, 8, detail::ShareOrder::Towards, towards_sizes);
  got.clear();
  towards.run(1, [&](uint64_t i) { got.push_back(i); });
  ASSERT_GE(got.size(), 8u);
  EXPECT_THAT(std::vector<uint64_t>(got.begin(), got.begin() + 8), ::testing::ElementsAre(33, 34, 35, 36, 37, 38, 39, 28));
  // Sizes that do not add up to the count give even shares: [0, 5), [5, 10).
  const uint64_t wrong[2] = {3, 8};
  detail::Shares even(10, 2, 1, detail::ShareOrder::Forward, wrong);
  got.clear();
  even.run(1, [&](uint64_t i) { got.push_back(i); });
  EXPECT_THAT(got, ::testing::ElementsAre(5, 6, 7, 8, 9, 4, 3, 2, 1, 0));
}

TEST(TileBalance, GivesTheLastFrameOfTheSameShapeOnly) {
  detail::TileBalance balance;
  EXPECT_TRUE(balance.shares_for(100, 2, 7).empty()) << "no frame yet";
  balance.remember(100, 7, {30, 70});
  EXPECT_THAT(balance.shares_for(100, 2, 7), ::testing::ElementsAre(30, 70));
  EXPECT_TRUE(balance.shares_for(101, 2, 7).empty()) << "another tile count";
  EXPECT_TRUE(balance.shares_for(100, 3, 7).empty()) << "other workers";
  EXPECT_TRUE(balance.shares_for(100, 2, 8).empty()) << "other options";
  // Other shapes in between (the profile's cuts, one after another) do not
  // push out the first.
  for (uint64_t key = 8; key < 16; ++key) balance.remember(100, key, {50, 50});
  EXPECT_THAT(balance.shares_for(100, 2, 7), ::testing::ElementsAre(30, 70));
  balance.remember(100, 7, {0, 100});  // worker 0 never came
  EXPECT_TRUE(balance.shares_for(100, 2, 7).empty()) << "a worker with no tiles";
}

TEST(TileBalance, KeysOfDifferentOptionsDiffer) {
  std::vector<uint64_t> keys;
  for (Isa isa : {Isa::Scalar, Isa::Avx2, Isa::Avx512})
    for (Accel accel : {Accel::Brute, Accel::Bvh})
      for (Method m : {Method::Naive, Method::Geometric, Method::Stable, Method::Precise})
        for (Shading sh : {Shading::Lambert, Shading::Facing})
          for (bool shadows : {false, true})
            for (int cut = 0; cut < kRenderStageCount; ++cut)
              for (uint32_t tiles_x : {1u, 64u, 65u, 1u << 24})
                keys.push_back(detail::tile_balance_key(isa, accel, m, sh, shadows, cut, tiles_x));
  std::sort(keys.begin(), keys.end());
  EXPECT_EQ(std::adjacent_find(keys.begin(), keys.end()), keys.end()) << "two option sets share a key";
}

TEST(Shares, SizesLargerThanTheCountGiveEvenShares) {
  // {11, 0} and {max, 1} do not add up to 10 without going past it.
  for (const std::array<uint64_t, 2>& sizes : {std::array<uint64_t, 2>{11, 0}, std::array<uint64_t, 2>{~uint64_t(0), 11}}) {
    detail::Shares shares(10, 2, 1, detail::ShareOrder::Forward, sizes.data());
    std::vector<uint64_t> got;
    shares.run(1, [&](uint64_t i) { got.push_back(i); });
    EXPECT_THAT(got, ::testing::ElementsAre(5, 6, 7, 8, 9, 4, 3, 2, 1, 0)) << sizes[0] << ", " << sizes[1];
  }
}

/// The keys a default render of the fixture's view can have (tile_balance.hpp):
/// Auto picks brute force or the BVH.
std::vector<uint64_t> default_render_keys(uint32_t tiles_x) {
  Isa isa = Isa::Auto;
  EXPECT_TRUE(resolve_isa(Isa::Auto, &isa).ok());
  std::vector<uint64_t> keys;
  for (Accel accel : {Accel::Brute, Accel::Bvh})
    keys.push_back(detail::tile_balance_key(isa, accel, Method::Stable, Shading::Lambert, true,
                                            int(RenderStage::Store), tiles_x));
  return keys;
}

TEST_F(WorkerPool, ARenderRemembersWhereItsWorkersMet) {
  // After a two-thread frame the scene holds the tiles each worker
  // rendered, adding up to the frame's tiles.
  ASSERT_TRUE(same_as_one_thread(2));
  const uint32_t tiles_x = (camera_.width + 15) / 16;
  const uint64_t tiles = uint64_t(tiles_x) * ((camera_.height + 15) / 16);
  std::vector<uint64_t> rendered;
  for (uint64_t key : default_render_keys(tiles_x))
    if (rendered.empty()) rendered = scene_.data().tile_balance.last(tiles, key);
  ASSERT_EQ(rendered.size(), 2u) << "nothing remembered under the render's key";
  EXPECT_EQ(rendered[0] + rendered[1], tiles);
}

TEST_F(WorkerPool, LopsidedRememberedSharesGiveTheSameImage) {
  // Shares that start anywhere (one tile, all but one, a boundary in the
  // middle of a band) still give the one-thread image, on 2 and 3 threads.
  const uint32_t tiles_x = (camera_.width + 15) / 16;
  const uint64_t tiles = uint64_t(tiles_x) * ((camera_.height + 15) / 16);
  const std::vector<std::vector<uint64_t>> seeds = {
      {1, tiles - 1}, {tiles - 1, 1}, {tiles_x + 3, tiles - tiles_x - 3}, {1, 1, tiles - 2}, {tiles - 2, 1, 1}};
  for (const std::vector<uint64_t>& seed : seeds) {
    for (uint64_t key : default_render_keys(tiles_x)) scene_.data().tile_balance.remember(tiles, key, seed);
    EXPECT_TRUE(same_as_one_thread(unsigned(seed.size()))) << seed.size() << " shares from " << seed[0];
  }
}

TEST(Shares, EveryItemOnceWhicheverWorkersComeAndWhenever) {
  for (uint64_t count : {0u, 1u, 2u, 7u, 48u, 1000u})
    for (unsigned workers : {1u, 2u, 3u, 8u})
      for (uint64_t most : {1u, 5u})
        for (detail::ShareOrder order : {detail::ShareOrder::Forward, detail::ShareOrder::Towards}) {
          // Some workers never come; those that do run at once on threads.
          for (unsigned skip = 0; skip < workers; ++skip) {
            detail::Shares shares(count, workers, most, order);
            std::vector<std::atomic<int>> times(count);
            std::vector<std::thread> threads;
            for (unsigned w = 0; w < workers; ++w)
              if (w != skip || workers == 1)
                threads.emplace_back([&, w] { shares.run(w, [&](uint64_t i) { times[i].fetch_add(1); }); });
            for (std::thread& t : threads) t.join();
            for (uint64_t i = 0; i < count; ++i)
              ASSERT_EQ(times[i].load(), 1) << "item " << i << " of " << count << ", " << workers << " workers, most "
                                            << most << ", order " << int(order) << ", worker " << skip << " absent";
          }
        }
}

}  // namespace
}  // namespace raypack::testing
