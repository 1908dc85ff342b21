// The ISA paths are built to give bit-identical results (-ffp-contract=off,
// the same operations in the same order): AVX2 and AVX-512 are compared with
// scalar bit for bit, for ray streams of every method and for renders.
#include <cstring>

#include "stream_fixtures.hpp"

namespace raypack::testing {
namespace {

class IsaIdentityTest : public ::testing::TestWithParam<Isa> {
 protected:
  void SetUp() override { RAYPACK_SKIP_IF_UNSUPPORTED(GetParam()); }
};

/// Rays of every kind the other tests use: random, random ranges, grazing,
/// and a count that leaves a partial packet at both widths.
StreamRays mixed_rays(const std::vector<Sphere>& spheres) {
  StreamRays rays = random_rays(777, 301);
  for (const StreamRays& more : {random_rays(301, 302, true), grazing_rays(spheres[0], 150, 1e-7, 303),
                                 grazing_rays(spheres[1], 100, 3e-6, 304)})
    for (std::size_t i = 0; i < more.size(); ++i) {
      const float o[3] = {more.ox[i], more.oy[i], more.oz[i]};
      const float d[3] = {more.dx[i], more.dy[i], more.dz[i]};
      rays.add(o, d, more.tnear[i], more.tfar[i]);
    }
  return rays;
}

TEST_P(IsaIdentityTest, StreamHitsEqualScalarBitForBit) {
  const std::vector<Sphere> spheres = random_spheres(37, 300);
  const Scene scene = stream_scene(spheres);
  const StreamRays rays = mixed_rays(spheres);
  ASSERT_NE(rays.size() % 16, 0u);
  for (Method method : kMethods) {
    SCOPED_TRACE(method_name(method));
    const StreamHits want = intersect_all(scene, Isa::Scalar, method, rays);
    const StreamHits got = intersect_all(scene, GetParam(), method, rays);
    std::size_t differing = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const bool same = got.sphere[i] == want.sphere[i] && float_bits(got.t[i]) == float_bits(want.t[i]) &&
                        float_bits(got.nx[i]) == float_bits(want.nx[i]) &&
                        float_bits(got.ny[i]) == float_bits(want.ny[i]) &&
                        float_bits(got.nz[i]) == float_bits(want.nz[i]);
      if (!same && ++differing <= 5)
        ADD_FAILURE() << "ray " << i << ": sphere " << got.sphere[i] << " vs " << want.sphere[i] << ", t "
                      << got.t[i] << " vs " << want.t[i] << ", n (" << got.nx[i] << ", " << got.ny[i] << ", "
                      << got.nz[i] << ") vs (" << want.nx[i] << ", " << want.ny[i] << ", " << want.nz[i] << ")";
    }
    EXPECT_EQ(differing, 0u);
  }
}

// Short streams: one partial packet, or a few full ones and a partial tail.
TEST_P(IsaIdentityTest, PartialStreamsEqualScalar) {
  const std::vector<Sphere> spheres = random_spheres(19, 320);
  const Scene scene = stream_scene(spheres);
  for (std::size_t count : {1u, 7u, 9u, 17u, 33u}) {
    SCOPED_TRACE("count " + std::to_string(count));
    const StreamRays rays = random_rays(count, 321 + count, count % 2 == 1);
    const StreamHits want = intersect_all(scene, Isa::Scalar, Method::Stable, rays);
    const StreamHits got = intersect_all(scene, GetParam(), Method::Stable, rays);
    for (std::size_t i = 0; i < count; ++i) {
      EXPECT_EQ(got.sphere[i], want.sphere[i]) << "ray " << i;
      EXPECT_EQ(float_bits(got.t[i]), float_bits(want.t[i])) << "ray " << i;
      EXPECT_EQ(float_bits(got.nx[i]), float_bits(want.nx[i])) << "ray " << i;
    }
    EXPECT_EQ(occluded_all(scene, GetParam(), Method::Stable, rays), occluded_all(scene, Isa::Scalar, Method::Stable, rays));
  }
}

TEST_P(IsaIdentityTest, OccludedEqualsScalar) {
  const std::vector<Sphere> spheres = random_spheres(37, 310);
  const Scene scene = stream_scene(spheres);
  const StreamRays rays = mixed_rays(spheres);
  for (Method method : kMethods) {
    SCOPED_TRACE(method_name(method));
    EXPECT_EQ(occluded_all(scene, GetParam(), method, rays), occluded_all(scene, Isa::Scalar, method, rays));
  }
}

void expect_render_equals_scalar(Isa isa, const tools::SceneDesc& desc, uint32_t width, uint32_t height) {
  const Scene scene = scene_of(desc);
  Camera camera = desc.camera;
  camera.width = width, camera.height = height;
  for (Method method : kMethods)
    for (Shading shading : {Shading::Lambert, Shading::Facing})
      for (bool shadows : {true, false}) {
        if (shading == Shading::Facing && !shadows) continue;
        SCOPED_TRACE(std::string(method_name(method)) + (shading == Shading::Facing ? " facing" : " lambert") +
                     (shadows ? "" : " no shadows"));
        RenderOptions options;
        options.method = method, options.shading = shading, options.shadows = shadows;
        options.threads = 2;
        options.isa = Isa::Scalar;
        const std::vector<float> want = render_image(scene, camera, options);
        options.isa = isa;
        const std::vector<float> got = render_image(scene, camera, options);
        ASSERT_EQ(got.size(), want.size());
        EXPECT_EQ(differing_floats(got, want), 0u);
      }
}

// 75x41: neither a multiple of the 16-pixel tiles nor of the 4x4 and 4x2
// packet blocks, so partial blocks at the right and bottom edges are covered.
TEST_P(IsaIdentityTest, DefaultSceneRenderEqualsScalar) {
  expect_render_equals_scalar(GetParam(), tools::default_scene(), 75, 41);
}

TEST_P(IsaIdentityTest, PointsSceneRenderEqualsScalar) {
  expect_render_equals_scalar(GetParam(), tools::points_scene(512, 1), 48, 37);
}

TEST_P(IsaIdentityTest, ManyLightsRenderEqualsScalar) {
  tools::SceneDesc desc = tools::default_scene();
  tools::SplitMix64 rng{77};
  desc.lights.clear();
  for (int i = 0; i < 50; ++i)
    desc.lights.push_back(light_along(rng.uniform(-1, 1), rng.uniform(-1, 0.2f), rng.uniform(-1, 1), 0.3f));
  expect_render_equals_scalar(GetParam(), desc, 40, 30);
}

INSTANTIATE_TEST_SUITE_P(Isas, IsaIdentityTest, ::testing::Values(Isa::Avx2, Isa::Avx512), IsaName());

}  // namespace
}  // namespace raypack::testing
