// `raypack info`: the CPU, which paths it can run, what auto picks, versions.
#include <cstdio>
#include <cstdlib>

#include "commands.hpp"
#include "raypack/raypack.hpp"

namespace raypack::tools {

int run_info(const Args& args) {
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::printf("usage: raypack info\n\nPrints the CPU, the SIMD paths it supports, the path\n"
                  "auto-dispatch chooses (honouring RAYPACK_ISA), and the versions.\n");
      return kExitOk;
    }
    std::fprintf(stderr, "raypack info: unknown option '%s'\n", a.c_str());
    return kExitBadInput;
  }
  std::printf("raypack %s (xsimd %s)\n", version(), xsimd_version());
  std::printf("cpu: %s\n", cpu_name().c_str());
  std::printf("paths:\n");
  for (Isa isa : {Isa::Scalar, Isa::Avx2, Isa::Avx512})
    std::printf("  %-7s %2u lanes  %s\n", isa_name(isa), isa_width(isa),
                isa_supported(isa) ? "supported" : "not supported by this CPU/OS");
  std::printf("best: %s\n", isa_name(best_isa()));
  const char* env = std::getenv("RAYPACK_ISA");
  Isa chosen;
  const Status s = resolve_isa(Isa::Auto, &chosen);
  if (!s.ok()) {
    std::printf("auto: error: %s\n", s.message.c_str());
    return kExitBadInput;
  }
  std::printf("auto: %s%s%s%s\n", isa_name(chosen), env ? " (RAYPACK_ISA=" : " (RAYPACK_ISA unset)",
              env ? env : "", env ? ")" : "");
  std::printf("accel auto: renders use the BVH above %zu spheres on this path (scalar: %zu), brute force up to it\n",
              bvh_crossover(), bvh_crossover(Isa::Scalar));
  std::printf("accel auto: ray streams use the BVH above %zu spheres on this path (scalar: %zu)\n",
              bvh_stream_crossover(), bvh_stream_crossover(Isa::Scalar));
  return kExitOk;
}

}  // namespace raypack::tools
