// Lambert's cosine law through the kernel: 1x1 renders of a sphere whose
// visible point has a known normal, lit from known directions. Checks N.L = 1,
// the cosine falloff, lights behind the surface, additivity, and energy
// conservation (the hemisphere integral of the reflected radiance = albedo).
#include <algorithm>
#include <cmath>

#include "reference/ref_math.hpp"
#include "test_support.hpp"

namespace raypack::testing {
namespace {

using reference::kPi;
using reference::Vec3d;

const float kAlbedo[3] = {0.2f, 0.5f, 0.8f};
const float kColor[3] = {1.0f, 0.6f, 0.3f};
constexpr float kIntensity = 2.5f;
// Relative tolerance on one Lambert term: the kernel rounds intensity·colour/pi,
// the cosine (its normal is within ~1e-7 of the true one) and two products;
// a few ulps in all, 2e-6 leaves room and still catches any wrong factor.
constexpr double kRelTol = 2e-6, kAbsTol = 1e-7;

/// Tangent frame around a unit normal: t, b, n orthonormal.
void frame_of(const Vec3d& n, Vec3d* t, Vec3d* b) {
  const Vec3d helper = std::fabs(n.x) < 0.9 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0};
  *t = normalize(cross(helper, n));
  *b = cross(n, *t);
}

class LambertTest : public ::testing::TestWithParam<Isa> {
 protected:
  void SetUp() override { RAYPACK_SKIP_IF_UNSUPPORTED(GetParam()); }

