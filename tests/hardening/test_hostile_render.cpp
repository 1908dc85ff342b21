// Hostile cameras, options and scenes through raypack::render: rejected with a
// message naming the field, or rendered to finite pixels that are the same
// bit for bit on every path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <functional>
#include <string>

#include "hardening_support.hpp"

namespace raypack::testing {
namespace {

Camera small_camera() {
  Camera c;
  c.pos[2] = 10.f;
  c.look_at[2] = 0.f;
  c.width = 37;  // not a multiple of the tile or packet size
  c.height = 21;
  return c;
}

struct BadCamera {
  const char* name;
  std::function<void(Camera&)> spoil;
  const char* message;
};

TEST(HostileRender, BadCameraRejectedWithFieldNamed) {
  Scene scene;
  build_scene({sphere(0, 0, 0, 1)}, &scene);
  const BadCamera cases[] = {
      {"nan_pos", [](Camera& c) { c.pos[1] = kNaN; }, "camera.pos[1]"},
      {"inf_look_at", [](Camera& c) { c.look_at[0] = -kInf; }, "camera.look_at[0]"},
      {"nan_up", [](Camera& c) { c.up[2] = kNaN; }, "camera.up[2]"},
      {"zero_up", [](Camera& c) { c.up[0] = c.up[1] = c.up[2] = 0.f; }, "camera.up"},
      {"up_along_view", [](Camera& c) { c.up[0] = 0, c.up[1] = 0, c.up[2] = 1; }, "camera.up"},
      {"look_at_equals_pos", [](Camera& c) { std::memcpy(c.look_at, c.pos, sizeof c.pos); }, "look_at"},
      {"vfov_zero", [](Camera& c) { c.vfov_deg = 0.f; }, "camera.vfov_deg"},
      {"vfov_180", [](Camera& c) { c.vfov_deg = 180.f; }, "camera.vfov_deg"},
      {"vfov_nan", [](Camera& c) { c.vfov_deg = kNaN; }, "camera.vfov_deg"},
      {"vfov_negative", [](Camera& c) { c.vfov_deg = -30.f; }, "camera.vfov_deg"},
      {"width_zero", [](Camera& c) { c.width = 0; }, "width"},
      {"height_zero", [](Camera& c) { c.height = 0; }, "height"},
      {"too_many_pixels", [](Camera& c) { c.width = 65536, c.height = 65536; }, "2^28"},
      {"max_dimensions", [](Camera& c) { c.width = UINT32_MAX, c.height = UINT32_MAX; }, "2^28"},
  };
  std::vector<float> rgb(37 * 21 * 3, -1.f);
  for (const BadCamera& b : cases) {
    SCOPED_TRACE(b.name);
    Camera c = small_camera();
    b.spoil(c);
    const Status s = render(scene, c, RenderOptions{}, rgb.data());
    EXPECT_EQ(s.code, StatusCode::InvalidArgument);
    EXPECT_NE(s.message.find(b.message), std::string::npos) << s.message;
    EXPECT_EQ(rgb[0], -1.f) << "a rejected render wrote pixels";
  }
  EXPECT_EQ(render(scene, small_camera(), RenderOptions{}, nullptr).code, StatusCode::InvalidArgument);
  Scene open;
  EXPECT_EQ(render(open, small_camera(), RenderOptions{}, rgb.data()).code, StatusCode::NotCommitted);
  RenderOptions bad_isa;
  bad_isa.isa = Isa(9);
  EXPECT_NE(render(scene, small_camera(), bad_isa, rgb.data()).code, StatusCode::Ok);
}

TEST(HostileRender, UnknownMethodAndShadingRejected) {
  Scene scene;
  build_scene({sphere(0, 0, 0, 1)}, &scene);
  std::vector<float> rgb(37 * 21 * 3);
  RenderOptions m;
  m.method = Method(7);
  const Status sm = render(scene, small_camera(), m, rgb.data());
  EXPECT_EQ(sm.code, StatusCode::InvalidArgument) << "render accepted method 7";
  EXPECT_NE(sm.message.find("method"), std::string::npos) << sm.message;
  RenderOptions s;
  s.shading = Shading(5);
  const Status ss = render(scene, small_camera(), s, rgb.data());
  EXPECT_EQ(ss.code, StatusCode::InvalidArgument) << "render accepted shading 5";
  EXPECT_NE(ss.message.find("shading"), std::string::npos) << ss.message;
}

/// A scene or camera at the edge of float: rendered to finite pixels, the
/// same on every path, or (where `may_reject`) refused with a clear error.
struct ExtremeRender {
  const char* name;
  std::vector<RefSphere> spheres;
  std::function<void(Camera&)> camera;
  bool may_reject = false;
};

void keep(Camera&) {}

TEST(HostileRender, ExtremeScenesGiveFinitePixelsAndSameBitsOnEveryPath) {
  const ExtremeRender cases[] = {
      {"empty_scene", {}, keep},
      {"camera_inside_sphere", {sphere(0, 0, 9, 4)}, keep},
      {"camera_inside_radius_1e30", {sphere(0, 0, 0, 1e30f)}, keep, true},
      {"radius_3e38", {sphere(0, 0, -1e38f, 3e38f)}, keep, true},
      {"denormal_radii", {sphere(0, 0, 0, 1e-40f), sphere(0.1f, 0, 0, 1e-45f), sphere(0, 0, 0, 1)}, keep, true},
      {"tiny_spheres_in_view", {sphere(0, 0, 0, 1e-20f), sphere(0, 1e-20f, 0, 1e-20f)},
       [](Camera& c) { c.pos[2] = 1e-18f, c.vfov_deg = 1e-3f; }, true},
      {"small_spheres_in_view", {sphere(0, 0, 0, 1e-15f), sphere(0, 1e-15f, 0, 1e-15f)},
       [](Camera& c) { c.pos[2] = 1e-13f, c.vfov_deg = 1e-1f; }},
      {"far_camera_3e38", {sphere(0, 0, 0, 1e38f)}, [](Camera& c) { c.pos[2] = 3e38f; }, true},
      {"far_camera_1e15", {sphere(0, 0, 0, 1e14f)}, [](Camera& c) { c.pos[2] = 1e15f; }},
      {"far_sphere_3e38", {sphere(0, 0, -3e38f, 1e37f)}, keep, true},
      {"tiny_vfov", {sphere(0, 0, 0, 1)}, [](Camera& c) { c.vfov_deg = 1e-30f; }},
      {"wide_vfov", {sphere(0, 0, 0, 1), sphere(0, 0, 12, 1)}, [](Camera& c) { c.vfov_deg = 179.99f; }},
      {"non_unit_up", {sphere(0, 0, 0, 1)}, [](Camera& c) { c.up[0] = 1e-30f, c.up[1] = 3e-30f; }},
      {"one_pixel", {sphere(0, 0, 0, 1)}, [](Camera& c) { c.width = 1, c.height = 1; }},
      {"one_row", {sphere(0, 0, 0, 1)}, [](Camera& c) { c.width = 300, c.height = 1; }},
  };
  for (const ExtremeRender& e : cases) {
    SCOPED_TRACE(e.name);
    Scene scene;
    Status added;
    for (const RefSphere& s : e.spheres) {
      Sphere sp;
      for (int k = 0; k < 3; ++k) sp.center[k] = s.center[k];
      sp.radius = s.radius;
      if (added.ok()) added = scene.add_sphere(sp);
    }
    if (!added.ok()) {
      EXPECT_TRUE(e.may_reject) << added.message;
      EXPECT_NE(added.message.find("sphere "), std::string::npos) << added.message;
      continue;
    }
    DistantLight light;
    light.direction[0] = -1.f, light.direction[1] = -1.f, light.direction[2] = -1.f;
    ASSERT_TRUE(scene.add_distant_light(light).ok());
    DistantLight grazing;
    grazing.direction[0] = 1e-40f, grazing.direction[1] = 0.f, grazing.direction[2] = 0.f;
    ASSERT_TRUE(scene.add_distant_light(grazing).ok());
    ASSERT_TRUE(scene.set_background(0.25f, 0.5f, 0.75f).ok());
    ASSERT_TRUE(scene.commit().ok());
    Camera cam = small_camera();
    e.camera(cam);
    const std::size_t n = std::size_t(cam.width) * cam.height * 3;
    for (Shading shading : {Shading::Lambert, Shading::Facing}) {
      for (Method method : kMethods) {
        std::vector<float> first;
        for (Isa isa : supported_isas()) {
          RenderOptions o;
          o.isa = isa, o.method = method, o.shading = shading, o.threads = 2;
          std::vector<float> rgb(n, -1.f);
          const Status s = render(scene, cam, o, rgb.data());
          if (!s.ok()) {
            EXPECT_TRUE(e.may_reject) << s.message;
            EXPECT_NE(s.message.find("camera"), std::string::npos) << s.message;
            EXPECT_TRUE(first.empty()) << "rejected on " << isa_name(isa) << " only";
            break;
          }
          std::size_t bad = 0;
          for (float v : rgb) bad += !(std::isfinite(v) && v >= 0.f);
          EXPECT_EQ(bad, 0u) << isa_name(isa) << " " << method_name(method) << ": non-finite or negative pixels";
          if (first.empty()) {
            first = rgb;
          } else {
            EXPECT_EQ(std::memcmp(first.data(), rgb.data(), n * sizeof(float)), 0)
                << isa_name(isa) << " " << method_name(method) << " differs from scalar";
          }
        }
      }
    }
  }
}

// Lights at float's largest intensity sum to an irradiance beyond float:
// shading saturates each channel at FLT_MAX (shade.hpp's clamp_to_float_max)
// instead of writing inf, on every path alike, so the brightest pixel is
// albedo times FLT_MAX. Four lights take the brute-force casting tiles,
// eight the packet-by-packet ones (more than TileCasters::kMaxLights).
TEST(HostileRender, HugeLightsSaturateAtFloatMax) {
  for (int lights : {4, 8}) {
    SCOPED_TRACE(std::to_string(lights) + " lights");
    Scene scene;
    Sphere sp;
    sp.center[2] = -5.f, sp.radius = 1.f;
    ASSERT_TRUE(scene.add_sphere(sp).ok());
    for (int l = 0; l < lights; ++l) {  // each FLT_MAX / pi: four head-on exceed float
      DistantLight light;
      light.direction[0] = 0.01f * float(l), light.direction[1] = -0.01f, light.direction[2] = -1.f;
      light.intensity = FLT_MAX;
      ASSERT_TRUE(scene.add_distant_light(light).ok());
    }
    ASSERT_TRUE(scene.commit().ok());
    const Camera cam = small_camera();
    const std::size_t n = std::size_t(cam.width) * cam.height * 3;
    const float saturated = sp.albedo[0] * FLT_MAX;
    std::vector<float> first;
    for (Isa isa : supported_isas()) {
      RenderOptions o;
      o.isa = isa, o.threads = 1;
      std::vector<float> rgb(n, -1.f);
      ASSERT_TRUE(render(scene, cam, o, rgb.data()).ok()) << isa_name(isa);
      std::size_t bad = 0;
      float brightest = 0.f;
      for (float v : rgb) bad += !std::isfinite(v), brightest = std::isfinite(v) ? std::max(brightest, v) : brightest;
      EXPECT_EQ(bad, 0u) << isa_name(isa) << ": non-finite pixels";
      EXPECT_EQ(brightest, saturated) << isa_name(isa) << ": the brightest pixel is not albedo * FLT_MAX";
      if (first.empty()) {
        first = rgb;
      } else {
        EXPECT_EQ(std::memcmp(first.data(), rgb.data(), n * sizeof(float)), 0) << isa_name(isa) << " differs from scalar";
      }
    }
  }
}

}  // namespace
}  // namespace raypack::testing
