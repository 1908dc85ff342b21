// The agreement check every benchmark passes before it reports a number: a
// path's image against raypack's image of the same scene.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace raypack::bench {

/// A rendered frame: linear RGB floats row by row from the top, and which
/// pixels' primary rays hit a sphere (empty where the path cannot say).
struct Image {
  uint32_t width = 0, height = 0;
  std::vector<float> rgb;
  std::vector<uint8_t> hit;
  std::size_t hit_count() const;
};

/// Rays one frame cast.
struct FrameStats {
  uint64_t primary_rays = 0, shadow_rays = 0;
};

/// Tolerances, stated once. A pixel differs when a channel is off by more
/// than kAbsTolerance + kRelTolerance * |reference|; shadow-ray origins and
/// silhouettes legitimately differ between designs (offset rules, rounding),
/// so up to kMaxDifferingFraction of the pixels may differ. Hit counts may
/// differ by kMaxHitFraction of the pixels (tangent rays), at least 1 ray.
inline constexpr float kAbsTolerance = 2e-3f;
inline constexpr float kRelTolerance = 1e-2f;
inline constexpr double kMaxDifferingFraction = 2e-3;
inline constexpr double kMaxHitFraction = 1e-4;

struct CheckResult {
  bool ok = false;
  std::string message;  ///< what was compared and, on failure, by how much it failed
};

CheckResult compare_images(const Image& reference, const Image& image);
/// Per-ray flags (hit or occluded): at most kMaxHitFraction of them may disagree.
CheckResult compare_flags(const std::vector<uint8_t>& reference, const std::vector<uint8_t>& flags);

/// RAYPACK_BENCH_PERTURB=<path>[:hits] makes that path's image wrong on
/// purpose ("textbook", "embree", "raypack"), to prove the check aborts it:
/// plain scales every pixel by 1.05, ":block" brightens a 64x64 block (0.52%
/// of the pixels), ":hits" drops the scene's first sphere.
bool perturb_pixels(const std::string& path);
bool perturb_hits(const std::string& path);
void apply_pixel_perturbation(const std::string& path, Image* image);

}  // namespace raypack::bench
