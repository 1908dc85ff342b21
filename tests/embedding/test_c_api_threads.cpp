// Threads and the C API: after commit several threads trace and render one
// scene at once and get exactly the serial results; filling calls from
// several threads are serialised; the last error is per thread.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "c_api_fixtures.hpp"

namespace raypack::testing {
namespace {

constexpr int kThreads = 4;
constexpr int kRounds = 6;

struct Results {
  Hits hits;
  std::vector<uint8_t> blocked;
  std::vector<float> rgb;
  explicit Results(std::size_t rays, std::size_t pixels) : hits(rays), blocked(rays, 3), rgb(pixels * 3, 0.f) {}
};

const RPcamera kCamera = {{0.f, 3.f, 25.f}, {0.f, 0.f, 0.f}, {0.f, 1.f, 0.f}, 50.f, 48, 32};

RPstatus trace_all(RPscene scene, RPisa isa, const Rays& rays, Results* out, int render_threads) {
  const RPrays view = rays.c_view();
  RPhits hits = out->hits.c_view();
  RPstatus s = rp_intersect(scene, isa, RP_METHOD_STABLE, rays.size(), &view, &hits);
  if (s == RP_OK) s = rp_occluded(scene, isa, RP_METHOD_PRECISE, rays.size(), &view, out->blocked.data());
  if (s == RP_OK) s = rp_render(scene, &kCamera, isa, RP_METHOD_STABLE, 1, render_threads, out->rgb.data());
  return s;
}

bool same(const Results& a, const Results& b) {
  auto bits = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0;
  };
  return bits(a.hits.t, b.hits.t) && bits(a.hits.sphere, b.hits.sphere) && bits(a.hits.ng_x, b.hits.ng_x) &&
         bits(a.blocked, b.blocked) && bits(a.rgb, b.rgb);
}

TEST(CApiThreads, ConcurrentTracingAndRenderingEqualSerial) {
  const Spheres spheres = random_spheres(60, 31);
  const Rays rays = random_rays(2000, 32);
  const std::size_t pixels = std::size_t(kCamera.width) * kCamera.height;
  RPscene scene = make_c_scene(spheres);
  // Each thread uses its own ISA in turn, so different paths also run at once.
  std::vector<RPisa> isas;
  for (RPisa isa : kAllIsas)
    if (rp_isa_supported(isa)) isas.push_back(isa);
  std::vector<Results> serial;
  for (RPisa isa : isas) {
    serial.emplace_back(rays.size(), pixels);
    ASSERT_EQ(trace_all(scene, isa, rays, &serial.back(), 1), RP_OK) << rp_last_error();
  }
  // The ISAs agree bit for bit, so every thread can compare with serial[0] too.
  for (const Results& r : serial) EXPECT_TRUE(same(r, serial[0]));

  std::atomic<int> mismatches{0}, failures{0};
  std::vector<std::thread> pool;
  for (int w = 0; w < kThreads; ++w)
    pool.emplace_back([&, w] {
      for (int round = 0; round < kRounds; ++round) {
        const std::size_t which = std::size_t(w + round) % isas.size();
        Results mine(rays.size(), pixels);
        // Renders inside the threads use a worker pool of their own as well.
        if (trace_all(scene, isas[which], rays, &mine, round % 2 == 0 ? 1 : 2) != RP_OK) ++failures;
        else if (!same(mine, serial[which])) ++mismatches;
      }
    });
  for (std::thread& t : pool) t.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(mismatches.load(), 0);
  rp_scene_release(scene);
}

TEST(CApiThreads, FillingFromSeveralThreadsIsSerialised) {
  // Spheres on a line, 3 apart with radius 1: a ray straight down onto
  // sphere i's centre hits sphere i only.
  constexpr int kPerThread = 50;
  constexpr int kCount = kThreads * kPerThread;
  std::vector<float> cx(kCount), zero(kCount, 0.f), one(kCount, 1.f);
  for (int i = 0; i < kCount; ++i) cx[i] = 3.f * float(i);
  RPscene scene = rp_scene_new();
  ASSERT_NE(scene, nullptr);
  std::atomic<int> failures{0}, early{0};
  const Rays probe = random_rays(16, 34);
  std::vector<std::thread> pool;
  for (int w = 0; w < kThreads; ++w)
    pool.emplace_back([&, w] {
      for (int k = 0; k < kPerThread; ++k) {
        const int i = w * kPerThread + k;
        if (rp_scene_add_spheres(scene, 1, &cx[i], &zero[i], &zero[i], &one[i], nullptr, nullptr, nullptr) != RP_OK)
          ++failures;
        // Tracing while others still add is refused (not a data race) and writes nothing.
        Hits hits(probe.size());
        const RPrays view = probe.c_view();
        RPhits out = hits.c_view();
        if (rp_intersect(scene, RP_ISA_SCALAR, RP_METHOD_STABLE, probe.size(), &view, &out) !=
                RP_ERROR_NOT_COMMITTED ||
            !hits.untouched())
          ++early;
      }
    });
  for (std::thread& t : pool) t.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(early.load(), 0);
  ASSERT_EQ(rp_scene_commit(scene), RP_OK);

  // Whatever order the threads added them in, each sphere is there exactly once.
  std::vector<float> oz(kCount, 10.f), dz(kCount, -1.f), tfar(kCount, 1e30f);
  const RPrays down = {cx.data(), zero.data(), oz.data(), zero.data(), zero.data(), dz.data(), zero.data(),
                       tfar.data()};
  Hits hits(kCount);
  RPhits out = hits.c_view();
  ASSERT_EQ(rp_intersect(scene, RP_ISA_AUTO, RP_METHOD_STABLE, kCount, &down, &out), RP_OK) << rp_last_error();
  std::vector<int> seen(kCount, 0);
  for (int i = 0; i < kCount; ++i) {
    ASSERT_GE(hits.sphere[i], 0) << "ray " << i;
    ASSERT_LT(hits.sphere[i], kCount);
    ++seen[hits.sphere[i]];
    EXPECT_EQ(hits.t[i], 9.f) << "ray " << i;
  }
  EXPECT_EQ(seen, std::vector<int>(kCount, 1));
  rp_scene_release(scene);
}

TEST(CApiThreads, CommittingTwiceAtOnceSucceedsOnce) {
  for (int trial = 0; trial < 20; ++trial) {
    RPscene scene = rp_scene_new();
    std::atomic<int> ok{0}, refused{0};
    std::vector<std::thread> pool;
    for (int w = 0; w < kThreads; ++w)
      pool.emplace_back([&] {
        const RPstatus s = rp_scene_commit(scene);
        if (s == RP_OK) ++ok;
        else if (s == RP_ERROR_COMMITTED) ++refused;
      });
    for (std::thread& t : pool) t.join();
    EXPECT_EQ(ok.load(), 1);
    EXPECT_EQ(refused.load(), kThreads - 1);
    rp_scene_release(scene);
  }
}

TEST(CApiThreads, LastErrorIsPerThread) {
  ASSERT_EQ(rp_scene_commit(nullptr), RP_ERROR_INVALID_ARGUMENT);
  const std::string mine = rp_last_error();
  std::string other_before, other_after;
  std::thread t([&] {
    other_before = rp_last_error();
    rp_scene_set_background(nullptr, 0.f, 0.f, 0.f);
    other_after = rp_last_error();
  });
  t.join();
  EXPECT_EQ(other_before, "");
  EXPECT_NE(other_after.find("rp_scene_set_background"), std::string::npos) << other_after;
  EXPECT_EQ(std::string(rp_last_error()), mine);
}

}  // namespace
}  // namespace raypack::testing
