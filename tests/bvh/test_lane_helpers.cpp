// The scalar lane helpers the kernels use instead of libm or xsimd where
// those differ between paths (kernel/src/lanes.hpp): next_up must give
// std::nextafter(v, +inf)'s bits, negate must flip the sign bit of zeros too.
// (The batch forms are checked through the cross-ISA tests: a wrong one makes
// the AVX2 or AVX-512 results differ from the scalar path's.)
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#define RAYPACK_ISA lane_helpers_test
#include "lanes.hpp"

namespace {

uint32_t bits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

TEST(LaneHelpers, NextUpMatchesNextafter) {
  const float inf = std::numeric_limits<float>::infinity();
  const float special[] = {0.f, -0.f, 1.f, -1.f, -4.f, FLT_MAX, -FLT_MAX, inf, -inf, FLT_MIN, -FLT_MIN,
                           std::numeric_limits<float>::denorm_min(), -std::numeric_limits<float>::denorm_min(),
                           1e-40f, -1e-40f, 3.5f, -27.712812f};
  for (float v : special)
    EXPECT_EQ(bits(raypack::lane_helpers_test::next_up(v)), bits(std::nextafter(v, inf))) << v;
  EXPECT_TRUE(std::isnan(raypack::lane_helpers_test::next_up(std::numeric_limits<float>::quiet_NaN())));
  uint32_t x = 12345u;
  for (int i = 0; i < 100000; ++i) {
    x = x * 1664525u + 1013904223u;
    float v;
    std::memcpy(&v, &x, sizeof v);
    if (std::isnan(v)) continue;
    ASSERT_EQ(bits(raypack::lane_helpers_test::next_up(v)), bits(std::nextafter(v, inf))) << v;
  }
}

TEST(LaneHelpers, NegateFlipsTheSignOfZero) {
  EXPECT_EQ(bits(raypack::lane_helpers_test::negate(0.f)), bits(-0.f));
  EXPECT_EQ(bits(raypack::lane_helpers_test::negate(-0.f)), bits(0.f));
  EXPECT_EQ(raypack::lane_helpers_test::negate(2.5f), -2.5f);
}

}  // namespace
