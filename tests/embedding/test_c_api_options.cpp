// The options calls of the C API (rp_options_init, rp_intersect_with,
// rp_occluded_with, rp_render_with): every bad field is refused by name and
// value with nothing written, and streams traced on any number of threads
// give the bits of the one-thread call, ray for ray.
#include <gtest/gtest.h>

#include <cstring>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include "c_api_fixtures.hpp"

namespace raypack::testing {
namespace {

::testing::AssertionResult refused(RPstatus status, std::initializer_list<const char*> parts) {
  if (status != RP_ERROR_INVALID_ARGUMENT)
    return ::testing::AssertionFailure() << "status " << int(status) << ", last error: " << rp_last_error();
  const std::string message = rp_last_error();
  for (const char* part : parts)
    if (message.find(part) == std::string::npos)
      return ::testing::AssertionFailure() << "message '" << message << "' lacks '" << part << "'";
  return ::testing::AssertionSuccess();
}

uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

TEST(CApiOptions, InitSetsTheDocumentedDefaults) {
  RPoptions o;
  std::memset(&o, 0x5a, sizeof o);
  rp_options_init(&o);
  EXPECT_EQ(o.isa, RP_ISA_AUTO);
  EXPECT_EQ(o.method, RP_METHOD_STABLE);
  EXPECT_EQ(o.accel, RP_ACCEL_AUTO);
  EXPECT_EQ(o.threads, 0u);
  EXPECT_EQ(o.shading, RP_SHADING_LAMBERT);
  EXPECT_EQ(o.shadows, 1);
  rp_options_init(nullptr);  // ignored
}

class CApiOptionsArgs : public ::testing::Test {
 protected:
  void SetUp() override {
    spheres_ = random_spheres(5, 41);
    scene_ = make_c_scene(spheres_);
    rays_ = random_rays(20, 42);
    camera_ = {{0.f, 0.f, 20.f}, {0.f, 0.f, 0.f}, {0.f, 1.f, 0.f}, 50.f, 8, 6};
  }
  void TearDown() override { rp_scene_release(scene_); }

  /// All three calls refuse `options` naming every one of `parts`, and write nothing.
  void expect_refused(const RPoptions* options, std::initializer_list<const char*> parts) {
    Hits hits(rays_.size());
    std::vector<uint8_t> blocked(rays_.size(), 42);
    std::vector<float> rgb(8 * 6 * 3, kMarkerFloat);
    const RPrays view = rays_.c_view();
    RPhits out = hits.c_view();
    EXPECT_TRUE(refused(rp_intersect_with(scene_, options, rays_.size(), &view, &out), parts));
    EXPECT_NE(std::string(rp_last_error()).find("rp_intersect_with"), std::string::npos) << rp_last_error();
    EXPECT_TRUE(hits.untouched());
    EXPECT_TRUE(refused(rp_occluded_with(scene_, options, rays_.size(), &view, blocked.data()), parts));
    EXPECT_NE(std::string(rp_last_error()).find("rp_occluded_with"), std::string::npos) << rp_last_error();
    EXPECT_EQ(blocked, std::vector<uint8_t>(rays_.size(), 42));
    EXPECT_TRUE(refused(rp_render_with(scene_, &camera_, options, rgb.data()), parts));
    EXPECT_NE(std::string(rp_last_error()).find("rp_render_with"), std::string::npos) << rp_last_error();
    EXPECT_EQ(rgb, std::vector<float>(rgb.size(), kMarkerFloat));
  }

