// Replays the fuzz targets' seed corpus and every input they ever broke on
// (tests/fuzz/corpus/<target>/, tests/fuzz/regressions/<target>/) through the
// same entry points, built with g++: a fixed finding stays fixed.
#include <gtest/gtest.h>

#include <cfloat>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz_targets.hpp"
#include "hardening_support.hpp"
#include "scenes/scene_file.hpp"

namespace raypack::testing {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs(const char* target) {
  std::vector<fs::path> out;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(RAYPACK_FUZZ_DIR) / kind / target;
    if (!fs::is_directory(dir)) continue;
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) out.push_back(e.path());
  }
  return out;
}

std::vector<uint8_t> read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A broken invariant aborts inside the target (as libFuzzer needs); here the
// abort is caught by a death test so the failing input is named.
void replay(const char* target, int (*entry)(const uint8_t*, std::size_t)) {
  const std::vector<fs::path> files = inputs(target);
  ASSERT_FALSE(files.empty()) << "no seed corpus for " << target << " under " << RAYPACK_FUZZ_DIR;
  for (const fs::path& f : files) {
    const std::vector<uint8_t> bytes = read_all(f);
    EXPECT_EXIT((entry(bytes.data(), bytes.size()), std::exit(0)), ::testing::ExitedWithCode(0), "")
        << f.string();
  }
}

// Found by fuzz_scene_file: a number beyond double's range made nlohmann-json
// throw out_of_range (not parse_error) from json::parse; the loader let it
// escape and `raypack render` died in std::terminate.
TEST(FuzzRegressions, SceneFileNumberOutOfDoubleRange) {
  for (const char* text : {"{\"spheres\":[{\"center\":[1e400,0,0],\"radius\":1}]}",
                           "{\"camera\":{\"width\":184461e383720368580}}", "[-1e99999]"}) {
    tools::SceneDesc desc;
    std::string error;
    bool parsed = true;
    EXPECT_NO_THROW(parsed = tools::parse_scene_json(text, &desc, &error)) << text;
    EXPECT_FALSE(parsed) << text;
    EXPECT_FALSE(error.empty()) << text;
  }
}

// Found by fuzz_c_api: spheres whose centroid sums (lo + hi = 2c) or bounds
// overflow to infinity gave the BVH builder NaN bin positions, and int(NaN)
// (undefined; INT_MIN on x86) indexed its bin array far out of bounds
// (kernel/src/bvh/build.cpp, find_split).
TEST(FuzzRegressions, BvhBuildWithInfiniteBounds) {
  const std::vector<RefSphere> spheres = {
      testing::sphere(3e38f, 0, 0, 1),  testing::sphere(0, 0, -5, 1),      testing::sphere(-3e38f, 1, 2, 1e18f),
      testing::sphere(1, 1, -6, 1),     testing::sphere(0, FLT_MAX, 0, 1), testing::sphere(2, 0, -5, 0.5f),
      testing::sphere(0, 0, -FLT_MAX, 1e18f), testing::sphere(FLT_MAX, FLT_MAX, FLT_MAX, 1)};
  Scene scene;
  Status added;
  for (const RefSphere& q : spheres) {
    Sphere s;
    for (int k = 0; k < 3; ++k) s.center[k] = q.center[k];
    s.radius = q.radius;
    if (added.ok()) added = scene.add_sphere(s);
  }
  // Refusing such spheres at the boundary is an answer too.
  if (!added.ok()) GTEST_SKIP() << "spheres refused: " << added.message;
  ASSERT_TRUE(scene.commit().ok());
  Rays rays;
  for (int i = 0; i < 20; ++i) rays.add(testing::ray(0.1f * float(i), 0, 0, 0, 0, -1));
  // The BVH must find what brute force finds, on every path.
  for (Isa isa : supported_isas()) {
    std::vector<float> t[2];
    std::vector<int32_t> id[2];
    const Accel accels[2] = {Accel::Brute, Accel::Bvh};
    for (int a = 0; a < 2; ++a) {
      t[a].assign(rays.size(), -1.f), id[a].assign(rays.size(), -2);
      const Status s = intersect(scene, isa, Method::Stable, accels[a], rays.size(), rays.view(),
                                 HitStream{t[a].data(), id[a].data()});
      EXPECT_TRUE(s.ok()) << s.message;
    }
    EXPECT_EQ(id[0], id[1]) << isa_name(isa);
    for (std::size_t i = 0; i < rays.size(); ++i) EXPECT_EQ(bits(t[0][i]), bits(t[1][i])) << isa_name(isa) << " ray " << i;
  }
}

