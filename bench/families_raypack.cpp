// raypack's families: the whole render, shading without occlusion rays,
// intersection and occlusion of ray streams; every ISA and method; and the
// scene build (add_spheres + commit, BVH included).
#include <chrono>
#include <string>
#include <vector>

#include "bench_scenes.hpp"
#include "families.hpp"
#include "suite.hpp"

namespace raypack::bench {
namespace {

constexpr Isa kIsas[] = {Isa::Scalar, Isa::Avx2, Isa::Avx512};
constexpr Method kMethods[] = {Method::Stable, Method::Naive, Method::Geometric, Method::Precise};
constexpr Accel kAccels[] = {Accel::Brute, Accel::Bvh};
// Where the intersection family also runs every method: the 256-sphere target.
const char* const kMethodStreamScene = "random-256";

std::string variant(Isa isa, Method method, Accel accel) {
  return std::string(isa_name(isa)) + "." + method_name(method) + "." + accel_name(accel);
}

/// The BVH runs for every method's stable variant; in the short suite only
/// where it is the choice Accel::Auto would make (more than a few spheres).
bool wanted(Accel accel, Method method, const std::string& scene) {
  if (accel == Accel::Brute || accel == Accel::Auto) return true;
  if (method != Method::Stable) return false;
  return suite().size == SuiteSize::Full || scene_sphere_count(scene) >= 64;
}


double tests_per_second(Isa isa) {
  return isa == Isa::Avx512 ? kAvx512TestsPerSecond : isa == Isa::Avx2 ? kAvx2TestsPerSecond : kScalarTestsPerSecond;
}

bool contains(const std::vector<std::string>& list, const std::string& s) {
  for (const std::string& x : list)
    if (x == s) return true;
  return false;
}

void bm_render(benchmark::State& state, std::string scene_name, Isa isa, Method method, Accel accel,
               bool shadows, unsigned threads, std::string key) {
  BenchScene& s = bench_scene(scene_name);
  const Camera& cam = s.desc.camera;
  RenderOptions options;
  options.isa = isa, options.method = method, options.shadows = shadows, options.threads = threads;
  options.accel = accel;
  Image image;
  image.width = cam.width, image.height = cam.height;
  image.rgb.resize(std::size_t(cam.width) * cam.height * 3);
  RenderStats stats;
  const CheckResult& verdict = checked(key, [&] {
    if (Status r = render(s.scene, cam, options, image.rgb.data(), &stats); !r.ok())
      return CheckResult{false, "render: " + r.message};
    apply_pixel_perturbation("raypack", &image);
    return compare_images(s.reference(shadows), image);
  });
  if (!require(state, verdict)) return;
  for (auto _ : state) {
    if (Status r = render(s.scene, cam, options, image.rgb.data(), &stats); !r.ok()) {
      state.SkipWithError(r.message.c_str());
      break;
    }
  }
  report_frame(state, {stats.primary_rays, stats.shadow_rays}, shadows);
  label_reference(state, s.reference_accel);
  // What Accel::Auto looks at in this scene, and what it picks here.
  SceneShape shape;
  if (scene_shape(s.scene, isa, &shape, &cam).ok()) {
    state.counters["huge_spheres"] = double(shape.huge_spheres);
    state.counters["grid_longest_list"] = double(shape.grid_longest_list);
    state.counters["listed_per_tile"] = shape.listed_per_tile;
    state.counters["auto_uses_bvh"] = shape.render_uses_bvh ? 1.0 : 0.0;
  }
}

void bm_intersect(benchmark::State& state, std::string scene_name, Isa isa, Method method, Accel accel,
                  unsigned threads, std::string key) {
  BenchScene& s = bench_scene(scene_name);
  const std::size_t n = s.primary.size();
  std::vector<float> t(n);
  std::vector<int32_t> sphere(n);
  auto run = [&] {
    std::string error;
    parallel_chunks(n, 4096, threads, [&](std::size_t b, std::size_t e) {
      const HitStream hits{t.data() + b, sphere.data() + b};
      if (Status r = intersect(s.scene, isa, method, accel, e - b, s.primary.stream(b), hits); !r.ok()) error = r.message;
    });
    return error;
  };
  const CheckResult& verdict = checked(key, [&] {
    if (std::string e = run(); !e.empty()) return CheckResult{false, "intersect: " + e};
    std::vector<uint8_t> hit(n);
    for (std::size_t i = 0; i < n; ++i) hit[i] = sphere[i] >= 0;
    return compare_flags(s.reference().hit, hit);
  });
  if (!require(state, verdict)) return;
  for (auto _ : state) run();
  const double rays = double(state.iterations()) * double(n);
  state.SetItemsProcessed(int64_t(rays));
  // Brute force tests every ray against every sphere: the G tests/s figure.
  if (accel == Accel::Brute)
    state.counters["tests_per_s"] =
        benchmark::Counter(rays * double(s.scene.sphere_count()), benchmark::Counter::kIsRate);
  state.counters["primary_rays_per_s"] = benchmark::Counter(rays, benchmark::Counter::kIsRate);
  label_reference(state, s.reference_accel);
}

void bm_occlude(benchmark::State& state, std::string scene_name, Isa isa, Method method, Accel accel,
                unsigned threads, std::string key) {
  BenchScene& s = bench_scene(scene_name);
  const RayArrays& rays = s.shadow_rays();
  std::vector<uint8_t> blocked(rays.size());
  auto run = [&] {
    std::string error;
    parallel_chunks(rays.size(), 4096, threads, [&](std::size_t b, std::size_t e) {
      if (Status r = occluded(s.scene, isa, method, accel, e - b, rays.stream(b), blocked.data() + b); !r.ok())
        error = r.message;
    });
    return error;
  };
  const CheckResult& verdict = checked(key, [&] {
    if (std::string e = run(); !e.empty()) return CheckResult{false, "occluded: " + e};
    return compare_flags(s.occlusion_reference(), blocked);
  });
  if (!require(state, verdict)) return;
  for (auto _ : state) run();
  const double n = double(state.iterations()) * double(rays.size());
  state.SetItemsProcessed(int64_t(n));
  state.counters["shadow_rays_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  label_reference(state, s.reference_accel);
}

/// add_spheres + commit of the scene's spheres, the BVH built on `threads`
/// threads: what Embree's figure covers too (buffer filled, scene committed).
/// Manual time (the scene's teardown is not counted); the tree's bytes per
/// sphere as a counter.
void bm_build(benchmark::State& state, std::string scene_name, unsigned threads) {
  const tools::SceneDesc& desc = bench_scene_desc(scene_name);
  const std::size_t n = desc.spheres.size();
  std::vector<float> soa[4];
  for (auto& v : soa) v.reserve(n);
  for (const Sphere& sp : desc.spheres)
    soa[0].push_back(sp.center[0]), soa[1].push_back(sp.center[1]), soa[2].push_back(sp.center[2]),
        soa[3].push_back(sp.radius);
  std::size_t bytes = 0;
  // Returns the seconds taken, or a negative number after reporting an error.
  auto build = [&] {
    const auto start = std::chrono::steady_clock::now();
    Scene scene;
    Status st = scene.add_spheres(n, soa[0].data(), soa[1].data(), soa[2].data(), soa[3].data());
    if (st.ok()) st = scene.commit(threads);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!st.ok()) {
      state.SkipWithError(("commit: " + st.message).c_str());
      return -1.0;
    }
    bytes = scene.accel_bytes();
    return seconds;
  };
  if (build() < 0.0) return;  // the untimed first build (build_timing in families.hpp)
  for (auto _ : state) {
    const double seconds = build();
    if (seconds < 0.0) return;
    state.SetIterationTime(seconds);
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(n));
  state.counters["spheres"] = double(n);
  state.counters["bytes_per_sphere"] = double(bytes) / double(n);
}

/// Registers one raypack benchmark unless the ISA is missing or brute force would take too long.
template <class Fn>
void add(const std::string& family, const std::string& scene, Isa isa, Method method, Accel accel,
         unsigned threads, double frame_rays_factor, Fn&& register_fn) {
  if (!wanted(accel, method, scene)) return;
  const std::string name = bench_name(family, "raypack", variant(isa, method, accel), scene, threads);
  if (!isa_supported(isa)) {
    register_skipped(name, std::string("this CPU/OS has no ") + isa_name(isa));
    return;
  }
  if (accel == Accel::Brute &&
      too_slow(name, frame_rays_factor * brute_force_frame_seconds(scene, tests_per_second(isa), threads)))
    return;
  timing(register_fn(name), threads);
}

}  // namespace

void register_raypack_families() {
  const SuiteConfig& cfg = suite();
  for (const std::string& scene : cfg.render_scenes)
    for (Isa isa : kIsas)
      for (Method method : kMethods) {
        if (method != Method::Stable && !contains(cfg.method_scenes, scene)) continue;
        for (Accel accel : kAccels)
          for (unsigned threads : cfg.thread_counts)
            add("render", scene, isa, method, accel, threads, 1.0, [&](const std::string& name) {
              return benchmark::RegisterBenchmark(name.c_str(), bm_render, scene, isa, method, accel, true, threads,
                                                  name);
            });
      }
  // The zoo: stable on the SIMD paths, brute force, the BVH and Auto's choice.
  for (const std::string& scene : cfg.zoo_scenes)
    for (Isa isa : {Isa::Avx2, Isa::Avx512})
      for (Accel accel : {Accel::Brute, Accel::Bvh, Accel::Auto})
        for (unsigned threads : cfg.thread_counts)
          add("render", scene, isa, Method::Stable, accel, threads, 1.0, [&](const std::string& name) {
            return benchmark::RegisterBenchmark(name.c_str(), bm_render, scene, isa, Method::Stable, accel, true,
                                                threads, name);
          });
  // Shading without occlusion rays: primary rays, nearest hit and Lambert's law only.
  for (const std::string& scene : cfg.method_scenes)
    for (Isa isa : kIsas)
      for (unsigned threads : cfg.thread_counts)
        add("shade", scene, isa, Method::Stable, Accel::Brute, threads, 0.6, [&](const std::string& name) {
          return benchmark::RegisterBenchmark(name.c_str(), bm_render, scene, isa, Method::Stable, Accel::Brute,
                                              false, threads, name);
        });
  for (const std::string& scene : cfg.stream_scenes)
    for (Isa isa : kIsas)
      for (Method method : kMethods) {
        if (method != Method::Stable && scene != kMethodStreamScene) continue;
        for (Accel accel : kAccels)
          for (unsigned threads : cfg.thread_counts) {
            add("intersect", scene, isa, method, accel, threads, 0.6, [&](const std::string& name) {
              return benchmark::RegisterBenchmark(name.c_str(), bm_intersect, scene, isa, method, accel, threads,
                                                  name);
            });
            if (method == Method::Stable)
              add("occlude", scene, isa, method, accel, threads, 0.3, [&](const std::string& name) {
                return benchmark::RegisterBenchmark(name.c_str(), bm_occlude, scene, isa, method, accel, threads,
                                                    name);
              });
          }
      }
  for (const std::string& scene : cfg.build_scenes)
    for (unsigned threads : cfg.thread_counts) {
      const std::string name = bench_name("build", "raypack", "bvh", scene, threads);
      build_timing(benchmark::RegisterBenchmark(name.c_str(), bm_build, scene, threads));
    }
}

}  // namespace raypack::bench
