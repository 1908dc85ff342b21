// Shared data of the embedding tests: random spheres, coherent (camera) and
// incoherent ray streams in SoA form, scenes built through the C and the C++
// API, and an independent double-precision nearest-hit reference.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "raypack/raypack.h"
#include "raypack/raypack.hpp"

namespace raypack::testing {

/// splitmix64, own copy: the tests share no code with the library or its tools.
struct Rng {
  uint64_t state;
  uint64_t next();
  float uniform(float lo, float hi);
};

struct Spheres {
  std::vector<float> cx, cy, cz, radius, albedo_r, albedo_g, albedo_b;
  std::size_t size() const { return cx.size(); }
};

/// `count` spheres with centres in [-extent, extent]^3 and radii in [0.2, 1.5].
Spheres random_spheres(std::size_t count, uint64_t seed, float extent = 8.f);

/// Rays in the caller's SoA layout.
struct Rays {
  std::vector<float> org_x, org_y, org_z, dir_x, dir_y, dir_z, tnear, tfar;
  std::size_t size() const { return org_x.size(); }
  RPrays c_view() const;
  raypack::RayStream cpp_view() const;
};

/// Pinhole rays of a width x height image in row-major order (neighbouring
/// rays are neighbouring pixels), from (0, 0, 20) towards the origin,
/// directions not normalised, t in [0, inf].
Rays camera_rays(uint32_t width, uint32_t height);
/// Rays from random origins in random directions of random length (0.3 to
/// 3), with random t ranges, some of them [0, inf] and some empty.
Rays random_rays(std::size_t count, uint64_t seed, float extent = 12.f);

/// Where nearest hits go, pre-filled with a marker value the kernel never writes.
struct Hits {
  explicit Hits(std::size_t count);
  std::vector<float> t, ng_x, ng_y, ng_z;
  std::vector<int32_t> sphere;
  RPhits c_view(bool normals = true);
  raypack::HitStream cpp_view(bool normals = true);
  bool untouched() const;
};

inline constexpr float kMarkerFloat = -12345.f;
inline constexpr int32_t kMarkerId = -777;

/// A committed C scene with `spheres` and one light; released by the caller.
RPscene make_c_scene(const Spheres& spheres);
/// The same scene through the C++ API.
raypack::Scene make_cpp_scene(const Spheres& spheres);

/// The reference answer for one ray; `clear` is false when float rounding may
/// legitimately decide it either way (near tangent, two spheres at nearly the
/// same t, a root near tnear or tfar), and the test then does not judge it.
struct ReferenceHit {
  int32_t sphere = -1;
  double t = 0.0;
  bool clear = true;
};
ReferenceHit reference_nearest(const Spheres& spheres, const Rays& rays, std::size_t i);
/// Any root in [tnear, tfar]; `clear` as above.
ReferenceHit reference_occluded(const Spheres& spheres, const Rays& rays, std::size_t i);

/// Every ISA (the test skips those the CPU lacks) and every method.
inline constexpr RPisa kAllIsas[] = {RP_ISA_SCALAR, RP_ISA_AVX2, RP_ISA_AVX512};
inline constexpr RPmethod kAllMethods[] = {RP_METHOD_STABLE, RP_METHOD_NAIVE, RP_METHOD_GEOMETRIC,
                                           RP_METHOD_PRECISE};
const char* isa_label(RPisa isa);
const char* method_label(RPmethod method);

/// One parameter of the suites that run every ISA and method.
struct IsaMethod {
  RPisa isa;
  RPmethod method;
};
/// Every method on every ISA of kAllIsas, and on RP_ISA_AUTO first if asked.
std::vector<IsaMethod> isa_method_cases(bool with_auto);
/// The test name of a case: "<isa>_<method>".
std::string isa_method_label(const IsaMethod& c);
/// isa_method_label as GoogleTest's name generator (takes a TestParamInfo).
struct IsaMethodName {
  template <class ParamInfo>
  std::string operator()(const ParamInfo& info) const {
    return isa_method_label(info.param);
  }
};

}  // namespace raypack::testing