// Found by fuzz_c_api (regressions/c_api/c_api_negative_tfar_nextafter-*):
// the stream's inclusive tfar becomes an exclusive tmax one float above it,
// and the SIMD paths took that float from xsimd 8.1's batch nextafter, which
// steps negative numbers down. A ray with tnear = tfar = -4 exactly at a hit
// was a hit on the scalar path and a miss on AVX2 and AVX-512.
TEST(FuzzRegressions, NegativeTfarStaysInclusive) {
  Scene scene;
  Sphere s;
  s.center[0] = -3.125f, s.center[1] = 0x1.8c8c8cp-123f, s.center[2] = 1e10f;
  s.radius = 1e10f;
  ASSERT_TRUE(scene.add_sphere(s).ok());
  ASSERT_TRUE(scene.commit().ok());
  Rays rays;
  rays.add(testing::ray(-16, -16, -16, -4, -4, -4, -4, -4));
  for (Accel accel : {Accel::Brute, Accel::Bvh}) {
    std::vector<float> t(1);
    std::vector<int32_t> id(1);
    // The exact near root is t = -4 - 1.2e-10 (computed to 60 digits), which
    // rounds to -4: precise reports it there; every path must give its bits.
    ASSERT_TRUE(intersect(scene, Isa::Scalar, Method::Precise, accel, 1, rays.view(), HitStream{t.data(), id.data()}).ok());
    EXPECT_EQ(id[0], 0);
    EXPECT_EQ(t[0], -4.f);
    for (Isa isa : supported_isas()) {
      std::vector<float> t2(1);
      std::vector<int32_t> id2(1);
      ASSERT_TRUE(intersect(scene, isa, Method::Precise, accel, 1, rays.view(), HitStream{t2.data(), id2.data()}).ok());
      EXPECT_EQ(id2[0], id[0]) << isa_name(isa);
      EXPECT_EQ(bits(t2[0]), bits(t[0])) << isa_name(isa);
    }
  }
}

// Found by fuzz_c_api (regressions/c_api/avx512_negated_zero_t-*): a ray
// starting on a sphere of radius 1e10 at right angles to its normal has
// b = disc = 0, so the stable root is -(0 + 0). xsimd 8.1's AVX-512 unary
// minus is 0 - v and gave t = +0 where scalar and AVX2 give -0.
TEST(FuzzRegressions, NegatedZeroSameOnEveryPath) {
  Scene scene;
  Sphere s;
  s.center[0] = s.center[1] = s.center[2] = s.radius = 1e10f;
  ASSERT_TRUE(scene.add_sphere(s).ok());
  ASSERT_TRUE(scene.commit().ok());
  Rays rays;
  rays.add(testing::ray(1e10f, 1e10f, -6.3125f, 100, 100, 0, 0, 0x1.b7cdfep-34f));
  for (Method method : kMethods) {
    const Traced scalar = trace_both_accels(scene, Isa::Scalar, method, rays);
    for (Isa isa : supported_isas())
      EXPECT_TRUE(same_bits(trace_both_accels(scene, isa, method, rays), scalar))
          << isa_name(isa) << " " << method_name(method) << ": t " << scalar.t[0];
  }
}

// Found by fuzz_c_api (regressions/c_api/naive_normal_at_centre-*): a sphere
// of radius 1e-10 seen from 2.3 away, aimed at its centre. The naive and
// geometric methods accept it (c = |f|² - r² lost r²) with the hit point
// computed at the centre itself, and normalize(P - C) was 0/0 = NaN.
TEST(FuzzRegressions, TextbookNormalsStayFiniteAtTheCentre) {
  Scene scene;
  Sphere s;
  s.center[0] = s.center[1] = s.center[2] = 5.8125f;
  s.radius = 0x1.b7cdfep-34f;
  ASSERT_TRUE(scene.add_sphere(s).ok());
  ASSERT_TRUE(scene.commit().ok());
  Rays rays;
  rays.add(testing::ray(4.5f, 4.5f, 4.5f, 4.5f, 4.5f, 4.5f));
  for (Isa isa : supported_isas())
    for (Method method : {Method::Naive, Method::Geometric}) {
      float t = 0, nx = 0, ny = 0, nz = 0;
      int32_t id = -2;
      ASSERT_TRUE(intersect(scene, isa, method, 1, rays.view(), HitStream{&t, &id, &nx, &ny, &nz}).ok());
      if (id < 0) continue;  // a miss is right too
      const double len2 = double(nx) * nx + double(ny) * ny + double(nz) * nz;
      EXPECT_NEAR(len2, 1.0, 1e-6) << isa_name(isa) << " " << method_name(method) << ": normal " << nx << " " << ny
                                   << " " << nz;
    }
}

TEST(FuzzRegressions, SceneFileCorpus) { replay("scene_file", fuzz::scene_file_one_input); }

TEST(FuzzRegressions, CApiCorpus) { replay("c_api", fuzz::c_api_one_input); }

}  // namespace
}  // namespace raypack::testing
