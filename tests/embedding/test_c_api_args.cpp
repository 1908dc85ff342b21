// Argument checks of every C API function: each bad input gives the right
// status and a message naming the function, argument, index and value, and
// the call writes nothing (outputs keep their marker values, the scene is unchanged).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include "c_api_fixtures.hpp"

namespace raypack::testing {
namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

/// The status is `expected` and rp_last_error() contains every one of `parts`.
::testing::AssertionResult fails_with(RPstatus status, RPstatus expected, std::initializer_list<const char*> parts) {
  if (status != expected)
    return ::testing::AssertionFailure() << "status " << int(status) << " (" << rp_status_message(status)
                                       << "), expected " << int(expected) << "; last error: " << rp_last_error();
  const std::string message = rp_last_error();
  for (const char* part : parts)
    if (message.find(part) == std::string::npos)
      return ::testing::AssertionFailure() << "message '" << message << "' lacks '" << part << "'";
  return ::testing::AssertionSuccess();
}

class CApiArgs : public ::testing::Test {
 protected:
  void SetUp() override {
    spheres_ = random_spheres(5, 41);
    scene_ = make_c_scene(spheres_);
    empty_ = rp_scene_new();
    ASSERT_NE(empty_, nullptr);
    rays_ = random_rays(20, 42);
  }
  void TearDown() override {
    rp_scene_release(scene_);
    rp_scene_release(empty_);
  }

  /// rp_intersect and rp_occluded on `rays` must fail with `expected` and write nothing.
  void expect_both_fail(const Rays& rays, RPstatus expected, std::initializer_list<const char*> parts) {
    Hits hits(rays.size());
    std::vector<uint8_t> blocked(rays.size(), 42);
    const RPrays view = rays.c_view();
    RPhits out = hits.c_view();
    EXPECT_TRUE(fails_with(rp_intersect(scene_, RP_ISA_AUTO, RP_METHOD_STABLE, rays.size(), &view, &out), expected,
                           parts));
    EXPECT_NE(std::string(rp_last_error()).find("rp_intersect"), std::string::npos);
    EXPECT_TRUE(hits.untouched());
    EXPECT_TRUE(fails_with(rp_occluded(scene_, RP_ISA_AUTO, RP_METHOD_STABLE, rays.size(), &view, blocked.data()),
                           expected, parts));
    EXPECT_NE(std::string(rp_last_error()).find("rp_occluded"), std::string::npos);
    EXPECT_EQ(blocked, std::vector<uint8_t>(rays.size(), 42));
  }

