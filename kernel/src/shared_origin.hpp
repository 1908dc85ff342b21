// Per-sphere constants for packets whose rays all start at one point (the
// camera, or a stream call's common origin), and the math that builds them.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "raypack/raypack.hpp"

namespace raypack::detail {

/// Per-sphere constants for packets whose rays all start at one point (the
/// camera): f = origin - centre and disc_bound = r² - |f|² + slack, so a packet can
/// reject a sphere with one dot product and one FMA per lane (see
/// shared_origin_nearest), and f and |f|² as the kernels compute
/// them, which the exact test then takes instead of recomputing. `precise`
/// holds, per sphere, what the precise method's double test derives from the
/// origin alone (f in double, |f|² - r² and r² in double, the same operations
/// it would run per lane; null for the other methods). Built once per render
/// (or per stream call).
/// The float rows hold padded_count entries (zeros past the last sphere).
struct SharedOriginSpheres {
  static constexpr std::size_t kFloatsPerSphere = 5;
  static constexpr std::size_t kDoublesPerSphere = 5;  // fx, fy, fz, |f|² - r², r²
  const float* fx = nullptr;
  const float* fy = nullptr;
  const float* fz = nullptr;
  const float* f2 = nullptr;
  const float* disc_bound = nullptr;
  const double* precise = nullptr;
};

/// Owns what a SharedOriginSpheres points at.
struct SharedOriginStorage {
  std::vector<float> floats;
  std::vector<double> doubles;
};

struct SceneView;
/// One sphere's shared-origin constants (a row entry of each float row, and
/// the 5 precise doubles unless `precise` is null), exactly as the kernels
/// compute them. Internal linkage: every unit, baseline or ISA, gets its own
/// copy, so the linker cannot hand an AVX-compiled one to the scalar path.
static inline void shared_origin_sphere(const float origin[3], float cx, float cy, float cz, float radius,
                                        float radius2, float* fx, float* fy, float* fz, float* f2, float* disc_bound,
                                        double* precise) {
  // f exactly as the kernels compute it (one float subtraction per component).
  *fx = origin[0] - cx;
  *fy = origin[1] - cy;
  *fz = origin[2] - cz;
  // |f|² as dot() computes it in the kernels: three products, summed left
  // to right, no fused operation (the build has -ffp-contract=off).
  *f2 = *fx * *fx + *fy * *fy + *fz * *fz;
  const double d2 = double(*fx) * *fx + double(*fy) * *fy + double(*fz) * *fz;
  const double r2 = double(radius2);
  // Slack of 2^-18 (|f|² + r²) + 2^-100: far above the float errors of the
  // exact test, as in StableMethod's own filter; beyond |f|² = 2^100 (where
  // float products could overflow) disc_bound = inf, so the filter never rejects.
  *disc_bound = d2 < 0x1p100 ? float(r2 - d2 + (d2 + std::fabs(r2)) * 0x1p-18 + 0x1p-100)
                    : std::numeric_limits<float>::infinity();
  if (precise == nullptr) return;
  // PreciseMethod's per-lane steps, once: f = o - c in double from the
  // floats, then |f|² - r² and r², products summed left to right.
  precise[0] = double(origin[0]) - double(cx);
  precise[1] = double(origin[1]) - double(cy);
  precise[2] = double(origin[2]) - double(cz);
  const double r = double(radius);
  precise[3] = (precise[0] * precise[0] + precise[1] * precise[1] + precise[2] * precise[2]) - r * r;
  precise[4] = r * r;
}

/// Fills `storage` with the scene's spheres seen from `origin` and points
/// `out` at it; the doubles only for the method that reads them (precise).
/// Throws std::bad_alloc when the storage cannot be allocated.
void fill_shared_origin(const SceneView& scene, const float origin[3], Method method, SharedOriginStorage& storage,
                        SharedOriginSpheres* out);

}  // namespace raypack::detail
