// The scalar lane helpers the kernels use instead of libm or xsimd where
// those differ between paths (kernel/src/lanes.hpp, float_bits.hpp): next_up
// and float_next_down must give std::nextafter's bits, negate must flip the
// sign bit of zeros too, min_where and max_where must pass over lanes
// outside their mask and over NaNs.
// (The batch forms are checked through the cross-ISA tests: a wrong one makes
// the AVX2 or AVX-512 results differ from the scalar path's. For min_where
// and max_where that holds when they bound too little, which drops shadow
// casters; bounding too much only costs time.)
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

// step(v) must equal std::nextafter(v, towards) bit for bit on the special
// values and on 100,000 random bit patterns; NaN stays NaN.
void expect_step_matches_nextafter(float (*step)(float), float towards) {
  const float inf = std::numeric_limits<float>::infinity();
  const float special[] = {0.f, -0.f, 1.f, -1.f, -4.f, FLT_MAX, -FLT_MAX, inf, -inf, FLT_MIN, -FLT_MIN,
                           std::numeric_limits<float>::denorm_min(), -std::numeric_limits<float>::denorm_min(),
                           1e-40f, -1e-40f, 3.5f, -27.712812f};
  for (float v : special) EXPECT_EQ(bits(step(v)), bits(std::nextafter(v, towards))) << v;
  EXPECT_TRUE(std::isnan(step(std::numeric_limits<float>::quiet_NaN())));
  uint32_t x = 12345u;
  for (int i = 0; i < 100000; ++i) {
    x = x * 1664525u + 1013904223u;
    float v;
    std::memcpy(&v, &x, sizeof v);
    if (std::isnan(v)) continue;
    ASSERT_EQ(bits(step(v)), bits(std::nextafter(v, towards))) << v;
  }
}

TEST(LaneHelpers, NextUpMatchesNextafter) {
  expect_step_matches_nextafter([](float v) { return raypack::lane_helpers_test::next_up(v); },
                                std::numeric_limits<float>::infinity());
}

// float_bits.hpp's step down (the BVH build's outward rounding of c - r).
TEST(LaneHelpers, NextDownMatchesNextafter) {
  expect_step_matches_nextafter(raypack::detail::float_next_down, -std::numeric_limits<float>::infinity());
}

TEST(LaneHelpers, NegateFlipsTheSignOfZero) {
  EXPECT_EQ(bits(raypack::lane_helpers_test::negate(0.f)), bits(-0.f));
  EXPECT_EQ(bits(raypack::lane_helpers_test::negate(-0.f)), bits(0.f));
  EXPECT_EQ(raypack::lane_helpers_test::negate(2.5f), -2.5f);
}

// A tile's origin box (shadow/tile_casters.hpp) grows by these: a lane
// outside the mask, or a NaN point, leaves the bound as it was.
TEST(LaneHelpers, MinAndMaxWherePassOverMaskedLanesAndNaN) {
  using raypack::lane_helpers_test::max_where;
  using raypack::lane_helpers_test::min_where;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(min_where(2.f, true, -3.f), -3.f);
  EXPECT_EQ(min_where(2.f, true, 5.f), 2.f);
  EXPECT_EQ(min_where(2.f, false, -3.f), 2.f);
  EXPECT_EQ(min_where(2.f, true, nan), 2.f);
  EXPECT_EQ(max_where(2.f, true, 5.f), 5.f);
  EXPECT_EQ(max_where(2.f, true, -3.f), 2.f);
  EXPECT_EQ(max_where(2.f, false, 5.f), 2.f);
  EXPECT_EQ(max_where(2.f, true, nan), 2.f);
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(min_where(inf, true, 1e30f), 1e30f);  // an empty bound takes the first point
  EXPECT_EQ(max_where(-inf, true, -1e30f), -1e30f);
}

}  // namespace
