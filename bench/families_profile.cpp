// The profile family: a render stage by stage (raypack/profile.hpp), one
// thread, per ISA, timed by the thread's CPU time as the other one-thread
// entries are. An iteration renders every cut once (the render cut after
// each stage, in rotation); each stage's counters are the difference of two
// cuts' mean times per primary ray, in ns (<stage>_ns) and TSC ticks
// (<stage>_tsc), and the uncut render's (total_ns, total_tsc). SIMD over
// scalar per stage is the ratio of two entries' counters
// (tools/charts/profile_chart.py).
#include <fstream>
#include <string>
#include <vector>

#include "bench_scenes.hpp"
#include "families.hpp"
#include "profile/stage_profile.hpp"
#include "raypack/profile.hpp"
#include "suite.hpp"

namespace raypack::bench {
namespace {

constexpr Isa kIsas[] = {Isa::Scalar, Isa::Avx2, Isa::Avx512};

void bm_profile(benchmark::State& state, std::string scene_name, Isa isa) {
  BenchScene& s = bench_scene(scene_name);
  const Camera& cam = s.desc.camera;
  RenderOptions options;
  options.isa = isa, options.threads = 1;
  std::vector<float> rgb(std::size_t(cam.width) * cam.height * 3);
  constexpr int kCuts = kRenderStageCount;
  double seconds[kCuts] = {};
  RenderStats stats;
  uint64_t shadow_rays = 0;
  unsigned round = 0;
  for (auto _ : state) {
    double iteration = 0.0;
    for (int j = 0; j < kCuts; ++j) {
      const int cut = int((round + unsigned(j)) % unsigned(kCuts));
      const double cpu0 = tools::thread_cpu_ns();
      if (Status r = render_through(s.scene, cam, options, RenderStage(cut), rgb.data(), &stats); !r.ok()) {
        state.SkipWithError(r.message.c_str());
        return;
      }
      const double cpu = (tools::thread_cpu_ns() - cpu0) * 1e-9;
      seconds[cut] += cpu;
      iteration += cpu;
      if (cut == kCuts - 1) shadow_rays = stats.shadow_rays;
    }
    state.SetIterationTime(iteration);
    ++round;
  }
  const double per_ray = 1e9 / (double(state.iterations()) * double(stats.primary_rays));
  const double ghz = tools::tsc_ghz();
  double previous = 0.0;
  for (int k = 0; k < kCuts; ++k) {
    const double ns = seconds[k] * per_ray;
    const std::string key = stage_key(RenderStage(k));
    state.counters[key + "_ns"] = ns - previous;
    state.counters[key + "_tsc"] = (ns - previous) * ghz;
    previous = ns;
  }
  state.counters["total_ns"] = previous;
  state.counters["total_tsc"] = previous * ghz;
  state.counters["primary_rays"] = double(stats.primary_rays);
  state.counters["shadow_rays"] = double(shadow_rays);
  state.counters["tsc_ghz"] = ghz;
  tools::HardwareCounters counters;
  state.SetLabel(counters.ok() ? "hardware counters available (not read here; see raypack profile)"
                               : "no hardware counters: " + counters.why());
}

}  // namespace

void register_profile_families() {
  // Timings here are only as good as the machine is quiet: the load average
  // at the start goes into the JSON beside them.
  std::ifstream loadavg("/proc/loadavg");
  std::string one, five, fifteen;
  if (loadavg >> one >> five >> fifteen) benchmark::AddCustomContext("load_average", one + " " + five + " " + fifteen);
  // The default scene in the short suite; scenes of a few sizes in the full one.
  const std::vector<std::string> scenes = suite().size == SuiteSize::Short
                                              ? std::vector<std::string>{"default"}
                                              : std::vector<std::string>{"default", "random-64", "points-512"};
  for (const std::string& scene : scenes)
    for (Isa isa : kIsas) {
      const std::string name = bench_name("profile", "raypack", std::string(isa_name(isa)) + ".stable.auto", scene, 1);
      if (!isa_supported(isa)) {
        register_skipped(name, std::string("this CPU/OS has no ") + isa_name(isa));
        continue;
      }
      benchmark::RegisterBenchmark(name.c_str(), bm_profile, scene, isa)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
    }
}

}  // namespace raypack::bench
