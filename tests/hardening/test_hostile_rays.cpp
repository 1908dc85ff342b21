// Hostile numbers in caller rays: rejected at the API boundary with a message
// naming the field and index, or traced to a defined result (a miss or a right
// hit) that is the same bit for bit on every path.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>

#include "hardening_support.hpp"

namespace raypack::testing {
namespace {

struct BadRay {
  const char* name;
  RefRay ray;
  const char* message;  ///< must appear in the error
};

// Ray 0 of each stream is a good one; the bad ray is at index 1, so the
// message must name index 1.
const BadRay kBadRays[] = {
    {"nan_origin", ray(kNaN, 0, 0, 0, 0, -1), "rays.org_x[1]"},
    {"inf_origin", ray(0, kInf, 0, 0, 0, -1), "rays.org_y[1]"},
    {"neg_inf_origin", ray(0, 0, -kInf, 0, 0, -1), "rays.org_z[1]"},
    {"nan_direction", ray(0, 0, 0, kNaN, 0, -1), "rays.dir_x[1]"},
    {"inf_direction", ray(0, 0, 0, 0, kInf, -1), "rays.dir_y[1]"},
    {"nan_tnear", ray(0, 0, 0, 0, 0, -1, kNaN, kInf), "rays.tnear[1]"},
    {"nan_tfar", ray(0, 0, 0, 0, 0, -1, 0, kNaN), "rays.tfar[1]"},
    {"zero_direction", ray(0, 0, 0, 0, 0, 0), "direction 1"},
    {"tiny_direction_1e-20", ray(0, 0, 0, 0, 0, -1e-20f), "direction 1"},
    {"denormal_direction", ray(0, 0, 0, 1e-40f, 0, 0), "direction 1"},
    {"huge_direction_1e20", ray(0, 0, 0, 0, 0, -1e20f), "direction 1"},
    {"max_float_direction", ray(0, 0, 0, FLT_MAX, FLT_MAX, FLT_MAX), "direction 1"},
};

class BadRayTest : public ::testing::TestWithParam<Isa> {};

TEST_P(BadRayTest, RejectedWithFieldAndIndexAndNothingWritten) {
  const Isa isa = GetParam();
  RAYPACK_SKIP_IF_UNSUPPORTED(isa);
  Scene scene;
  build_scene({sphere(0, 0, -5, 1)}, &scene);
  for (const BadRay& bad : kBadRays) {
    SCOPED_TRACE(bad.name);
    Rays rays;
    rays.add(ray(0, 0, 0, 0, 0, -1));
    rays.add(bad.ray);
    for (Method m : kMethods) {
      float t[2] = {-7.f, -7.f};
      int32_t id[2] = {-7, -7};
      const Status a = intersect(scene, isa, m, 2, rays.view(), HitStream{t, id});
      EXPECT_EQ(a.code, StatusCode::InvalidArgument);
      EXPECT_NE(a.message.find(bad.message), std::string::npos) << a.message;
      EXPECT_NE(a.message.find("intersect"), std::string::npos) << a.message;
      EXPECT_EQ(t[0], -7.f) << "a rejected call wrote hits";
      EXPECT_EQ(id[0], -7) << "a rejected call wrote hits";
      uint8_t occ[2] = {0xAB, 0xAB};
      const Status b = occluded(scene, isa, m, 2, rays.view(), occ);
      EXPECT_EQ(b.code, StatusCode::InvalidArgument);
      EXPECT_NE(b.message.find(bad.message), std::string::npos) << b.message;
      EXPECT_EQ(occ[0], 0xAB) << "a rejected call wrote flags";
    }
  }
}

TEST_P(BadRayTest, NullPointersAndBadEnumsRejected) {
  const Isa isa = GetParam();
  RAYPACK_SKIP_IF_UNSUPPORTED(isa);
  Scene scene;
  build_scene({sphere(0, 0, -5, 1)}, &scene);
  Rays rays;
  rays.add(ray(0, 0, 0, 0, 0, -1));
  float t = 0, nx = 0;
  int32_t id = 0;
  const char* fields[] = {"org_x", "org_y", "org_z", "dir_x", "dir_y", "dir_z", "tnear", "tfar"};
  for (int k = 0; k < 8; ++k) {
    RayStream v = rays.view();
    const float** slot[] = {&v.org_x, &v.org_y, &v.org_z, &v.dir_x, &v.dir_y, &v.dir_z, &v.tnear, &v.tfar};
    *slot[k] = nullptr;
    const Status s = intersect(scene, isa, Method::Stable, 1, v, HitStream{&t, &id});
    EXPECT_EQ(s.code, StatusCode::InvalidArgument);
    EXPECT_NE(s.message.find(std::string("rays.") + fields[k]), std::string::npos) << s.message;
    // Even with count 0 a null array is a caller mistake worth reporting.
    EXPECT_EQ(intersect(scene, isa, Method::Stable, 0, v, HitStream{&t, &id}).code, StatusCode::InvalidArgument);
  }
  EXPECT_NE(intersect(scene, isa, Method::Stable, 1, rays.view(), HitStream{nullptr, &id}).message.find("hits.t"),
            std::string::npos);
  EXPECT_NE(intersect(scene, isa, Method::Stable, 1, rays.view(), HitStream{&t, nullptr}).message.find("hits.sphere"),
            std::string::npos);
  EXPECT_NE(intersect(scene, isa, Method::Stable, 1, rays.view(), HitStream{&t, &id, &nx, nullptr, nullptr})
                .message.find("ng_x"),
            std::string::npos);
  EXPECT_NE(occluded(scene, isa, Method::Stable, 1, rays.view(), nullptr).message.find("occluded is null"),
            std::string::npos);
  const Status m = intersect(scene, isa, Method(7), 1, rays.view(), HitStream{&t, &id});
  EXPECT_EQ(m.code, StatusCode::InvalidArgument);
  EXPECT_NE(m.message.find("method 7"), std::string::npos) << m.message;
  const Status i = intersect(scene, Isa(9), Method::Stable, 1, rays.view(), HitStream{&t, &id});
  EXPECT_NE(i.code, StatusCode::Ok);
  Scene open;
  EXPECT_EQ(intersect(open, isa, Method::Stable, 1, rays.view(), HitStream{&t, &id}).code, StatusCode::NotCommitted);
}

INSTANTIATE_TEST_SUITE_P(Paths, BadRayTest, ::testing::ValuesIn(kAllIsas),
                         IsaName());

/// Rays the API must either trace to a defined result (the same bits on every
/// path, a miss or a right hit) or, for magnitudes where float squares
/// overflow or underflow, may reject with the field and index named.
struct HostileRay {
  const char* name;
  RefRay ray;
  bool miss_allowed;  ///< the reference hit is not robust enough to demand it
  bool may_reject;    ///< out of the range where float squares stay normal
};

const std::vector<RefSphere> kTarget = {sphere(0, 0, -5, 1), sphere(0.5f, 0, -9, 2)};

const HostileRay kHostileRays[] = {
    {"plain", ray(0, 0, 0, 0, 0, -1), false, false},
    {"tnear_greater_than_tfar", ray(0, 0, 0, 0, 0, -1, 10, 1), false, false},
    // Scaled by |d| = 0.5, tnear = 2^-149 rounds to 0 = tfar: the empty range
    // must stay empty (a fuzzed stream got a hit at t = 0 < tnear from a ray
    // starting on a sphere).
    {"empty_range_denormal_tnear_over_zero", ray(0, 0, -4, 0, 0, 0.5f, 1e-45f, 0), false, false},
    {"empty_range_denormal_tnear_inward", ray(0, 0, -4, 0, 0, -0.5f, 1e-45f, 0), false, false},
    {"tnear_equals_tfar_at_hit", ray(0, 0, 0, 0, 0, -1, 4, 4), true, false},
    {"tnear_equals_tfar_no_hit", ray(0, 0, 0, 0, 0, -1, 4.5f, 4.5f), false, false},
    {"tnear_minus_inf", ray(0, 0, 0, 0, 0, -1, -kInf, kInf), false, false},
    {"tnear_plus_inf", ray(0, 0, 0, 0, 0, -1, kInf, kInf), false, false},
    {"tfar_minus_inf", ray(0, 0, 0, 0, 0, -1, -kInf, -kInf), false, false},
    {"tnear_huge_tfar_huge", ray(0, 0, 0, 0, 0, -1, 3e38f, FLT_MAX), false, false},
    {"negative_range_behind", ray(0, 0, -20, 0, 0, 1, -100, -1), false, false},
    // tfar is inclusive for negative t too (a fuzzed stream caught SIMD paths
    // that moved a negative tfar down instead of up); every value here is exact.
    {"negative_range_ending_at_hit", ray(0, 0, 0, 0, 0, 1, -5, -4), false, false},
    {"negative_tnear_equals_tfar_at_hit", ray(0, 0, 0, 0, 0, 1, -4, -4), false, false},
    {"tfar_before_sphere", ray(0, 0, 0, 0, 0, -1, 0, 3.9f), false, false},
    {"tnear_inside_sphere", ray(0, 0, 0, 0, 0, -1, 5, kInf), false, false},
    {"origin_inside_sphere", ray(0, 0, -5, 0, 0, -1), false, false},
    {"origin_at_centre_sideways", ray(0, 0, -5, 1, 1, 0), false, false},
    {"origin_on_surface_outward", ray(0, 0, -4, 0, 0, 1), true, false},
    {"origin_on_surface_inward", ray(0, 0, -4, 0, 0, -1), true, false},
    // disc = b = 0 exactly: the root is -(0 + 0); AVX-512 once gave t = +0, the others -0.
    {"origin_on_surface_tangent", ray(0, 0, -4, 1, 0, 0), true, false},
    {"direction_length_3", ray(0, 0, 0, 0, 0, -3), false, false},
    {"direction_length_1e-17", ray(0, 0, 0, 0, 0, -1e-17f), false, false},
    {"direction_length_1e17", ray(0, 0, 0, 0, 0, -1e17f), false, false},
    {"direction_length_1e17_tfar_1", ray(0, 0, 0, 0, 0, -1e17f, 0, 1), false, false},
    {"direction_denormal_components", ray(0, 0, 0, 1e-40f, -1e-40f, -1), false, false},
    {"direction_mixed_scales", ray(0, 0, 0, 1e-17f, 0, -1e-17f), false, false},
    {"origin_denormal", ray(1e-40f, -1e-40f, 1e-42f, 0, 0, -1), false, false},
    {"tangent_ray", ray(1, 0, 0, 0, 0, -1), true, false},
    {"just_outside_tangent", ray(std::nextafter(1.f, 2.f), 0, 0, 0, 0, -1), true, false},
    {"away_from_spheres", ray(0, 0, 0, 0, 0, 1), false, false},
    {"origin_far_1e15", ray(0, 0, 1e15f, 0, 0, -1), true, false},
    {"origin_far_1e19", ray(0, 0, 1e19f, 0, 0, -1), true, true},
    {"origin_far_3e38_towards", ray(0, 0, 3e38f, 0, 0, -1), true, true},
    {"origin_far_3e38_away", ray(0, 0, 3e38f, 0, 0, 1), false, true},
    {"origin_far_sideways", ray(-3e38f, 0, -5, 1, 0, 0), true, true},
};

// Each hostile ray sits at index 3 of a stream of ordinary rays: a packet
// holds its neighbours too, and they must not change its result (or it theirs).
constexpr std::size_t kSlot = 3;

Rays stream_with(const RefRay& hostile) {
  Rays rays;
  const RefRay ordinary[] = {ray(0, 0, 0, 0, 0, -1), ray(0.2f, 0.1f, 0, 0, 0, -1), ray(0, 0, 3, 0.05f, 0, -1),
                              ray(0, 0, 0, 0, 0, -1), ray(-1, 0, -9, 1, 0, 0), ray(0, 3, -9, 0, -1, 0)};
  for (std::size_t i = 0; i < 6; ++i) rays.add(i == kSlot ? hostile : ordinary[i]);
  return rays;
}

class HostileRayTest : public ::testing::TestWithParam<Method> {};

TEST_P(HostileRayTest, DefinedOnEveryPathOrRejected) {
  const Method method = GetParam();
  Scene scene;
  build_scene(kTarget, &scene);
  for (const HostileRay& h : kHostileRays) {
    SCOPED_TRACE(h.name);
    const Rays rays = stream_with(h.ray);
    // Rejection must name the ray and happen on every path alike.
    std::vector<float> t(rays.size());
    std::vector<int32_t> id(rays.size());
    const Status first = intersect(scene, Isa::Scalar, method, rays.size(), rays.view(), HitStream{t.data(), id.data()});
    if (!first.ok()) {
      EXPECT_TRUE(h.may_reject) << "rejected: " << first.message;
      EXPECT_EQ(first.code, StatusCode::InvalidArgument);
      EXPECT_NE(first.message.find(std::to_string(kSlot)), std::string::npos) << first.message;
      for (Isa isa : supported_isas())
        EXPECT_EQ(intersect(scene, isa, method, rays.size(), rays.view(), HitStream{t.data(), id.data()}).code,
                  first.code);
      continue;
    }
    const Traced scalar = trace_both_accels(scene, Isa::Scalar, method, rays);
    for (Isa isa : supported_isas()) {
      const Traced got = isa == Isa::Scalar ? scalar : trace_both_accels(scene, isa, method, rays);
      EXPECT_TRUE(same_bits(got, scalar)) << isa_name(isa) << " differs from scalar: sphere " << got.sphere[kSlot]
                                          << " t " << got.t[kSlot] << " vs sphere " << scalar.sphere[kSlot] << " t "
                                          << scalar.t[kSlot];
      // The naive and geometric methods are kept to show where float formulas
      // fail (docs/accuracy.md); the robust two must be right.
      if (method != Method::Stable && method != Method::Precise) continue;
      for (std::size_t i = 0; i < rays.size(); ++i)
        EXPECT_EQ(judge(got, i, rays.at(i), kTarget, i == kSlot && h.miss_allowed), "")
            << isa_name(isa) << " ray " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, HostileRayTest, ::testing::ValuesIn(kMethods),
                         [](const ::testing::TestParamInfo<Method>& p) { return std::string(method_name(p.param)); });

TEST(HostileRays, GrazingRayFromAHairInsideAFarSphereLeavesItAtTheRightT) {
  // Found by fuzzing: the centre's x is 1.3e-19, so o - c = 100 - 1.3e-19
  // rounds to 100 even in double and the double roots are 0 / 0 (f·d = 0,
  // |f|² - r² = 0); the quad sign tests rightly take the far root, about
  // 1e-8 along, which precise must then give correctly rounded, not NaN.
  const std::vector<RefSphere> spheres = {sphere(0x1.363636p-63f, 100, 100, 100)};
  Scene scene;
  build_scene(spheres, &scene);
  Rays rays;
  rays.add(ray(100, 100, 100, 0, 0, 0.5f, 0x1p-149f, 100));
  const reference::RefNearest ref = reference::ref_nearest(rays.at(0), spheres.data(), spheres.size());
  ASSERT_EQ(ref.sphere, 0);
  ASSERT_GT(ref.t, 1e-8);
  for (Method method : kMethods) {
    SCOPED_TRACE(method_name(method));
    const Traced scalar = trace_both_accels(scene, Isa::Scalar, method, rays);
    for (Isa isa : supported_isas()) {
      const Traced got = isa == Isa::Scalar ? scalar : trace_both_accels(scene, isa, method, rays);
      EXPECT_TRUE(same_bits(got, scalar)) << isa_name(isa);
      EXPECT_TRUE(std::isfinite(got.t[0])) << isa_name(isa) << " t " << got.t[0];
      if (method != Method::Precise) continue;
      EXPECT_EQ(judge(got, 0, rays.at(0), spheres, false), "") << isa_name(isa);
      // Correctly rounded: within half an ulp of the exact root.
      const double half_ulp = 0.5 * (double(std::nextafter(got.t[0], kInf)) - double(got.t[0]));
      EXPECT_LE(std::fabs(double(got.t[0]) - ref.t), half_ulp * (1 + 1e-6)) << isa_name(isa) << " t " << got.t[0];
    }
  }
}

}  // namespace
}  // namespace raypack::testing