  Spheres spheres_;
  RPscene scene_ = nullptr;
  Rays rays_;
  RPcamera camera_;
};

TEST_F(CApiOptionsArgs, NullOptionsIsRefused) { expect_refused(nullptr, {"options is NULL"}); }

TEST_F(CApiOptionsArgs, EveryUnknownFieldValueIsNamed) {
  struct Case {
    void (*spoil)(RPoptions*);
    const char* expected;
  };
  const Case cases[] = {
      {[](RPoptions* o) { o->isa = RPisa(4); }, "options.isa is 4"},
      {[](RPoptions* o) { o->isa = RPisa(-1); }, "options.isa is -1"},
      {[](RPoptions* o) { o->method = RPmethod(4); }, "options.method is 4"},
      {[](RPoptions* o) { o->method = RPmethod(-3); }, "options.method is -3"},
      {[](RPoptions* o) { o->accel = RPaccel(3); }, "options.accel is 3"},
      {[](RPoptions* o) { o->accel = RPaccel(-1); }, "options.accel is -1"},
      {[](RPoptions* o) { o->shading = RPshading(2); }, "options.shading is 2"},
      {[](RPoptions* o) { o->shading = RPshading(-7); }, "options.shading is -7"},
      {[](RPoptions* o) { o->shadows = 2; }, "options.shadows is 2 (must be 0 or 1)"},
      {[](RPoptions* o) { o->shadows = -1; }, "options.shadows is -1 (must be 0 or 1)"},
  };
  for (const Case& c : cases) {
    RPoptions o;
    rp_options_init(&o);
    c.spoil(&o);
    SCOPED_TRACE(c.expected);
    expect_refused(&o, {c.expected});
  }
}

TEST_F(CApiOptionsArgs, SceneAndArraysAreChecked) {
  RPoptions o;
  rp_options_init(&o);
  Hits hits(rays_.size());
  RPhits out = hits.c_view();
  const RPrays view = rays_.c_view();
  std::vector<uint8_t> blocked(rays_.size());
  EXPECT_TRUE(refused(rp_intersect_with(nullptr, &o, rays_.size(), &view, &out), {"scene is NULL"}));
  EXPECT_TRUE(refused(rp_intersect_with(scene_, &o, rays_.size(), nullptr, &out), {"rays is NULL"}));
  EXPECT_TRUE(refused(rp_intersect_with(scene_, &o, rays_.size(), &view, nullptr), {"hits is NULL"}));
  EXPECT_TRUE(refused(rp_occluded_with(scene_, &o, rays_.size(), &view, nullptr), {"occluded"}));
  EXPECT_TRUE(refused(rp_render_with(scene_, nullptr, &o, nullptr), {"camera is NULL"}));
  RPscene open = rp_scene_new();
  EXPECT_EQ(rp_intersect_with(open, &o, rays_.size(), &view, &out), RP_ERROR_NOT_COMMITTED);
  EXPECT_EQ(rp_render_with(open, &camera_, &o, nullptr), RP_ERROR_NOT_COMMITTED);
  rp_scene_release(open);
  // A NaN ray is refused by its index whatever the thread count (the
  // rays are checked before the stream is split).
  Rays bad = random_rays(9000, 5);
  bad.dir_y[7001] = std::numeric_limits<float>::quiet_NaN();
  bad.org_x[8500] = std::numeric_limits<float>::infinity();
  const RPrays bad_view = bad.c_view();
  Hits many(bad.size());
  RPhits many_out = many.c_view();
  for (uint32_t threads : {1u, 2u, 0u}) {
    o.threads = threads;
    EXPECT_TRUE(refused(rp_intersect_with(scene_, &o, bad.size(), &bad_view, &many_out), {"rays.dir_y[7001] is nan"}));
    EXPECT_TRUE(many.untouched());
  }
  // Streams of several chunks are checked on the call's threads, a chunk
  // each: the first bad ray is still the one named, wherever the later
  // ones lie, and nothing is written.
  Rays chunked = random_rays(5 * 16384 + 77, 6);
  chunked.tfar[4 * 16384 + 5] = std::numeric_limits<float>::quiet_NaN();
  chunked.dir_x[3 * 16384 + 9] = std::numeric_limits<float>::infinity();
  chunked.org_z[2 * 16384 + 1] = -std::numeric_limits<float>::infinity();
  const RPrays chunked_view = chunked.c_view();
  Hits chunked_hits(chunked.size());
  RPhits chunked_out = chunked_hits.c_view();
  std::vector<uint8_t> chunked_blocked(chunked.size(), 9);
  const std::string first = "rays.org_z[" + std::to_string(2 * 16384 + 1) + "] is -inf";
  for (uint32_t threads : {1u, 2u, 3u, 0u}) {
    o.threads = threads;
    EXPECT_TRUE(refused(rp_intersect_with(scene_, &o, chunked.size(), &chunked_view, &chunked_out), {first.c_str()}));
    EXPECT_TRUE(chunked_hits.untouched());
    EXPECT_TRUE(refused(rp_occluded_with(scene_, &o, chunked.size(), &chunked_view, chunked_blocked.data()),
                        {first.c_str()}));
    EXPECT_EQ(chunked_blocked, std::vector<uint8_t>(chunked.size(), 9));
  }
}

// A stream whose chunks each start from one point, but not from one point
// all together, is no one-origin stream on any thread count: brute force's
// camera constants would be built for ray 0's origin only.
TEST(CApiOptionsThreads, ChunksFromDifferentOriginsAreNoOneOriginStream) {
  const Spheres spheres = random_spheres(40, 4);
  RPscene scene = make_c_scene(spheres);
  const std::size_t count = 4 * 16384;
  Rays rays = random_rays(count, 12);
  for (std::size_t i = 0; i < count; ++i) {
    const float shift = i < count / 2 ? 0.f : 3.f;
    rays.org_x[i] = shift, rays.org_y[i] = 1.f - shift, rays.org_z[i] = 20.f;
  }
  const RPrays view = rays.c_view();
  RPoptions o;
  rp_options_init(&o);
  o.accel = RP_ACCEL_BRUTE, o.threads = 1;
  Hits ref(count);
  RPhits ref_out = ref.c_view();
  ASSERT_EQ(rp_intersect_with(scene, &o, count, &view, &ref_out), RP_OK) << rp_last_error();
  for (uint32_t threads : {2u, 4u}) {
    o.threads = threads;
    Hits hits(count);
    RPhits out = hits.c_view();
    ASSERT_EQ(rp_intersect_with(scene, &o, count, &view, &out), RP_OK) << rp_last_error();
    std::size_t differ = 0;
    for (std::size_t i = 0; i < count; ++i) differ += hits.sphere[i] != ref.sphere[i] || bits(hits.t[i]) != bits(ref.t[i]);
    EXPECT_EQ(differ, 0u) << "threads " << threads;
  }
  rp_scene_release(scene);
}

/// The stream of the thread tests: incoherent rays (random ranges, some
/// empty), rays that start inside spheres, and camera rays, in a count that
/// is a multiple of no chunk or packet width.
Rays mixed_rays(const Spheres& spheres, std::size_t count) {
  Rays r = random_rays(count, 77, 10.f);
  Rng rng{91};
  for (std::size_t i = 0; i < count; i += 5) {  // every fifth ray starts inside a sphere
    const std::size_t k = std::size_t(rng.next() % spheres.size());
    r.org_x[i] = spheres.cx[k] + 0.1f * spheres.radius[k];
    r.org_y[i] = spheres.cy[k] - 0.1f * spheres.radius[k];
    r.org_z[i] = spheres.cz[k];
  }
  const Rays cam = camera_rays(64, 48);
  for (std::size_t i = 0; i < cam.size() && i < count / 3; ++i) {
    const std::size_t j = count / 3 + i;
    r.org_x[j] = cam.org_x[i], r.org_y[j] = cam.org_y[i], r.org_z[j] = cam.org_z[i];
    r.dir_x[j] = cam.dir_x[i], r.dir_y[j] = cam.dir_y[i], r.dir_z[j] = cam.dir_z[i];
    r.tnear[j] = cam.tnear[i], r.tfar[j] = cam.tfar[i];
  }
  return r;
}

TEST(CApiOptionsThreads, EveryThreadCountGivesTheOneThreadBits) {
  const Spheres spheres = random_spheres(400, 3);
  RPscene scene = make_c_scene(spheres);
  for (std::size_t count : {std::size_t(0), std::size_t(1), std::size_t(17), std::size_t(16383),
                            std::size_t(16385), std::size_t(2 * 16384 + 13)}) {
    // One ray more than traced: the arrays are never NULL, even for count 0.
    const Rays rays = mixed_rays(spheres, count + 1);
    const RPrays view = rays.c_view();
    for (RPisa isa : kAllIsas) {
      if (!rp_isa_supported(isa)) continue;
      for (RPmethod method : {RP_METHOD_STABLE, RP_METHOD_PRECISE}) {
        // The one-thread answer of the original calls, brute force.
        Hits ref(count + 1);
        std::vector<uint8_t> ref_blocked(count + 1, 9);
        RPhits ref_out = ref.c_view();
        RPoptions o;
        rp_options_init(&o);
        o.isa = isa, o.method = method, o.accel = RP_ACCEL_BRUTE, o.threads = 1;
        ASSERT_EQ(rp_intersect_with(scene, &o, count, &view, &ref_out), RP_OK) << rp_last_error();
        ASSERT_EQ(rp_occluded_with(scene, &o, count, &view, ref_blocked.data()), RP_OK) << rp_last_error();
        for (RPaccel accel : {RP_ACCEL_AUTO, RP_ACCEL_BRUTE, RP_ACCEL_BVH})
          for (uint32_t threads : {1u, 2u, 3u, 0u, 64u}) {
            SCOPED_TRACE(std::string(isa_label(isa)) + " " + method_label(method) + " accel " +
                         std::to_string(int(accel)) + " threads " + std::to_string(threads) + " count " +
                         std::to_string(count));
            o.accel = accel, o.threads = threads;
            Hits hits(count + 1);
            std::vector<uint8_t> blocked(count + 1, 9);
            RPhits out = hits.c_view();
            ASSERT_EQ(rp_intersect_with(scene, &o, count, &view, &out), RP_OK) << rp_last_error();
            ASSERT_EQ(rp_occluded_with(scene, &o, count, &view, blocked.data()), RP_OK) << rp_last_error();
            std::size_t differ = 0;
            for (std::size_t i = 0; i < count; ++i)
              differ += hits.sphere[i] != ref.sphere[i] || bits(hits.t[i]) != bits(ref.t[i]) ||
                        bits(hits.ng_x[i]) != bits(ref.ng_x[i]) || bits(hits.ng_y[i]) != bits(ref.ng_y[i]) ||
                        bits(hits.ng_z[i]) != bits(ref.ng_z[i]) || blocked[i] != ref_blocked[i];
            EXPECT_EQ(differ, 0u);
            EXPECT_TRUE(hits.sphere[count] == kMarkerId && blocked[count] == 9) << "wrote past the stream";
          }
      }
    }
  }
  rp_scene_release(scene);
}

TEST(CApiOptionsThreads, TheOptionsCallsEqualTheOriginalCalls) {
  const Spheres spheres = random_spheres(300, 8);
  RPscene scene = make_c_scene(spheres);
  const Rays rays = mixed_rays(spheres, 5000);
  const RPrays view = rays.c_view();
  Hits a(rays.size()), b(rays.size());
  RPhits out_a = a.c_view(), out_b = b.c_view();
  std::vector<uint8_t> blocked_a(rays.size()), blocked_b(rays.size());
  ASSERT_EQ(rp_intersect(scene, RP_ISA_AUTO, RP_METHOD_STABLE, rays.size(), &view, &out_a), RP_OK);
  ASSERT_EQ(rp_occluded(scene, RP_ISA_AUTO, RP_METHOD_STABLE, rays.size(), &view, blocked_a.data()), RP_OK);
  RPoptions o;
  rp_options_init(&o);
  ASSERT_EQ(rp_intersect_with(scene, &o, rays.size(), &view, &out_b), RP_OK) << rp_last_error();
  ASSERT_EQ(rp_occluded_with(scene, &o, rays.size(), &view, blocked_b.data()), RP_OK) << rp_last_error();
  EXPECT_EQ(a.sphere, b.sphere);
  EXPECT_EQ(0, std::memcmp(a.t.data(), b.t.data(), a.t.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(a.ng_x.data(), b.ng_x.data(), a.ng_x.size() * sizeof(float)));
  EXPECT_EQ(blocked_a, blocked_b);

  // rp_render_with is rp_render with the same choices, on any thread count,
  // and honours shading and the acceleration structure.
  const RPcamera camera = {{0.f, 0.f, 20.f}, {0.f, 0.f, 0.f}, {0.f, 1.f, 0.f}, 50.f, 96, 64};
  std::vector<float> image(96 * 64 * 3), with(96 * 64 * 3);
  for (int shadows : {0, 1}) {
    ASSERT_EQ(rp_render(scene, &camera, RP_ISA_AUTO, RP_METHOD_STABLE, shadows, 1, image.data()), RP_OK);
    for (RPaccel accel : {RP_ACCEL_AUTO, RP_ACCEL_BRUTE, RP_ACCEL_BVH})
      for (uint32_t threads : {1u, 2u, 0u}) {
        o.shadows = shadows, o.accel = accel, o.threads = threads;
        ASSERT_EQ(rp_render_with(scene, &camera, &o, with.data()), RP_OK) << rp_last_error();
        EXPECT_EQ(0, std::memcmp(image.data(), with.data(), image.size() * sizeof(float)))
            << "shadows " << shadows << " accel " << int(accel) << " threads " << threads;
      }
  }
  o.shading = RP_SHADING_FACING;
  ASSERT_EQ(rp_render_with(scene, &camera, &o, with.data()), RP_OK) << rp_last_error();
  raypack::Scene cpp = make_cpp_scene(spheres);
  raypack::Options facing;
  facing.shading = raypack::Shading::Facing;
  std::vector<float> cpp_image(with.size());
  ASSERT_TRUE(raypack::render(cpp, {{0.f, 0.f, 20.f}, {0.f, 0.f, 0.f}, {0.f, 1.f, 0.f}, 50.f, 96, 64}, facing,
                              cpp_image.data())
                  .ok());
  EXPECT_EQ(0, std::memcmp(cpp_image.data(), with.data(), with.size() * sizeof(float)));
  EXPECT_NE(0, std::memcmp(image.data(), with.data(), with.size() * sizeof(float)));
  rp_scene_release(scene);
}

}  // namespace
}  // namespace raypack::testing
