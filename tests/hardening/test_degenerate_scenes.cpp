// Degenerate scenes: empty, one sphere repeated a million times at one place
// (ties go to the lowest index), spheres all on one line, and running out of
// memory; judged against the __float128 reference and compared bit for bit
// across paths.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "hardening_support.hpp"

namespace raypack::testing {
namespace {

constexpr std::size_t kRepeats = 1000000;

TEST(DegenerateScene, EmptySceneMissesEverythingAndRendersBackground) {
  Scene scene;
  ASSERT_TRUE(scene.set_background(0.1f, 0.2f, 0.3f).ok());
  ASSERT_TRUE(scene.commit().ok());
  EXPECT_EQ(scene.sphere_count(), 0u);
  Rays rays;
  for (int i = 0; i < 37; ++i) rays.add(ray(float(i), 0, 0, 0, 0, -1, -kInf, kInf));
  for (Isa isa : supported_isas()) {
    for (Method m : kMethods) {
      const Traced got = trace_both_accels(scene, isa, m, rays);
      for (std::size_t i = 0; i < rays.size(); ++i) {
        EXPECT_EQ(got.sphere[i], -1);
        EXPECT_EQ(got.t[i], kInf);
        EXPECT_EQ(got.occluded[i], 0);
      }
    }
    Camera cam;
    cam.width = 19, cam.height = 7;
    RenderOptions o;
    o.isa = isa;
    std::vector<float> rgb(19 * 7 * 3, -1.f);
    ASSERT_TRUE(render(scene, cam, o, rgb.data()).ok());
    for (std::size_t p = 0; p < rgb.size(); p += 3) {
      ASSERT_EQ(rgb[p], 0.1f);
      ASSERT_EQ(rgb[p + 1], 0.2f);
      ASSERT_EQ(rgb[p + 2], 0.3f);
    }
  }
}

Scene repeated_scene(std::size_t count, const Sphere& s) {
  std::vector<float> cx(count, s.center[0]), cy(count, s.center[1]), cz(count, s.center[2]);
  std::vector<float> r(count, s.radius), ar(count, 0.5f), ag(count, 0.25f), ab(count, 0.125f);
  Scene scene;
  EXPECT_TRUE(scene.add_spheres(count, cx.data(), cy.data(), cz.data(), r.data(), ar.data(), ag.data(), ab.data()).ok());
  DistantLight light;
  light.direction[0] = -0.3f, light.direction[1] = -1.f, light.direction[2] = -0.5f;
  EXPECT_TRUE(scene.add_distant_light(light).ok());
  EXPECT_TRUE(scene.commit().ok());
  return scene;
}

TEST(DegenerateScene, RepeatedSphereTiesGoToIndexZeroOnEveryPath) {
  Sphere s;
  s.center[2] = -4.f, s.radius = 1.5f;
  const Scene scene = repeated_scene(kRepeats, s);
  ASSERT_EQ(scene.sphere_count(), kRepeats);
  const std::vector<RefSphere> one = {sphere(0, 0, -4, 1.5f)};
  Rays rays;
  for (int i = 0; i < 21; ++i) rays.add(ray(0, 0, 0, 0.05f * float(i - 10), 0.03f * float(i % 5), -1));
  rays.add(ray(0, 0, -4, 0, 1, 0));  // from the shared centre
  for (Isa isa : supported_isas()) {
    for (Method m : {Method::Stable, Method::Precise}) {
      const Traced got = trace_both_accels(scene, isa, m, rays);
      for (std::size_t i = 0; i < rays.size(); ++i) {
        if (got.sphere[i] >= 0) {
          EXPECT_EQ(got.sphere[i], 0) << isa_name(isa) << " ray " << i;
        }
        // Judged as if the scene held the sphere once: the copies change nothing.
        EXPECT_EQ(judge(got, i, rays.at(i), one, false), "") << isa_name(isa) << " ray " << i;
      }
    }
  }
}

TEST(DegenerateScene, RepeatedSphereRendersLikeOneSphere) {
  // Every copy sits where sphere 0 is, so the image (shading, shadows, ties)
  // must be the one-sphere image bit for bit, on every path.
  Sphere s;
  s.center[2] = -4.f, s.radius = 1.5f;
  const Scene many = repeated_scene(kRepeats, s);
  const Scene one = repeated_scene(1, s);
  Camera cam;
  cam.width = 24, cam.height = 16;
  for (Isa isa : supported_isas()) {
    RenderOptions o;
    o.isa = isa;
    std::vector<float> a(24 * 16 * 3), b(24 * 16 * 3);
    ASSERT_TRUE(render(many, cam, o, a.data()).ok());
    ASSERT_TRUE(render(one, cam, o, b.data()).ok());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0) << isa_name(isa);
  }
}

TEST(DegenerateScene, SpheresOnOneLine) {
  // 2,000 touching spheres along the z axis (and their copies, offset on x,
  // that only just do not touch): rays along the line, across it, and from
  // inside one of them.
  std::vector<RefSphere> spheres;
  for (int i = 0; i < 2000; ++i) spheres.push_back(sphere(0, 0, -2.f * float(i) - 10.f, 1.f));
  for (int i = 0; i < 2000; ++i) spheres.push_back(sphere(2.5f, 0, -2.f * float(i) - 10.f, 0.5f));
  Scene scene;
  build_scene(spheres, &scene);
  Rays rays;
  rays.add(ray(0, 0, 0, 0, 0, -1));                   // along the line: sphere 0
  rays.add(ray(0, 0, -4000, 0, 0, 1));                // along it from the far end
  rays.add(ray(0, 0, -1011, 0, 0, -1));               // from inside sphere 500 (centre -1010)
  rays.add(ray(0, 0, -1011, 0, 0, -1, 3.5f, 7.5f));   // a window over several spheres
  rays.add(ray(-10, 0, -1010, 1, 0, 0));              // across the line through a centre
  rays.add(ray(-10, 0, -1009, 1, 0, 0));              // across where two spheres touch
  rays.add(ray(0.999f, 0, 0, 0, 0, -1));              // grazing the whole line
  rays.add(ray(1.75f, 0, 0, 0, 0, -1));               // in the gap between the two lines
  rays.add(ray(0, 0, 0, 0.0005f, 0.0001f, -1));       // slowly leaving the line
  for (Method m : kMethods) {
    const Traced scalar = trace_both_accels(scene, Isa::Scalar, m, rays);
    for (Isa isa : supported_isas()) {
      const Traced got = isa == Isa::Scalar ? scalar : trace_both_accels(scene, isa, m, rays);
      EXPECT_TRUE(same_bits(got, scalar)) << isa_name(isa) << " " << method_name(m) << " differs from scalar";
      if (m != Method::Stable && m != Method::Precise) continue;
      for (std::size_t i = 0; i < rays.size(); ++i) {
        // Ray 5 passes where two spheres touch (a tangency), ray 6 grazes: misses allowed.
        EXPECT_EQ(judge(got, i, rays.at(i), spheres, i == 5 || i == 6), "")
            << isa_name(isa) << " " << method_name(m) << " ray " << i;
      }
    }
  }
}

/// Bytes of address space this process has mapped (/proc/self/statm).
std::size_t mapped_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0;
  statm >> pages;
  return pages * std::size_t(sysconf(_SC_PAGESIZE));
}

