// Names, parsing and versions of the public API.
#include "raypack/raypack.hpp"

#include <xsimd/config/xsimd_config.hpp>

#include "bvh/bvh.hpp"

namespace raypack {

const char* method_name(Method method) {
  switch (method) {
    case Method::Stable: return "stable";
    case Method::Naive: return "naive";
    case Method::Geometric: return "geometric";
    case Method::Precise: return "precise";
  }
  return "unknown";
}

bool parse_method(const std::string& name, Method* method) {
  for (Method m : {Method::Stable, Method::Naive, Method::Geometric, Method::Precise})
    if (name == method_name(m)) {
      *method = m;
      return true;
    }
  return false;
}

const char* accel_name(Accel accel) {
  switch (accel) {
    case Accel::Auto: return "auto";
    case Accel::Brute: return "brute";
    case Accel::Bvh: return "bvh";
  }
  return "unknown";
}

bool parse_accel(const std::string& name, Accel* accel) {
  for (Accel a : {Accel::Auto, Accel::Brute, Accel::Bvh})
    if (name == accel_name(a)) {
      *accel = a;
      return true;
    }
  return false;
}

const char* version() { return RAYPACK_VERSION; }

#define RAYPACK_STR2(x) #x
#define RAYPACK_STR(x) RAYPACK_STR2(x)
const char* xsimd_version() {
  return RAYPACK_STR(XSIMD_VERSION_MAJOR) "." RAYPACK_STR(XSIMD_VERSION_MINOR) "." RAYPACK_STR(XSIMD_VERSION_PATCH);
}

namespace {
Isa resolved(Isa isa) {
  if (isa != Isa::Auto) return isa;
  Isa chosen = Isa::Scalar;
  return resolve_isa(Isa::Auto, &chosen).ok() ? chosen : Isa::Scalar;
}
}  // namespace

std::size_t bvh_crossover(Isa isa) { return detail::crossover_for(resolved(isa), detail::Workload::Render); }
std::size_t bvh_stream_crossover(Isa isa) { return detail::crossover_for(resolved(isa), detail::Workload::Stream); }

}  // namespace raypack
