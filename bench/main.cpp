// raypack_bench: the Google Benchmark suite's own main, which records the
// machine and build in the JSON context and picks the short or full suite.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_build_info.hpp"
#include "bench_commit.hpp"
#include "families.hpp"
#include "raypack/raypack.hpp"
#include "suite.hpp"
#ifdef RAYPACK_BENCH_HAVE_EMBREE
#include "baselines/embree_baseline.hpp"
#endif

namespace {

constexpr const char* kSuiteFlag = "--raypack_suite=";

void add_context(const std::string& suite_name) {
  using raypack::Isa;
  Isa chosen = Isa::Auto;
  const bool resolved = raypack::resolve_isa(Isa::Auto, &chosen).ok();
  benchmark::AddCustomContext("raypack_version", raypack::version());
  benchmark::AddCustomContext("raypack_commit", RAYPACK_BENCH_COMMIT);
  benchmark::AddCustomContext("cpu_model", raypack::cpu_name());
  benchmark::AddCustomContext("bvh_crossover", std::to_string(raypack::bvh_crossover()));
  for (Isa isa : {Isa::Scalar, Isa::Avx2, Isa::Avx512}) {
    benchmark::AddCustomContext(std::string("bvh_crossover_") + raypack::isa_name(isa),
                                std::to_string(raypack::bvh_crossover(isa)));
    benchmark::AddCustomContext(std::string("bvh_stream_crossover_") + raypack::isa_name(isa),
                                std::to_string(raypack::bvh_stream_crossover(isa)));
    benchmark::AddCustomContext(std::string("bvh_one_origin_stream_crossover_") + raypack::isa_name(isa),
                                std::to_string(raypack::bvh_one_origin_stream_crossover(isa)));
  }
  benchmark::AddCustomContext("isa_best", raypack::isa_name(raypack::best_isa()));
  benchmark::AddCustomContext("isa_auto", resolved ? raypack::isa_name(chosen) : "unresolved (bad RAYPACK_ISA)");
  std::string paths;
  for (Isa isa : {Isa::Scalar, Isa::Avx2, Isa::Avx512})
    paths += std::string(raypack::isa_name(isa)) + (raypack::isa_supported(isa) ? " yes; " : " no; ");
  benchmark::AddCustomContext("isa_supported", paths);
  benchmark::AddCustomContext("compiler", "g++ " __VERSION__);
  benchmark::AddCustomContext("build_type", RAYPACK_BENCH_BUILD_TYPE);
  benchmark::AddCustomContext("bench_cxx_flags", RAYPACK_BENCH_CXX_FLAGS);
  benchmark::AddCustomContext("kernel_isa_flags", RAYPACK_BENCH_KERNEL_FLAGS);
  benchmark::AddCustomContext("xsimd_version", raypack::xsimd_version());
#ifdef RAYPACK_BENCH_HAVE_EMBREE
  benchmark::AddCustomContext("embree_version", raypack::bench::embree::version());
#else
  benchmark::AddCustomContext("embree_version", "not built (CMake found no embree 3)");
#endif
  benchmark::AddCustomContext("raypack_suite", suite_name);
  char tol[300];
  std::snprintf(tol, sizeof tol,
                "per pixel |d| <= %g + %g*|ref| per channel, at most %g%% of pixels differ; hits within %g%% of rays",
                double(raypack::bench::kAbsTolerance), double(raypack::bench::kRelTolerance),
                raypack::bench::kMaxDifferingFraction * 100.0, raypack::bench::kMaxHitFraction * 100.0);
  benchmark::AddCustomContext("image_check", tol);
  const char* perturb = std::getenv("RAYPACK_BENCH_PERTURB");
  benchmark::AddCustomContext("perturb", perturb != nullptr ? perturb : "none");
}

}  // namespace

int main(int argc, char** argv) {
  std::string suite_name = "short";
  // Our flag first; the suite's default minimum time goes before the user's
  // arguments so a --benchmark_min_time given on the command line wins.
  std::vector<char*> args = {argv[0], const_cast<char*>("--benchmark_min_time=0.1")};
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], kSuiteFlag, std::strlen(kSuiteFlag)) == 0) {
      suite_name = argv[i] + std::strlen(kSuiteFlag);
      if (suite_name != "short" && suite_name != "full") {
        std::fprintf(stderr, "raypack_bench: --raypack_suite must be short or full, got '%s'\n", suite_name.c_str());
        return 2;
      }
      continue;
    }
    args.push_back(argv[i]);
  }
  int count = int(args.size());
  args.push_back(nullptr);
  raypack::bench::set_suite(raypack::bench::make_suite(
      suite_name == "full" ? raypack::bench::SuiteSize::Full : raypack::bench::SuiteSize::Short));
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 2;
  add_context(suite_name);
  raypack::bench::register_raypack_families();
  raypack::bench::register_baseline_families();
  raypack::bench::register_profile_families();
  raypack::bench::register_stream_families();
  raypack::bench::register_floor_families();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
