// Hostile numbers in scenes: bad spheres, lights and backgrounds rejected with
// the index and field named (and the scene left as it was); extreme but valid
// radii and centres traced to a miss or a right hit, the same on every path.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>

#include "hardening_support.hpp"

namespace raypack::testing {
namespace {

struct BadSphere {
  const char* name;
  float cx, cy, cz, radius, albedo_g;
  const char* message;
};

// The bad sphere is the fourth of a batch added after one good sphere: index 4.
const BadSphere kBadSpheres[] = {
    {"nan_centre", kNaN, 0, 0, 1, 0.5f, "sphere 4: cx"},
    {"inf_centre", 0, kInf, 0, 1, 0.5f, "sphere 4: cy"},
    {"neg_inf_centre", 0, 0, -kInf, 1, 0.5f, "sphere 4: cz"},
    {"zero_radius", 0, 0, 0, 0.f, 0.5f, "sphere 4: radius"},
    {"negative_zero_radius", 0, 0, 0, -0.f, 0.5f, "sphere 4: radius"},
    {"negative_radius", 0, 0, 0, -1.f, 0.5f, "sphere 4: radius"},
    {"nan_radius", 0, 0, 0, kNaN, 0.5f, "sphere 4: radius"},
    {"inf_radius", 0, 0, 0, kInf, 0.5f, "sphere 4: radius"},
    {"nan_albedo", 0, 0, 0, 1, kNaN, "sphere 4: albedo[1]"},
    {"negative_albedo", 0, 0, 0, 1, -0.1f, "sphere 4: albedo[1]"},
    {"inf_albedo", 0, 0, 0, 1, kInf, "sphere 4: albedo[1]"},
};

TEST(HostileScene, BadSphereRejectedByIndexAndFieldAndNothingAdded) {
  for (const BadSphere& bad : kBadSpheres) {
    SCOPED_TRACE(bad.name);
    Scene scene;
    ASSERT_TRUE(scene.add_sphere(Sphere{}).ok());
    const float cx[] = {1, 2, 3, bad.cx}, cy[] = {0, 0, 0, bad.cy}, cz[] = {0, 0, 0, bad.cz};
    const float r[] = {1, 1, 1, bad.radius}, ag[] = {0.2f, 0.2f, 0.2f, bad.albedo_g};
    const float ar[] = {0.2f, 0.2f, 0.2f, 0.2f};
    const Status s = scene.add_spheres(4, cx, cy, cz, r, ar, ag, ar);
    EXPECT_EQ(s.code, StatusCode::InvalidArgument);
    EXPECT_NE(s.message.find(bad.message), std::string::npos) << s.message;
    EXPECT_EQ(scene.sphere_count(), 1u) << "a rejected batch must add nothing";
  }
}

TEST(HostileScene, NullArraysBadLightsAndBackgroundRejected) {
  Scene scene;
  const float v[] = {1.f};
  EXPECT_NE(scene.add_spheres(1, v, v, v, nullptr).message.find("radius is null"), std::string::npos);
  EXPECT_NE(scene.add_spheres(1, nullptr, v, v, v).message.find("cx is null"), std::string::npos);
  EXPECT_TRUE(scene.add_spheres(0, nullptr, nullptr, nullptr, nullptr).ok()) << "count 0 reads nothing";
  struct BadLight {
    DistantLight light;
    const char* message;
  };
  DistantLight zero, nan_dir, neg_color, inf_intensity, tiny;
  zero.direction[0] = zero.direction[1] = zero.direction[2] = 0.f;
  nan_dir.direction[2] = kNaN;
  neg_color.color[1] = -1.f;
  inf_intensity.intensity = kInf;
  tiny.direction[0] = 1e-45f, tiny.direction[1] = 0.f, tiny.direction[2] = 0.f;
  for (const BadLight& b : {BadLight{zero, "light 0: direction has zero length"},
                            BadLight{nan_dir, "light 0: direction[2]"}, BadLight{neg_color, "light 0: color[1]"},
                            BadLight{inf_intensity, "light 0: intensity"}}) {
    const Status s = scene.add_distant_light(b.light);
    EXPECT_EQ(s.code, StatusCode::InvalidArgument);
    EXPECT_NE(s.message.find(b.message), std::string::npos) << s.message;
  }
  EXPECT_EQ(scene.light_count(), 0u);
  // A denormal direction is non-zero: accepted, normalised in double precision.
  EXPECT_TRUE(scene.add_distant_light(tiny).ok());
  const Status bg = scene.set_background(0.f, 0.f, kNaN);
  EXPECT_NE(bg.message.find("background[2]"), std::string::npos) << bg.message;
  ASSERT_TRUE(scene.commit().ok());
  EXPECT_EQ(scene.commit().code, StatusCode::NotCommitted);
  EXPECT_EQ(scene.add_sphere(Sphere{}).code, StatusCode::NotCommitted);
  EXPECT_EQ(scene.add_distant_light(DistantLight{}).code, StatusCode::NotCommitted);
  EXPECT_EQ(scene.set_background(0, 0, 0).code, StatusCode::NotCommitted);
}

/// One valid but extreme sphere, probed by rays through its centre, half a
/// radius off centre, from its centre outwards, and past it. The API may
/// reject it (naming the sphere and field) or must trace it to a defined result.
struct ExtremeSphere {
  const char* name;
  RefSphere sphere;
  bool miss_allowed;  ///< r² or |o - c|² overflow float: a miss is the defined result
};

const ExtremeSphere kExtremeSpheres[] = {
    {"radius_denormal_1e-40", sphere(0, 0, -5, 1e-40f), false},
    {"radius_min_denormal", sphere(0, 0, -5, 1e-45f), false},
    {"radius_1e-20", sphere(0, 0, -5, 1e-20f), false},
    {"radius_1e-30_near_origin", sphere(0, 0, -1e-29f, 1e-30f), false},
    {"radius_1e-19_denormal_r2", sphere(1e-19f, 0, 0, 1e-19f), false},
    {"radius_1e-15", sphere(0, 1e-15f, -1, 1e-15f), false},
    {"radius_1e15", sphere(0, 0, -3e15f, 1e15f), false},
    {"radius_1e19", sphere(0, 0, -3e19f, 1e19f), true},
    {"radius_1e30", sphere(0, 0, -3e30f, 1e30f), true},
    {"radius_1e30_containing_origin", sphere(0, 0, -5, 1e30f), true},
    {"radius_3e38", sphere(0, 0, -5, 3e38f), true},
    {"radius_max_float", sphere(0, 0, 0, FLT_MAX), true},
    {"centre_3e38", sphere(0, 0, -3e38f, 1), true},
    {"centre_max_float_radius_max", sphere(FLT_MAX, -FLT_MAX, FLT_MAX, FLT_MAX), true},
};

std::vector<RefRay> probes(const RefSphere& s) {
  // Offsets computed in double; a probe whose origin is not a finite float is left out.
  const double c[3] = {s.center[0], s.center[1], s.center[2]}, r = s.radius;
  const double origins[][3] = {{c[0], c[1], c[2] + 3 * r},
                               {c[0] + 0.5 * r, c[1], c[2] + 3 * r},
                               {c[0], c[1] - 0.25 * r, c[2]},
                               {c[0] + 2 * r, c[1], c[2] + 3 * r},
                               {0, 0, 0}};
  std::vector<RefRay> out;
  for (const auto& o : origins) {
    bool finite = true;
    for (double v : o) finite = finite && std::fabs(v) <= FLT_MAX;
    if (!finite) continue;
    out.push_back(ray(float(o[0]), float(o[1]), float(o[2]), 0, 0, -1));
    out.push_back(ray(float(o[0]), float(o[1]), float(o[2]), 0.6f, 0, -0.8f));
    out.push_back(ray(float(o[0]), float(o[1]), float(o[2]), 0, 1, 0));
  }
  // Straight at the centre from the origin, whatever the distance.
  const double len = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  if (len > 0 && std::isfinite(len))
    out.push_back(ray(0, 0, 0, float(c[0] / len), float(c[1] / len), float(c[2] / len)));
  return out;
}

class ExtremeSphereTest : public ::testing::TestWithParam<Method> {};

TEST_P(ExtremeSphereTest, SameBitsOnEveryPathAndNoWrongHit) {
  const Method method = GetParam();
  for (const ExtremeSphere& e : kExtremeSpheres) {
    SCOPED_TRACE(e.name);
    Scene scene;
    Sphere sp;
    for (int k = 0; k < 3; ++k) sp.center[k] = e.sphere.center[k];
    sp.radius = e.sphere.radius;
    const Status added = scene.add_sphere(sp);
    if (!added.ok()) {
      // Rejected at the boundary: fine, if it says which sphere and field.
      EXPECT_EQ(added.code, StatusCode::InvalidArgument);
      EXPECT_NE(added.message.find("sphere 0: "), std::string::npos) << added.message;
      continue;
    }
    ASSERT_TRUE(scene.commit().ok());
    Rays rays;
    // Probes whose origin the stream API rejects (out of its range) are left out.
    for (const RefRay& r : probes(e.sphere)) {
      Rays one;
      one.add(r);
      float t;
      int32_t id;
      if (intersect(scene, Isa::Scalar, method, 1, one.view(), HitStream{&t, &id}).ok()) rays.add(r);
    }
    const Traced scalar = trace_both_accels(scene, Isa::Scalar, method, rays);
    for (Isa isa : supported_isas()) {
      const Traced got = isa == Isa::Scalar ? scalar : trace_both_accels(scene, isa, method, rays);
      EXPECT_TRUE(same_bits(got, scalar)) << isa_name(isa) << " differs from scalar";
      if (method != Method::Stable && method != Method::Precise) continue;
      for (std::size_t i = 0; i < rays.size(); ++i) {
        const std::string why = judge(got, i, rays.at(i), {e.sphere}, e.miss_allowed);
        EXPECT_EQ(why, "") << isa_name(isa) << " probe " << i;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, ExtremeSphereTest, ::testing::ValuesIn(kMethods),
                         [](const ::testing::TestParamInfo<Method>& p) { return std::string(method_name(p.param)); });

}  // namespace
}  // namespace raypack::testing
