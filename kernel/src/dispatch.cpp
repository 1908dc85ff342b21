// Picks the ISA path: what the CPU reports (CPUID) and what the OS has enabled
// (XCR0), read once; RAYPACK_ISA and explicit requests override Auto.
#include "dispatch.hpp"

#include <cpuid.h>

#include <cstdlib>
#include <string>

namespace raypack {
namespace detail {
namespace {

uint64_t read_xcr0() {
  uint32_t eax, edx;
  __asm__ volatile("xgetbv" : "=a"(eax), "=d"(edx) : "c"(0));
  return (uint64_t(edx) << 32) | eax;
}

CpuFeatures detect() {
  CpuFeatures f;
  unsigned eax, ebx, ecx, edx;
  if (!__get_cpuid(1, &eax, &ebx, &ecx, &edx)) return f;
  const bool fma = ecx & bit_FMA;
  const bool osxsave = ecx & bit_OSXSAVE;
  const bool avx = ecx & bit_AVX;
  if (!osxsave || !avx) return f;
  const uint64_t xcr0 = read_xcr0();
  const bool os_ymm = (xcr0 & 0x6) == 0x6;     // SSE and AVX state
  const bool os_zmm = (xcr0 & 0xe6) == 0xe6;   // plus opmask and upper ZMM state
  if (!__get_cpuid_count(7, 0, &eax, &ebx, &ecx, &edx)) return f;
  const bool avx2 = ebx & bit_AVX2;
  const bool avx512 = (ebx & bit_AVX512F) && (ebx & bit_AVX512CD) && (ebx & bit_AVX512DQ) &&
                      (ebx & bit_AVX512BW) && (ebx & bit_AVX512VL);
  f.avx2 = os_ymm && avx2 && fma;
  f.avx512 = f.avx2 && os_zmm && avx512;
  return f;
}

}  // namespace

const CpuFeatures& cpu_features() {
  static const CpuFeatures features = detect();
  return features;
}

const IsaKernels& kernels(Isa isa) {
  switch (isa) {
    case Isa::Avx512: return avx512_kernels();
    case Isa::Avx2: return avx2_kernels();
    default: return scalar_kernels();
  }
}

}  // namespace detail

bool isa_supported(Isa isa) {
  const detail::CpuFeatures& f = detail::cpu_features();
  switch (isa) {
    case Isa::Avx512: return f.avx512;
    case Isa::Avx2: return f.avx2;
    case Isa::Scalar:
    case Isa::Auto: return true;
  }
  return false;
}

Isa best_isa() {
  if (isa_supported(Isa::Avx512)) return Isa::Avx512;
  if (isa_supported(Isa::Avx2)) return Isa::Avx2;
  return Isa::Scalar;
}

Status resolve_isa(Isa requested, Isa* chosen) {
  Isa isa = requested;
  std::string source = "requested ISA";
  if (isa == Isa::Auto) {
    if (const char* env = std::getenv("RAYPACK_ISA"); env != nullptr && *env != '\0') {
      if (!parse_isa(env, &isa))
        return {StatusCode::InvalidArgument,
                std::string("RAYPACK_ISA='") + env + "' is not one of scalar, avx2, avx512, auto"};
      source = "RAYPACK_ISA";
    }
    if (isa == Isa::Auto) isa = best_isa();
  }
  if (!isa_supported(isa))
    return {StatusCode::UnsupportedIsa, source + " " + isa_name(isa) +
                                            " is not supported by this CPU/OS (best: " +
                                            isa_name(best_isa()) + ")"};
  *chosen = isa;
  return {};
}

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::Auto: return "auto";
    case Isa::Scalar: return "scalar";
    case Isa::Avx2: return "avx2";
    case Isa::Avx512: return "avx512";
  }
  return "unknown";
}

bool parse_isa(const std::string& name, Isa* isa) {
  for (Isa candidate : {Isa::Auto, Isa::Scalar, Isa::Avx2, Isa::Avx512})
    if (name == isa_name(candidate)) {
      *isa = candidate;
      return true;
    }
  return false;
}

std::string cpu_name() {
  unsigned regs[12] = {};
  unsigned max_ext = __get_cpuid_max(0x80000000u, nullptr);
  if (max_ext < 0x80000004u) return "unknown CPU";
  for (unsigned i = 0; i < 3; ++i)
    __get_cpuid(0x80000002u + i, &regs[4 * i], &regs[4 * i + 1], &regs[4 * i + 2], &regs[4 * i + 3]);
  std::string name(reinterpret_cast<const char*>(regs), sizeof regs);
  name = name.substr(0, name.find('\0'));
  const auto first = name.find_first_not_of(' ');
  return first == std::string::npos ? "unknown CPU" : name.substr(first, name.find_last_not_of(' ') - first + 1);
}

unsigned isa_width(Isa isa) {
  return isa == Isa::Auto ? isa_width(best_isa()) : detail::kernels(isa).width;
}

}  // namespace raypack