bool limit_address_space(rlim_t bytes) {
  rlimit r{};
  if (getrlimit(RLIMIT_AS, &r) != 0) return false;
  r.rlim_cur = bytes == RLIM_INFINITY ? r.rlim_max : bytes;
  return setrlimit(RLIMIT_AS, &r) == 0;
}

/// The child of the death test below: exits 0 when every step went as the
/// API promises, or with the number of the step that did not (and says why).
[[noreturn]] void out_of_memory_child() {
  constexpr std::size_t n = 2000000;
  std::vector<float> cx(n), cy(n), cz(n), r(n, 0.001f);
  for (std::size_t i = 0; i < n; ++i)  // distinct spheres, so none collapse as duplicates
    cx[i] = float(i % 2000) * 0.01f, cy[i] = float(i / 2000) * 0.01f, cz[i] = -5.f;
  Scene scene;
  if (!scene.add_spheres(n, cx.data(), cy.data(), cz.data(), r.data()).ok()) std::_Exit(2);
  // From here on only 16 MB more may be mapped: commit needs 72 MB for the SoA copy alone.
  if (!limit_address_space(mapped_bytes() + (16u << 20))) std::_Exit(3);
  const Status commit = scene.commit();
  if (commit.code != StatusCode::OutOfMemory || commit.message.find("out of memory") == std::string::npos) {
    std::fprintf(stderr, "commit under the limit: code %d, '%s'\n", int(commit.code), commit.message.c_str());
    std::_Exit(4);
  }
  const Status more = scene.add_spheres(n, cx.data(), cy.data(), cz.data(), r.data());
  if (more.code != StatusCode::OutOfMemory || scene.sphere_count() != n) {
    std::fprintf(stderr, "add under the limit: code %d, %zu spheres\n", int(more.code), scene.sphere_count());
    std::_Exit(5);
  }
  // With the limit lifted the same scene commits and renders: nothing was left half-done.
  if (!limit_address_space(RLIM_INFINITY)) std::_Exit(6);
  if (!scene.commit().ok()) std::_Exit(7);
  Camera cam;
  cam.width = 8, cam.height = 8;
  std::vector<float> rgb(8 * 8 * 3);
  if (!render(scene, cam, RenderOptions{}, rgb.data()).ok()) std::_Exit(8);
  std::_Exit(0);
}

// g++ says it builds with AddressSanitizer by a macro, clang by a feature test.
#if defined(__SANITIZE_ADDRESS__)
#define RAYPACK_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RAYPACK_TEST_UNDER_ASAN 1
#endif
#endif

TEST(DegenerateScene, OutOfMemoryIsAStatusAndTheSceneStaysUsable) {
#if defined(RAYPACK_TEST_UNDER_ASAN)
  GTEST_SKIP() << "AddressSanitizer maps its shadow memory up front and aborts when an address-space "
                  "limit refuses more; the limit would test ASan, not raypack";
#else
  ::testing::FLAGS_gtest_death_test_style = "threadsafe";
  EXPECT_EXIT(out_of_memory_child(), ::testing::ExitedWithCode(0), "");
#endif
}

}  // namespace
}  // namespace raypack::testing
