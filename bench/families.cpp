// Helpers shared by every benchmark family.
#include "families.hpp"

#include <cstdio>
#include <map>

#include "bench_scenes.hpp"
#include "suite.hpp"

namespace raypack::bench {

void register_skipped(const std::string& name, const std::string& why) {
  benchmark::RegisterBenchmark(name.c_str(), [why](benchmark::State& state) {
    state.SkipWithError(why.c_str());
    for (auto _ : state) {
    }
  })->Iterations(1);
}

const CheckResult& checked(const std::string& key, const std::function<CheckResult()>& check) {
  static std::map<std::string, CheckResult> verdicts;
  auto it = verdicts.find(key);
  if (it == verdicts.end()) {
    it = verdicts.emplace(key, check()).first;
    std::fprintf(stderr, "check %s: %s: %s\n", key.c_str(), it->second.ok ? "ok" : "FAILED",
                 it->second.message.c_str());
  }
  return it->second;
}

bool require(benchmark::State& state, const CheckResult& result) {
  if (result.ok) return true;
  state.SkipWithError(("image check failed: " + result.message).c_str());
  return false;
}

void label_reference(benchmark::State& state, Accel reference) {
  state.SetLabel(std::string("checked against raypack ") + accel_name(reference));
}

void report_frame(benchmark::State& state, const FrameStats& frame, bool with_shadows) {
  const double frames = double(state.iterations());
  const double shadow = with_shadows ? double(frame.shadow_rays) : 0.0;
  state.SetItemsProcessed(int64_t(frames * (double(frame.primary_rays) + shadow)));
  state.counters["primary_rays_per_s"] = benchmark::Counter(frames * double(frame.primary_rays),
                                                            benchmark::Counter::kIsRate);
  state.counters["shadow_rays_per_s"] = benchmark::Counter(frames * shadow, benchmark::Counter::kIsRate);
  state.counters["primary_rays"] = double(frame.primary_rays);
  state.counters["shadow_rays"] = shadow;
}

benchmark::internal::Benchmark* timing(benchmark::internal::Benchmark* b, unsigned threads) {
  b->Unit(benchmark::kMillisecond);
  return threads > 1 ? b->UseRealTime() : b;
}

benchmark::internal::Benchmark* build_timing(benchmark::internal::Benchmark* b) {
  return b->UseManualTime()->Unit(benchmark::kMillisecond);
}

double brute_force_frame_seconds(const std::string& scene, double tests_per_second, unsigned threads) {
  // About 0.7 occlusion rays per pixel in these scenes; each tests every sphere at worst.
  const double rays = 1024.0 * 768.0 * 1.7;
  return estimated_seconds(rays, double(scene_sphere_count(scene)), tests_per_second * threads);
}

bool reference_brute_force_ok(const std::string& scene) {
  constexpr double kReferenceFrames = 3.0;
  // The zoo's larger scenes take the BVH's image (tests/bvh/test_huge_spheres.cpp
  // holds it to unculled brute force bit for bit on every zoo shape): their
  // brute-force reference over every sphere would take minutes.
  constexpr std::size_t kZooBruteReferenceMax = 16384;
  for (const std::string& zoo : suite().zoo_scenes)
    if (zoo == scene && scene_sphere_count(scene) > kZooBruteReferenceMax) return false;
  return brute_force_frame_seconds(scene, kAvx512TestsPerSecond, all_cores()) <=
         kReferenceFrames * suite().max_frame_seconds;
}

bool too_slow(const std::string& name, double seconds, double limit_factor, const char* what) {
  const double limit = suite().max_frame_seconds * limit_factor;
  if (seconds <= limit) return false;
  char why[240];
  std::snprintf(why, sizeof why, "needs BVH: brute force is O(spheres); %s would take about %.0f s here (limit %.0f s)",
                what, seconds, limit);
  register_skipped(name, why);
  return true;
}

}  // namespace raypack::bench