  /// RGB of a 1x1 render of a unit sphere at `centre` seen along -normal, so
  /// the visible point's normal is `normal`; lit by lights travelling along
  /// `-to_light[i]`.
  std::vector<float> render_point(const Vec3d& normal, const std::vector<Vec3d>& to_light, bool shadows = false) {
    const Vec3d centre{0.5, -1.25, 2.0};
    Sphere s = sphere_at(float(centre.x), float(centre.y), float(centre.z), 1.f);
    std::copy(kAlbedo, kAlbedo + 3, s.albedo);
    std::vector<DistantLight> lights;
    for (const Vec3d& l : to_light) {
      DistantLight light = light_along(float(-l.x), float(-l.y), float(-l.z), kIntensity);
      std::copy(kColor, kColor + 3, light.color);
      lights.push_back(light);
    }
    const float background[3] = {-1.f, -1.f, -1.f};
    Scene scene;
    build({s}, lights, background, &scene);
    const Vec3d eye = centre + normal * 6.0;
    Camera camera;
    camera.pos[0] = float(eye.x), camera.pos[1] = float(eye.y), camera.pos[2] = float(eye.z);
    camera.look_at[0] = s.center[0], camera.look_at[1] = s.center[1], camera.look_at[2] = s.center[2];
    const Vec3d t = std::fabs(normal.y) < 0.9 ? Vec3d{0, 1, 0} : Vec3d{1, 0, 0};
    camera.up[0] = float(t.x), camera.up[1] = float(t.y), camera.up[2] = float(t.z);
    camera.width = camera.height = 1;
    camera.vfov_deg = 10.f;
    RenderOptions options;
    options.isa = GetParam(), options.shadows = shadows, options.threads = 1;
    return render_image(scene, camera, options);
  }
};

const Vec3d kNormals[] = {{0, 0, 1}, {0, 1, 0}, reference::normalize(Vec3d{1, -2, 3})};

/// albedo / pi * intensity * colour * cos, in double.
double lambert(int channel, double cos_theta) {
  return double(kAlbedo[channel]) / kPi * kIntensity * double(kColor[channel]) * std::max(0.0, cos_theta);
}

TEST_P(LambertTest, NormalIncidenceGivesAlbedoOverPiTimesRadiance) {
  for (const Vec3d& n : kNormals) {
    const std::vector<float> rgb = render_point(n, {n});
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(rgb[k], lambert(k, 1.0), kRelTol * lambert(k, 1.0)) << "channel " << k;
  }
}

TEST_P(LambertTest, FollowsCosineOfIncidence) {
  for (const Vec3d& n : kNormals) {
    Vec3d t, b;
    frame_of(n, &t, &b);
    for (double theta_deg : {5.0, 30.0, 45.0, 60.0, 75.0, 85.0})
      for (double phi_deg : {0.0, 100.0, 230.0}) {
        const double theta = theta_deg * kPi / 180.0, phi = phi_deg * kPi / 180.0;
        const Vec3d l = n * std::cos(theta) + t * (std::sin(theta) * std::cos(phi)) + b * (std::sin(theta) * std::sin(phi));
        const std::vector<float> rgb = render_point(n, {l});
        for (int k = 0; k < 3; ++k) {
          const double want = lambert(k, std::cos(theta));
          EXPECT_NEAR(rgb[k], want, kAbsTol + kRelTol * want) << "theta " << theta_deg << " phi " << phi_deg;
        }
      }
  }
}

TEST_P(LambertTest, LightBehindSurfaceGivesZero) {
  for (const Vec3d& n : kNormals) {
    Vec3d t, b;
    frame_of(n, &t, &b);
    for (double theta_deg : {91.0, 120.0, 150.0, 180.0}) {
      const double theta = theta_deg * kPi / 180.0;
      const Vec3d l = n * std::cos(theta) + t * std::sin(theta);
      const std::vector<float> rgb = render_point(n, {l});
      for (int k = 0; k < 3; ++k) EXPECT_EQ(rgb[k], 0.f) << "theta " << theta_deg << " channel " << k;
    }
  }
}

TEST_P(LambertTest, TwoLightsAdd) {
  const Vec3d n = kNormals[2];
  Vec3d t, b;
  frame_of(n, &t, &b);
  const Vec3d a = normalize(n + t * 0.7), c = normalize(n * 0.4 - b);
  const std::vector<float> only_a = render_point(n, {a}), only_c = render_point(n, {c});
  const std::vector<float> both = render_point(n, {a, c});
  for (int k = 0; k < 3; ++k) {
    const double want = lambert(k, dot(n, a)) + lambert(k, dot(n, c));
    // The kernel sums irradiance before multiplying by albedo: the sum of the
    // single-light images differs from it by rounding only.
    EXPECT_NEAR(both[k], double(only_a[k]) + only_c[k], 4e-7 * want) << "channel " << k;
    EXPECT_NEAR(both[k], want, kAbsTol + kRelTol * want) << "channel " << k;
  }
  // A light behind the surface adds nothing.
  const std::vector<float> with_behind = render_point(n, {a, -n});
  for (int k = 0; k < 3; ++k) EXPECT_EQ(with_behind[k], only_a[k]);
}

// The reflected radiance of one light of irradiance E at incidence theta is
// albedo/pi * E * cos(theta); integrated over the hemisphere of directions
// (solid angle sin(theta) dtheta dphi) it gives albedo * E. The midpoint rule
// on 48 x 16 cells has a relative error of about h²/6 = 1.8e-4 (h = pi/96);
// 5e-4 is allowed.
TEST_P(LambertTest, HemisphereIntegralGivesAlbedo) {
  const Vec3d n = kNormals[2];
  Vec3d t, b;
  frame_of(n, &t, &b);
  constexpr int kTheta = 48, kPhi = 16;
  const double d_theta = kPi / 2 / kTheta, d_phi = 2 * kPi / kPhi;
  double sum[3] = {0, 0, 0};
  for (int i = 0; i < kTheta; ++i)
    for (int j = 0; j < kPhi; ++j) {
      const double theta = (i + 0.5) * d_theta, phi = (j + 0.5) * d_phi;
      const Vec3d l = n * std::cos(theta) + t * (std::sin(theta) * std::cos(phi)) + b * (std::sin(theta) * std::sin(phi));
      const std::vector<float> rgb = render_point(n, {l});
      for (int k = 0; k < 3; ++k) sum[k] += double(rgb[k]) * std::sin(theta) * d_theta * d_phi;
    }
  for (int k = 0; k < 3; ++k) {
    const double want = double(kAlbedo[k]) * kIntensity * double(kColor[k]);
    EXPECT_NEAR(sum[k], want, 5e-4 * want) << "channel " << k;
  }
}

// A lone convex sphere cannot shadow itself: with shadows on, every lit
// direction (down to 1 degree above the horizon) gives the unshadowed value.
TEST_P(LambertTest, SingleSphereNeverShadowsItself) {
  for (const Vec3d& n : kNormals) {
    Vec3d t, b;
    frame_of(n, &t, &b);
    for (double theta_deg : {0.0, 30.0, 60.0, 80.0, 87.0, 89.0})
      for (double phi_deg : {0.0, 45.0, 200.0}) {
        const double theta = theta_deg * kPi / 180.0, phi = phi_deg * kPi / 180.0;
        const Vec3d l = n * std::cos(theta) + t * (std::sin(theta) * std::cos(phi)) + b * (std::sin(theta) * std::sin(phi));
        const std::vector<float> lit = render_point(n, {l}, /*shadows=*/true);
        const std::vector<float> unshadowed = render_point(n, {l}, /*shadows=*/false);
        EXPECT_EQ(lit, unshadowed) << "theta " << theta_deg << " phi " << phi_deg;
        EXPECT_GT(lit[0], 0.f);
      }
  }
}

INSTANTIATE_TEST_SUITE_P(Isas, LambertTest, ::testing::ValuesIn(kAllIsas), IsaName());

}  // namespace
}  // namespace raypack::testing
