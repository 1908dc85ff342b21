// The quad reference itself, on rays whose answers are known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "quad_sphere.hpp"

namespace raypack::reference {
namespace {

RefRay ray(float ox, float oy, float oz, float dx, float dy, float dz) {
  return {{ox, oy, oz}, {dx, dy, dz}, 0.f, HUGE_VALF};
}

TEST(ReferenceQuad, FloatUlp) {
  EXPECT_EQ(float_ulp(1.0), std::ldexp(1.0, -23));
  EXPECT_EQ(float_ulp(1.5), std::ldexp(1.0, -23));
  EXPECT_EQ(float_ulp(0.75), std::ldexp(1.0, -24));
  EXPECT_EQ(float_ulp(-4096.0), std::ldexp(1.0, -11));
  EXPECT_EQ(float_ulp(0.0), std::ldexp(1.0, -149));
}

TEST(ReferenceQuad, HeadOnHitIsExact) {
  const RefSphere s = {{0.f, 0.f, -10.f}, 2.f};
  const RefSphereHit h = ref_ray_sphere(ray(0, 0, 0, 0, 0, -1), s);
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.t, 8.0);
  EXPECT_EQ(h.normal[2], 1.0);
  EXPECT_EQ(h.margin, -2.0);
  EXPECT_FALSE(h.origin_inside);
}

TEST(ReferenceQuad, InsideTakesTheFarRoot) {
  const RefSphere s = {{0.f, 0.f, 0.f}, 5.f};
  const RefSphereHit h = ref_ray_sphere(ray(0, 0, 0, 0, 1, 0), s);
  ASSERT_TRUE(h.hit);
  EXPECT_TRUE(h.origin_inside);
  EXPECT_EQ(h.t, 5.0);
  EXPECT_EQ(h.normal[1], 1.0);
}

TEST(ReferenceQuad, ExactTangencyIsAHitAndUndecidable) {
  // The ray x = 2 grazes the sphere of radius 2 centred on the z axis: margin 0.
  const RefSphere s = {{0.f, 0.f, -10.f}, 2.f};
  const RefSphereHit h = ref_ray_sphere(ray(2, 0, 0, 0, 0, -1), s);
  EXPECT_TRUE(h.hit);
  EXPECT_EQ(h.margin, 0.0);
  EXPECT_EQ(h.t, 10.0);
  EXPECT_GT(h.band, 0.0);
  const RefNearest n = ref_nearest(ray(2, 0, 0, 0, 0, -1), &s, 1);
  EXPECT_TRUE(n.undecidable);
}

TEST(ReferenceQuad, OneUlpOutsideIsAMissTheBandCannotDecide) {
  const RefSphere s = {{0.f, 0.f, -10.f}, 2.f};
  const float x = std::nextafter(2.f, 3.f);
  const RefSphereHit h = ref_ray_sphere(ray(x, 0, 0, 0, 0, -1), s);
  EXPECT_FALSE(h.hit);
  EXPECT_DOUBLE_EQ(h.margin, double(x) - 2.0);
  EXPECT_LE(std::fabs(h.margin), h.band);
}

TEST(ReferenceQuad, BandGrowsWithDistanceAlongATiltedRay) {
  // The direction's half-ulp sideways error grows with the distance to the foot point.
  const float d = float(1.0 / std::sqrt(2.0));
  // Centres 0.3·sqrt(2) off the ray, sideways in the plane where d's components have ulps.
  const RefSphere near_sphere = {{7.3f, 0.f, -6.7f}, 1.f};
  const RefSphere far_sphere = {{7000.3f, 0.f, -6999.7f}, 1.f};
  const RefSphereHit a = ref_ray_sphere(ray(0, 0, 0, d, 0, -d), near_sphere);
  const RefSphereHit b = ref_ray_sphere(ray(0, 0, 0, d, 0, -d), far_sphere);
  EXPECT_GT(b.band, 100 * a.band);
}

TEST(ReferenceQuad, NearestSkipsTheGivenSphereAndOrdersByT) {
  const RefSphere s[2] = {{{0.f, 0.f, -10.f}, 1.f}, {{0.f, 0.f, -20.f}, 1.f}};
  const RefNearest both = ref_nearest(ray(0, 0, 0, 0, 0, -1), s, 2);
  EXPECT_EQ(both.sphere, 0);
  EXPECT_EQ(both.t, 9.0);
  const RefNearest second = ref_nearest(ray(0, 0, 0, 0, 0, -1), s, 2, 0);
  EXPECT_EQ(second.sphere, 1);
  EXPECT_EQ(second.t, 19.0);
}

TEST(ReferenceQuad, IdealShadowFromTheExactHitPoint) {
  // Hit the left sphere at (-1.5, 0, sqrt(3)/2); towards +x the ray meets the right one at x = 1.5.
  const RefSphere s[2] = {{{-2.f, 0.f, 0.f}, 1.f}, {{2.f, 0.f, 0.f}, 1.f}};
  const float towards_right[3] = {1.f, 0.f, 0.f}, up[3] = {0.f, 1.f, 0.f};
  const RefRay primary = ray(-1.5f, 0, 10, 0, 0, -1);
  const RefNearest blocked = ref_ideal_shadow(primary, s, 2, 0, towards_right);
  EXPECT_EQ(blocked.sphere, 1);
  EXPECT_FALSE(blocked.undecidable);
  EXPECT_NEAR(blocked.t, 3.0, 1e-12);
  const RefNearest clear = ref_ideal_shadow(primary, s, 2, 0, up);
  EXPECT_EQ(clear.sphere, -1);
}

}  // namespace
}  // namespace raypack::reference
