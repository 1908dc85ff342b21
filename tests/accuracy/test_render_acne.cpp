// Shadow acne through the renderer itself: a lone sphere cannot shadow its own
// lit side, so with shadows on and off every pixel must match (this runs the
// kernel's real occlusion_origin, not the harness's replica).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "isa_paths.hpp"
#include "raypack/raypack.hpp"
#include "render_image.hpp"

namespace raypack::testing {
namespace {

struct AcneScene {
  const char* name;
  float center[3];
  float radius;
  Camera camera;
};

Camera camera(float px, float py, float pz, float lx, float ly, float lz, float vfov) {
  Camera c;
  c.pos[0] = px, c.pos[1] = py, c.pos[2] = pz;
  c.look_at[0] = lx, c.look_at[1] = ly, c.look_at[2] = lz;
  c.vfov_deg = vfov;
  c.width = 48, c.height = 36;
  return c;
}

std::vector<AcneScene> scenes() {
  return {
      {"far_origin", {1e6f, 2.5e5f, -4e5f}, 1.f, camera(1e6f + 3, 2.5e5f + 1.5f, -4e5f + 5, 1e6f, 2.5e5f, -4e5f, 40)},
      {"ground_r1e5", {0, -1e5f, 0}, 1e5f, camera(0, 1, 0, 10, -0.5f, -20, 90)},
      {"planet", {0, 0, 0}, 6.371e6f, camera(0, 6.371e6f + 2, 0, 30, 6.371e6f, -100, 90)},
      {"tiny", {0, 0, -0.01f}, 1e-3f, camera(0, 0, 0, 0, 0, -1, 15)},
      {"far_4096", {0, 0, -4096}, 1.f, camera(0, 0, 0, 0, 0, -1, 0.05f)},
  };
}

// One thread, the given method and path, shadows on or off.
std::vector<float> render_image(const Scene& scene, const Camera& cam, Method method, Isa isa, bool shadows) {
  RenderOptions options;
  options.isa = isa, options.method = method, options.shadows = shadows, options.threads = 1;
  return raypack::testing::render_image(scene, cam, options);
}

class RenderAcne : public ::testing::TestWithParam<Isa> {
 protected:
  void SetUp() override {
    RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  }
};

DistantLight oblique_light() {
  DistantLight light;
  light.direction[0] = -0.5f, light.direction[1] = -0.6f, light.direction[2] = -0.3f;
  return light;
}

TEST_P(RenderAcne, LoneSphereNeverShadowsItself) {
  for (const AcneScene& a : scenes()) {
    Scene scene;
    Sphere sphere;
    for (int i = 0; i < 3; ++i) sphere.center[i] = a.center[i];
    sphere.radius = a.radius;
    ASSERT_TRUE(scene.add_sphere(sphere).ok());
    ASSERT_TRUE(scene.add_distant_light(oblique_light()).ok());
    ASSERT_TRUE(scene.set_background(0, 0, 0).ok());
    ASSERT_TRUE(scene.commit().ok());
    for (Method m : {Method::Stable, Method::Naive, Method::Geometric, Method::Precise}) {
      const std::vector<float> lit = render_image(scene, a.camera, m, GetParam(), false);
      const std::vector<float> shadowed = render_image(scene, a.camera, m, GetParam(), true);
      std::size_t lit_pixels = 0, acne = 0;
      for (std::size_t p = 0; p < lit.size(); p += 3) {
        lit_pixels += lit[p] > 0.f;
        acne += lit[p] != shadowed[p];
      }
      EXPECT_GT(lit_pixels, lit.size() / 3 / 20) << a.name << ": too few lit pixels to judge";
      EXPECT_EQ(acne, 0u) << a.name << " " << method_name(m) << ": self-shadowed pixels";
    }
  }
}

TEST_P(RenderAcne, TouchingSpheresDoCastShadows) {
  // The control: shadows exist, so the comparison above can see them.
  Scene scene;
  Sphere a, b;
  a.center[0] = -1, a.center[2] = -6;
  b.center[0] = 1, b.center[2] = -6;
  ASSERT_TRUE(scene.add_sphere(a).ok() && scene.add_sphere(b).ok());
  DistantLight light;
  light.direction[0] = -1.f, light.direction[1] = -0.15f, light.direction[2] = 0.2f;
  ASSERT_TRUE(scene.add_distant_light(light).ok());
  ASSERT_TRUE(scene.commit().ok());
  const Camera cam = camera(0.05f, 0.6f, 0, 0, 0, -6, 30);
  for (Method m : {Method::Stable, Method::Precise}) {
    const std::vector<float> lit = render_image(scene, cam, m, GetParam(), false);
    const std::vector<float> shadowed = render_image(scene, cam, m, GetParam(), true);
    std::size_t differ = 0;
    for (std::size_t p = 0; p < lit.size(); p += 3) differ += lit[p] != shadowed[p];
    EXPECT_GT(differ, 0u) << method_name(m);
  }
}

INSTANTIATE_TEST_SUITE_P(Isas, RenderAcne, ::testing::Values(Isa::Scalar, Isa::Avx2, Isa::Avx512),
                         [](const ::testing::TestParamInfo<Isa>& info) { return std::string(isa_name(info.param)); });

}  // namespace
}  // namespace raypack::testing
