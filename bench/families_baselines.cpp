// The baselines' families: the textbook design's whole render, and Embree's
// render, intersection and occlusion through rtc*1, rtc*8 and rtc*16.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "baselines/textbook.hpp"
#include "bench_scenes.hpp"
#include "families.hpp"
#include "suite.hpp"
#ifdef RAYPACK_BENCH_HAVE_EMBREE
#include "baselines/embree_baseline.hpp"
#endif

namespace raypack::bench {
namespace {

const textbook::Renderer& textbook_renderer(const std::string& scene_name) {
  static std::map<std::string, std::unique_ptr<textbook::Renderer>> cache;
  auto& slot = cache[scene_name];
  if (!slot) slot = std::make_unique<textbook::Renderer>(baseline_desc(bench_scene(scene_name), "textbook"));
  return *slot;
}

void bm_textbook_render(benchmark::State& state, std::string scene_name, unsigned threads, std::string key) {
  BenchScene& s = bench_scene(scene_name);
  const textbook::Renderer& renderer = textbook_renderer(scene_name);
  Image image;
  FrameStats frame;
  const CheckResult& verdict = checked(key, [&] {
    frame = renderer.render(threads, &image);
    apply_pixel_perturbation("textbook", &image);
    return compare_images(s.reference(), image);
  });
  if (!require(state, verdict)) return;
  for (auto _ : state) frame = renderer.render(threads, &image);
  report_frame(state, frame, true);
  label_reference(state, s.reference_accel);
}

#ifdef RAYPACK_BENCH_HAVE_EMBREE
constexpr embree::Api kApis[] = {embree::Api::One, embree::Api::Eight, embree::Api::Sixteen};

/// One Embree scene per (scene, thread count): the device's thread count is the run's.
std::map<std::string, std::unique_ptr<embree::EmbreeScene>>& embree_cache() {
  static std::map<std::string, std::unique_ptr<embree::EmbreeScene>> cache;
  return cache;
}
const embree::EmbreeScene& embree_scene(const std::string& scene_name, unsigned threads) {
  auto& slot = embree_cache()[scene_name + "/" + std::to_string(threads)];
  if (!slot) slot = std::make_unique<embree::EmbreeScene>(baseline_desc(bench_scene(scene_name), "embree"), threads);
  return *slot;
}

void bm_embree_render(benchmark::State& state, std::string scene_name, embree::Api api, unsigned threads,
                      std::string key) {
  BenchScene& s = bench_scene(scene_name);
  const embree::EmbreeScene& e = embree_scene(scene_name, threads);
  Image image;
  FrameStats frame;
  const CheckResult& verdict = checked(key, [&] {
    frame = e.render(api, s.primary, threads, &image);
    apply_pixel_perturbation("embree", &image);
    return compare_images(s.reference(), image);
  });
  if (!require(state, verdict)) return;
  for (auto _ : state) frame = e.render(api, s.primary, threads, &image);
  report_frame(state, frame, true);
  state.counters["bvh_build_s"] = e.build_seconds();
  label_reference(state, s.reference_accel);
}

void bm_embree_intersect(benchmark::State& state, std::string scene_name, embree::Api api, unsigned threads,
                         std::string key) {
  BenchScene& s = bench_scene(scene_name);
  const embree::EmbreeScene& e = embree_scene(scene_name, threads);
  const std::size_t n = s.primary.size();
  std::vector<float> t(n);
  std::vector<int32_t> sphere(n);
  auto run = [&] {
    parallel_chunks(n, 4096, threads, [&](std::size_t b, std::size_t end) {
      e.intersect(api, s.primary, b, end, t.data(), sphere.data());
    });
  };
  const CheckResult& verdict = checked(key, [&] {
    run();
    std::vector<uint8_t> hit(n);
    for (std::size_t i = 0; i < n; ++i) hit[i] = sphere[i] >= 0;
    return compare_flags(s.reference().hit, hit);
  });
  if (!require(state, verdict)) return;
  for (auto _ : state) run();
  const double rays = double(state.iterations()) * double(n);
  state.SetItemsProcessed(int64_t(rays));
  state.counters["primary_rays_per_s"] = benchmark::Counter(rays, benchmark::Counter::kIsRate);
  label_reference(state, s.reference_accel);
}

void bm_embree_occlude(benchmark::State& state, std::string scene_name, embree::Api api, unsigned threads,
                       std::string key) {
  BenchScene& s = bench_scene(scene_name);
  const embree::EmbreeScene& e = embree_scene(scene_name, threads);
  const RayArrays& rays = s.shadow_rays();
  std::vector<uint8_t> blocked(rays.size());
  auto run = [&] {
    parallel_chunks(rays.size(), 4096, threads,
                    [&](std::size_t b, std::size_t end) { e.occluded(api, rays, b, end, blocked.data()); });
  };
  const CheckResult& verdict = checked(key, [&] {
    run();
    return compare_flags(s.occlusion_reference(), blocked);
  });
  if (!require(state, verdict)) return;
  for (auto _ : state) run();
  const double n = double(state.iterations()) * double(rays.size());
  state.SetItemsProcessed(int64_t(n));
  state.counters["shadow_rays_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  label_reference(state, s.reference_accel);
}

/// Embree's scene build on a device of `threads` threads: the vertex buffer
/// filled and rtcCommitScene, as EmbreeScene times it.
void bm_embree_build(benchmark::State& state, std::string scene_name, unsigned threads) {
  // While a device of more threads is alive, a threads=1 device's
  // rtcCommitScene runs on those threads too, so the cached scenes (and
  // their devices) go before any build.
  embree_cache().clear();
  const tools::SceneDesc& desc = bench_scene_desc(scene_name);
  { const embree::EmbreeScene untimed(desc, threads); }  // the first build (build_timing in families.hpp)
  for (auto _ : state) {
    const embree::EmbreeScene e(desc, threads);
    state.SetIterationTime(e.build_seconds());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(desc.spheres.size()));
  state.counters["spheres"] = double(desc.spheres.size());
}
#endif

}  // namespace

void register_baseline_families() {
  const SuiteConfig& cfg = suite();
  for (const std::string& scene : cfg.render_scenes)
    for (unsigned threads : cfg.thread_counts) {
      const std::string name = bench_name("render", "textbook", "scalar", scene, threads);
      if (too_slow(name, brute_force_frame_seconds(scene, kTextbookTestsPerSecond, threads), 1.0,
                   "a textbook frame (it has no acceleration structure)"))
        continue;
      timing(benchmark::RegisterBenchmark(name.c_str(), bm_textbook_render, scene, threads, name), threads);
    }
#ifdef RAYPACK_BENCH_HAVE_EMBREE
  // Embree has its BVH and runs at every size; the reference it is checked
  // against is raypack's brute force where affordable, else raypack's BVH.
  std::vector<std::string> scenes = cfg.render_scenes;
  scenes.insert(scenes.end(), cfg.zoo_scenes.begin(), cfg.zoo_scenes.end());
  for (const std::string& scene : scenes)
    for (embree::Api api : kApis)
      for (unsigned threads : cfg.thread_counts) {
        const std::string name = bench_name("render", "embree", embree::api_name(api), scene, threads);
        timing(benchmark::RegisterBenchmark(name.c_str(), bm_embree_render, scene, api, threads, name), threads);
      }
  for (const std::string& scene : cfg.stream_scenes)
    for (embree::Api api : kApis)
      for (unsigned threads : cfg.thread_counts) {
        const std::string iname = bench_name("intersect", "embree", embree::api_name(api), scene, threads);
        timing(benchmark::RegisterBenchmark(iname.c_str(), bm_embree_intersect, scene, api, threads, iname), threads);
        const std::string oname = bench_name("occlude", "embree", embree::api_name(api), scene, threads);
        timing(benchmark::RegisterBenchmark(oname.c_str(), bm_embree_occlude, scene, api, threads, oname), threads);
      }
  for (const std::string& scene : cfg.build_scenes)
    for (unsigned threads : cfg.thread_counts) {
      const std::string name = bench_name("build", "embree", "bvh", scene, threads);
      build_timing(benchmark::RegisterBenchmark(name.c_str(), bm_embree_build, scene, threads));
    }
#else
  register_skipped("render/embree/none/all/threads:1",
                   "built without Embree: CMake found no embree 3 (install libembree-dev and re-run cmake)");
#endif
}

}  // namespace raypack::bench
