// Finds the huge spheres (huge.hpp) from the radii alone.
#include "huge.hpp"

#include <algorithm>

namespace raypack::detail {

float typical_radius(std::size_t count, const float* radius) {
  if (count == 0) return 0.f;
  std::vector<float> sorted(radius, radius + count);
  const std::size_t rank = std::size_t(double(count - 1) * kTypicalShare);
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(rank), sorted.end());
  return sorted[rank];
}

std::vector<uint32_t> find_huge_spheres(std::size_t count, const float* radius) {
  std::vector<uint32_t> huge;
  if (count < 2) return huge;
  const float limit = typical_radius(count, radius) * kHugeFactor;
  for (std::size_t i = 0; i < count; ++i) {
    if (radius[i] > limit) {
      if (huge.size() == kMaxHuge) return {};
      huge.push_back(uint32_t(i));
    }
  }
  return huge;
}

}  // namespace raypack::detail