  Spheres spheres_;
  RPscene scene_ = nullptr;  ///< committed, five spheres, one light
  RPscene empty_ = nullptr;  ///< new, not committed
  Rays rays_;
};

TEST_F(CApiArgs, ReleaseOfNullIsFine) { rp_scene_release(nullptr); }

TEST_F(CApiArgs, AddSpheresChecksEveryArgument) {
  const float c[3] = {0.f, 1.f, 2.f}, r[3] = {1.f, 1.f, 1.f}, a[3] = {0.5f, 0.5f, 0.5f};
  EXPECT_TRUE(fails_with(rp_scene_add_spheres(nullptr, 3, c, c, c, r, a, a, a), RP_ERROR_INVALID_ARGUMENT,
                         {"rp_scene_add_spheres", "scene is NULL"}));
  EXPECT_TRUE(fails_with(rp_scene_add_spheres(empty_, 3, nullptr, c, c, r, a, a, a), RP_ERROR_INVALID_ARGUMENT,
                         {"cx is null"}));
  EXPECT_TRUE(fails_with(rp_scene_add_spheres(empty_, 3, c, nullptr, c, r, a, a, a), RP_ERROR_INVALID_ARGUMENT, {"cy"}));
  EXPECT_TRUE(fails_with(rp_scene_add_spheres(empty_, 3, c, c, nullptr, r, a, a, a), RP_ERROR_INVALID_ARGUMENT, {"cz"}));
  EXPECT_TRUE(fails_with(rp_scene_add_spheres(empty_, 3, c, c, c, nullptr, a, a, a), RP_ERROR_INVALID_ARGUMENT,
                         {"radius is null"}));
  // Bad values, at index 2 of three: the message names the index and the value.
  struct Bad {
    int field;  // 0..2 centre, 3 radius, 4..6 albedo
    float value;
    const char* expect_name;
    const char* expect_value;
  };
  for (const Bad& bad : {Bad{0, kNan, "cx", "nan"}, Bad{1, kInf, "cy", "inf"}, Bad{2, -kInf, "cz", "-inf"},
                         Bad{3, -1.f, "radius", "-1"}, Bad{3, 0.f, "radius", "0"}, Bad{3, kNan, "radius", "nan"},
                         Bad{3, kInf, "radius", "inf"}, Bad{4, -0.5f, "albedo[0]", "-0.5"},
                         Bad{5, kNan, "albedo[1]", "nan"}, Bad{6, kInf, "albedo[2]", "inf"}}) {
    float v[7][3];
    for (int f = 0; f < 7; ++f)
      for (int i = 0; i < 3; ++i) v[f][i] = f < 3 ? c[i] : f == 3 ? r[i] : a[i];
    v[bad.field][2] = bad.value;
    EXPECT_TRUE(fails_with(rp_scene_add_spheres(empty_, 3, v[0], v[1], v[2], v[3], v[4], v[5], v[6]),
                           RP_ERROR_INVALID_ARGUMENT, {"rp_scene_add_spheres", "sphere 2", bad.expect_name, bad.expect_value}))
        << bad.expect_name;
  }
  // Nothing of the failed calls was added: the committed scene is empty.
  EXPECT_EQ(rp_scene_add_spheres(empty_, 0, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr), RP_OK);
  ASSERT_EQ(rp_scene_commit(empty_), RP_OK);
  const float ox = 0.f, oy = 0.f, oz = -10.f, dx = 0.f, dy = 0.f, dz = 1.f, tn = 0.f, tf = kInf;
  const RPrays ray = {&ox, &oy, &oz, &dx, &dy, &dz, &tn, &tf};
  uint8_t blocked = 7;
  ASSERT_EQ(rp_occluded(empty_, RP_ISA_SCALAR, RP_METHOD_STABLE, 1, &ray, &blocked), RP_OK);
  EXPECT_EQ(blocked, 0);
  EXPECT_TRUE(fails_with(rp_scene_add_spheres(empty_, 3, c, c, c, r, nullptr, nullptr, nullptr), RP_ERROR_COMMITTED,
                         {"rp_scene_add_spheres", "committed"}));
}

TEST_F(CApiArgs, AddDistantLightChecksEveryArgument) {
  const auto add = [&](RPscene s, float dx, float dy, float dz, float r, float g, float b, float i) {
    return rp_scene_add_distant_light(s, dx, dy, dz, r, g, b, i);
  };
  EXPECT_TRUE(fails_with(add(nullptr, 0, -1, 0, 1, 1, 1, 1), RP_ERROR_INVALID_ARGUMENT, {"rp_scene_add_distant_light", "scene"}));
  EXPECT_TRUE(fails_with(add(empty_, kNan, -1, 0, 1, 1, 1, 1), RP_ERROR_INVALID_ARGUMENT, {"direction[0]", "nan"}));
  EXPECT_TRUE(fails_with(add(empty_, 0, kInf, 0, 1, 1, 1, 1), RP_ERROR_INVALID_ARGUMENT, {"direction[1]", "inf"}));
  EXPECT_TRUE(fails_with(add(empty_, 0, 0, 0, 1, 1, 1, 1), RP_ERROR_INVALID_ARGUMENT, {"zero length"}));
  EXPECT_TRUE(fails_with(add(empty_, 0, -1, 0, -1, 1, 1, 1), RP_ERROR_INVALID_ARGUMENT, {"color[0]", "-1"}));
  EXPECT_TRUE(fails_with(add(empty_, 0, -1, 0, 1, kNan, 1, 1), RP_ERROR_INVALID_ARGUMENT, {"color[1]", "nan"}));
  EXPECT_TRUE(fails_with(add(empty_, 0, -1, 0, 1, 1, kInf, 1), RP_ERROR_INVALID_ARGUMENT, {"color[2]", "inf"}));
  EXPECT_TRUE(fails_with(add(empty_, 0, -1, 0, 1, 1, 1, -2), RP_ERROR_INVALID_ARGUMENT, {"intensity", "-2"}));
  EXPECT_TRUE(fails_with(add(empty_, 0, -1, 0, 1, 1, 1, kNan), RP_ERROR_INVALID_ARGUMENT, {"intensity", "nan"}));
  EXPECT_EQ(add(empty_, 0, -1e-3f, 0, 1, 1, 1, 1), RP_OK);  // any non-zero length
  EXPECT_TRUE(fails_with(add(scene_, 0, -1, 0, 1, 1, 1, 1), RP_ERROR_COMMITTED, {"committed"}));
}

TEST_F(CApiArgs, SetBackgroundAndCommitCheckTheirArguments) {
  EXPECT_TRUE(fails_with(rp_scene_set_background(nullptr, 0, 0, 0), RP_ERROR_INVALID_ARGUMENT, {"scene is NULL"}));
  EXPECT_TRUE(fails_with(rp_scene_set_background(empty_, kNan, 0, 0), RP_ERROR_INVALID_ARGUMENT, {"background[0]", "nan"}));
  EXPECT_TRUE(fails_with(rp_scene_set_background(empty_, 0, 0, -kInf), RP_ERROR_INVALID_ARGUMENT, {"background[2]", "-inf"}));
  EXPECT_TRUE(fails_with(rp_scene_set_background(scene_, 0, 0, 0), RP_ERROR_COMMITTED, {"rp_scene_set_background"}));
  EXPECT_TRUE(fails_with(rp_scene_commit(nullptr), RP_ERROR_INVALID_ARGUMENT, {"rp_scene_commit", "scene is NULL"}));
  EXPECT_TRUE(fails_with(rp_scene_commit(scene_), RP_ERROR_COMMITTED, {"rp_scene_commit", "already committed"}));
  EXPECT_EQ(rp_scene_commit(empty_), RP_OK);  // an empty scene is a valid scene
}

TEST_F(CApiArgs, TracingChecksHandleStateAndEnums) {
  Hits hits(rays_.size());
  std::vector<uint8_t> blocked(rays_.size(), 42);
  const RPrays view = rays_.c_view();
  RPhits out = hits.c_view();
  const std::size_t n = rays_.size();
  EXPECT_TRUE(fails_with(rp_intersect(nullptr, RP_ISA_AUTO, RP_METHOD_STABLE, n, &view, &out), RP_ERROR_INVALID_ARGUMENT, {"scene is NULL"}));
  EXPECT_TRUE(fails_with(rp_occluded(nullptr, RP_ISA_AUTO, RP_METHOD_STABLE, n, &view, blocked.data()), RP_ERROR_INVALID_ARGUMENT, {"scene is NULL"}));
  EXPECT_TRUE(fails_with(rp_intersect(empty_, RP_ISA_AUTO, RP_METHOD_STABLE, n, &view, &out), RP_ERROR_NOT_COMMITTED, {"not committed"}));
  EXPECT_TRUE(fails_with(rp_occluded(empty_, RP_ISA_AUTO, RP_METHOD_STABLE, n, &view, blocked.data()), RP_ERROR_NOT_COMMITTED, {"not committed"}));
  for (int bad : {-1, 4, 99}) {
    EXPECT_TRUE(fails_with(rp_intersect(scene_, RPisa(bad), RP_METHOD_STABLE, n, &view, &out), RP_ERROR_INVALID_ARGUMENT,
                           {"isa is", std::to_string(bad).c_str()}));
    EXPECT_TRUE(fails_with(rp_occluded(scene_, RP_ISA_AUTO, RPmethod(bad), n, &view, blocked.data()),
                           RP_ERROR_INVALID_ARGUMENT, {"method is", std::to_string(bad).c_str()}));
  }
  EXPECT_TRUE(fails_with(rp_intersect(scene_, RP_ISA_AUTO, RP_METHOD_STABLE, n, nullptr, &out), RP_ERROR_INVALID_ARGUMENT, {"rays is NULL"}));
  EXPECT_TRUE(fails_with(rp_intersect(scene_, RP_ISA_AUTO, RP_METHOD_STABLE, n, &view, nullptr), RP_ERROR_INVALID_ARGUMENT, {"hits is NULL"}));
  EXPECT_TRUE(fails_with(rp_occluded(scene_, RP_ISA_AUTO, RP_METHOD_STABLE, n, nullptr, blocked.data()), RP_ERROR_INVALID_ARGUMENT, {"rays is NULL"}));
  EXPECT_TRUE(fails_with(rp_occluded(scene_, RP_ISA_AUTO, RP_METHOD_STABLE, n, &view, nullptr), RP_ERROR_INVALID_ARGUMENT, {"occluded is null"}));
  RPhits no_t = out, no_sphere = out, half_normals = out;
  no_t.t = nullptr, no_sphere.sphere = nullptr, half_normals.ng_y = nullptr;
  EXPECT_TRUE(fails_with(rp_intersect(scene_, RP_ISA_AUTO, RP_METHOD_STABLE, n, &view, &no_t), RP_ERROR_INVALID_ARGUMENT, {"hits.t"}));
  EXPECT_TRUE(fails_with(rp_intersect(scene_, RP_ISA_AUTO, RP_METHOD_STABLE, n, &view, &no_sphere), RP_ERROR_INVALID_ARGUMENT, {"hits.sphere"}));
  EXPECT_TRUE(fails_with(rp_intersect(scene_, RP_ISA_AUTO, RP_METHOD_STABLE, n, &view, &half_normals), RP_ERROR_INVALID_ARGUMENT, {"ng_x, ng_y and ng_z"}));
  EXPECT_TRUE(hits.untouched());
  EXPECT_EQ(blocked, std::vector<uint8_t>(n, 42));
}

TEST_F(CApiArgs, UnsupportedOrMisconfiguredIsaIsRefused) {
  Hits hits(rays_.size());
  const RPrays view = rays_.c_view();
  RPhits out = hits.c_view();
  for (RPisa isa : kAllIsas) {
    if (rp_isa_supported(isa)) continue;
    EXPECT_TRUE(fails_with(rp_intersect(scene_, isa, RP_METHOD_STABLE, rays_.size(), &view, &out),
                           RP_ERROR_UNSUPPORTED_ISA, {isa_label(isa), "not supported"}));
  }
  // RP_ISA_AUTO follows RAYPACK_ISA; a bad value there is an error, not a guess.
  const char* saved = std::getenv("RAYPACK_ISA");
  const std::string saved_value = saved ? saved : "";
  setenv("RAYPACK_ISA", "sse9", 1);
  EXPECT_TRUE(fails_with(rp_intersect(scene_, RP_ISA_AUTO, RP_METHOD_STABLE, rays_.size(), &view, &out),
                         RP_ERROR_INVALID_ARGUMENT, {"RAYPACK_ISA", "sse9"}));
  if (saved) setenv("RAYPACK_ISA", saved_value.c_str(), 1);
  else unsetenv("RAYPACK_ISA");
  EXPECT_TRUE(hits.untouched());
}

TEST_F(CApiArgs, EveryRayFieldIsChecked) {
  const char* names[8] = {"org_x", "org_y", "org_z", "dir_x", "dir_y", "dir_z", "tnear", "tfar"};
  for (int k = 0; k < 8; ++k) {
    SCOPED_TRACE(names[k]);
    {  // a NULL array
      Rays rays = rays_;
      RPrays view = rays.c_view();
      const float** fields[8] = {&view.org_x, &view.org_y, &view.org_z, &view.dir_x,
                                 &view.dir_y, &view.dir_z, &view.tnear, &view.tfar};
      *fields[k] = nullptr;
      Hits hits(rays.size());
      RPhits out = hits.c_view();
      EXPECT_TRUE(fails_with(rp_intersect(scene_, RP_ISA_AUTO, RP_METHOD_STABLE, rays.size(), &view, &out),
                             RP_ERROR_INVALID_ARGUMENT, {(std::string("rays.") + names[k] + " is null").c_str()}));
      EXPECT_TRUE(hits.untouched());
    }
    // A NaN at index 13 (past the first packets); origins and directions must also be finite.
    std::vector<float> bad_values = {kNan};
    if (k < 6) bad_values.push_back(kInf);
    for (float bad : bad_values) {
      Rays rays = rays_;
      std::vector<float>* arrays[8] = {&rays.org_x, &rays.org_y, &rays.org_z, &rays.dir_x,
                                       &rays.dir_y, &rays.dir_z, &rays.tnear, &rays.tfar};
      (*arrays[k])[13] = bad;
      expect_both_fail(rays, RP_ERROR_INVALID_ARGUMENT,
                       {(std::string("rays.") + names[k] + "[13]").c_str(), std::isnan(bad) ? "nan" : "inf"});
    }
  }
  // Zero-length and absurdly long directions.
  for (float scale : {0.f, 1e-30f, 1e30f}) {
    Rays rays = rays_;
    rays.dir_x[6] = scale, rays.dir_y[6] = scale, rays.dir_z[6] = scale;
    expect_both_fail(rays, RP_ERROR_INVALID_ARGUMENT, {"direction 6", "length"});
  }
  // Infinite t limits are fine: [0, inf] and [-inf, inf].
  Rays rays = rays_;
  rays.tnear[0] = -kInf;
  Hits hits(rays.size());
  const RPrays view = rays.c_view();
  RPhits out = hits.c_view();
  EXPECT_EQ(rp_intersect(scene_, RP_ISA_AUTO, RP_METHOD_STABLE, rays.size(), &view, &out), RP_OK) << rp_last_error();
}

TEST_F(CApiArgs, RenderChecksEveryArgument) {
  RPcamera cam = {{0.f, 0.f, 20.f}, {0.f, 0.f, 0.f}, {0.f, 1.f, 0.f}, 40.f, 8, 6};
  std::vector<float> rgb(8 * 6 * 3, kMarkerFloat);
  auto render = [&](RPscene s, const RPcamera* c, RPisa isa, RPmethod m, int threads, float* out) {
    return rp_render(s, c, isa, m, 1, threads, out);
  };
  EXPECT_TRUE(fails_with(render(nullptr, &cam, RP_ISA_AUTO, RP_METHOD_STABLE, 0, rgb.data()), RP_ERROR_INVALID_ARGUMENT, {"rp_render", "scene is NULL"}));
  EXPECT_TRUE(fails_with(render(empty_, &cam, RP_ISA_AUTO, RP_METHOD_STABLE, 0, rgb.data()), RP_ERROR_NOT_COMMITTED, {"not committed"}));
  EXPECT_TRUE(fails_with(render(scene_, nullptr, RP_ISA_AUTO, RP_METHOD_STABLE, 0, rgb.data()), RP_ERROR_INVALID_ARGUMENT, {"camera is NULL"}));
  EXPECT_TRUE(fails_with(render(scene_, &cam, RP_ISA_AUTO, RP_METHOD_STABLE, 0, nullptr), RP_ERROR_INVALID_ARGUMENT, {"rgb is null"}));
  EXPECT_TRUE(fails_with(render(scene_, &cam, RPisa(7), RP_METHOD_STABLE, 0, rgb.data()), RP_ERROR_INVALID_ARGUMENT, {"isa is 7"}));
  EXPECT_TRUE(fails_with(render(scene_, &cam, RP_ISA_AUTO, RPmethod(-3), 0, rgb.data()), RP_ERROR_INVALID_ARGUMENT, {"method is -3"}));
  EXPECT_TRUE(fails_with(render(scene_, &cam, RP_ISA_AUTO, RP_METHOD_STABLE, -1, rgb.data()), RP_ERROR_INVALID_ARGUMENT, {"threads is -1"}));
  struct BadCamera {
    void (*spoil)(RPcamera&);
    const char* expect;
  };
  for (const BadCamera& bad : std::initializer_list<BadCamera>{
           {[](RPcamera& c) { c.pos[1] = std::numeric_limits<float>::quiet_NaN(); }, "camera.pos[1]"},
           {[](RPcamera& c) { c.look_at[2] = std::numeric_limits<float>::infinity(); }, "camera.look_at[2]"},
           {[](RPcamera& c) { c.up[0] = -std::numeric_limits<float>::infinity(); }, "camera.up[0]"},
           {[](RPcamera& c) { c.vfov_deg = 0.f; }, "vfov_deg"},
           {[](RPcamera& c) { c.vfov_deg = 180.f; }, "vfov_deg"},
           {[](RPcamera& c) { c.vfov_deg = std::numeric_limits<float>::quiet_NaN(); }, "vfov_deg"},
           {[](RPcamera& c) { c.width = 0; }, "width and height"},
           {[](RPcamera& c) { c.height = 0; }, "width and height"},
           {[](RPcamera& c) { c.width = 65536, c.height = 65536; }, "2^28"},
           {[](RPcamera& c) { c.look_at[0] = c.pos[0], c.look_at[1] = c.pos[1], c.look_at[2] = c.pos[2]; }, "look_at equals pos"},
           {[](RPcamera& c) { c.up[0] = 0.f, c.up[1] = 0.f, c.up[2] = -1.f; }, "parallel"},
           {[](RPcamera& c) { c.up[0] = 0.f, c.up[1] = 0.f, c.up[2] = 0.f; }, "camera.up"}}) {
    RPcamera spoiled = cam;
    bad.spoil(spoiled);
    EXPECT_TRUE(fails_with(render(scene_, &spoiled, RP_ISA_AUTO, RP_METHOD_STABLE, 0, rgb.data()),
                           RP_ERROR_INVALID_ARGUMENT, {"rp_render", bad.expect}));
  }
  EXPECT_EQ(rgb, std::vector<float>(rgb.size(), kMarkerFloat));
  EXPECT_EQ(render(scene_, &cam, RP_ISA_AUTO, RP_METHOD_STABLE, 0, rgb.data()), RP_OK) << rp_last_error();
}

TEST(CApiStatus, MessagesAreDistinctAndUnknownIsNamed) {
  std::vector<std::string> seen;
  for (RPstatus s : {RP_OK, RP_ERROR_INVALID_ARGUMENT, RP_ERROR_UNSUPPORTED_ISA, RP_ERROR_NOT_COMMITTED,
                     RP_ERROR_COMMITTED, RP_ERROR_OUT_OF_MEMORY, RP_ERROR_INTERNAL}) {
    const std::string m = rp_status_message(s);
    EXPECT_FALSE(m.empty());
    for (const std::string& other : seen) EXPECT_NE(m, other);
    seen.push_back(m);
  }
  EXPECT_EQ(int(RP_OK), 0);
  EXPECT_STREQ(rp_status_message(RPstatus(1234)), "unknown status");
  EXPECT_STREQ(rp_status_message(RPstatus(-1)), "unknown status");
}

TEST(CApiStatus, SuccessKeepsTheLastError) {
  ASSERT_EQ(rp_scene_commit(nullptr), RP_ERROR_INVALID_ARGUMENT);
  const std::string before = rp_last_error();
  RPscene scene = rp_scene_new();
  ASSERT_EQ(rp_scene_commit(scene), RP_OK);
  EXPECT_EQ(before, rp_last_error());
  rp_scene_release(scene);
}

TEST(CApiStatus, IsaQueries) {
  EXPECT_TRUE(rp_isa_supported(rp_best_isa()));
  EXPECT_NE(rp_best_isa(), RP_ISA_AUTO);
  EXPECT_EQ(rp_isa_supported(RPisa(-1)), 0);
  EXPECT_EQ(rp_isa_supported(RPisa(4)), 0);
  EXPECT_EQ(rp_isa_supported(RP_ISA_AUTO), 1);
}

}  // namespace
}  // namespace raypack::testing
