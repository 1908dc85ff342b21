// Runs one method on one ISA over one accuracy case through the public API and
// judges every answer against the __float128 reference.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "cases.hpp"
#include "raypack/raypack.hpp"

namespace raypack::accuracy {

/// Median, 99th percentile and maximum of a sample (zeros when empty).
struct Spread {
  double median = 0.0, p99 = 0.0, max = 0.0;
};
Spread spread_of(std::vector<double> sample);

/// The reference answer for each primary ray of a case (method- and ISA-independent).
using CaseReference = std::vector<reference::RefNearest>;
CaseReference reference_for(const AccuracyCase& c);

struct CaseResult {
  std::string case_name, group;
  Directions directions = Directions::Unit;
  double distance_ratio = 0.0;
  bool near_surface = false;
  Method method = Method::Stable;
  Isa isa = Isa::Scalar;

  // Primary rays. Rays the inputs cannot decide (reference band) are counted
  // apart and judged in nothing else.
  std::size_t rays = 0, reference_hits = 0, undecidable = 0;
  std::size_t false_hits = 0;        ///< hit where the reference misses, or a nearer sphere than the reference's
  std::size_t false_misses = 0;      ///< miss where the reference hits
  std::size_t missed_near_hits = 0;  ///< a farther surface reported while a nearer one is hit (gap swallowed)
  /// Largest distance from the silhouette, in band widths, of a misclassified ray (0: none).
  double worst_misclassified_bands = 0.0;
  std::vector<double> t_ulps;       ///< |t - t_ref| / ulp(t_ref), same sphere, decidable rays
  std::vector<double> t_rel;        ///< |t - t_ref| / t_ref
  /// |t - t_ref| / (ulp(t_ref)/2 + t_band): t error against what the float
  /// inputs themselves determine (about 1 for a backward-stable method).
  std::vector<double> t_cond;
  std::vector<double> normal_rad;   ///< angle between the kernel's and the reference's normal
  std::vector<double> normal_cond;  ///< normal_rad / (2^-24 + normal_band): as t_cond, for the normal

  // Occlusion rays built from the kernel's own hits as the renderer builds them.
  std::size_t shadow_rays = 0, shadow_undecidable = 0;
  std::size_t reference_blocked = 0;   ///< rays another sphere blocks, per the reference
  std::size_t self_intersections = 0;  ///< the ray's own sphere blocks it (acne)
  std::size_t origin_inside = 0;       ///< ...of which the offset origin lies inside its sphere
  std::size_t false_occlusions = 0;    ///< blocked where the reference from the same origin is clear
  std::size_t missed_occlusions = 0;   ///< clear where the reference from the same origin is blocked
  std::size_t gaps_swallowed = 0;      ///< clear, yet the exact hit point's ray is blocked by another sphere

  /// FNV-1a over every answer's bits (t, ids, normals, occlusion flags): equal
  /// hashes across ISAs mean bit-identical answers.
  uint64_t answer_hash = 0;
  double seconds = 0.0;
};

/// Measures `method` on `isa`; false with `error` set if the API refuses.
bool measure_case(const AccuracyCase& c, const CaseReference& ref, Method method, Isa isa, CaseResult* out,
                  std::string* error);

/// The occlusion-ray origin raypack's renderer uses (kernel/src/shade.hpp,
/// occlusion_origin), replicated operation for operation in float: the hit
/// point reprojected onto the sphere as C + r·N, moved along N by pbrt-v4's
/// rounding-error bound (kernel/src/float_bits.hpp's rounding_gamma). The
/// public API does not expose it, and occlusion_origin itself is per-ISA lane
/// code (namespace RAYPACK_ISA, xsimd lanes, the shading headers), which a
/// baseline tool unit must not instantiate.
void shadow_origin(const RefSphere& s, const float n[3], float out[3]);

}  // namespace raypack::accuracy
