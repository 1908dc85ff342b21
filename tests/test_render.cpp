// raypack::render on every ISA path against the double reference renderer:
// the default scene, many lights, the facing ratio, empty scenes, and the
// camera convention of raypack.hpp checked on its own.
#include <algorithm>
#include <cmath>

#include "reference/ref_render.hpp"
#include "test_support.hpp"

namespace raypack::testing {
namespace {

// Pixel tolerance. The reference gives per pixel the range [low, high] a
// correct float kernel can reach (the float error of the normal, which grows
// towards silhouettes, and lights whose shadow ray grazes a sphere); outside
// it we allow 1e-6 absolute plus 2e-6 relative per channel for the rounding
// of the shading sums (values are up to about 2; a wrong cosine, albedo or
// 1/pi is off by far more).
constexpr double kAbsTol = 1e-6, kRelTol = 2e-6;
// Pixels whose primary ray the reference calls doubtful (within 1e-4
// relative of a silhouette, or two surfaces within 1e-4 of each other) may
// differ freely; they must stay few. Where only a shadow ray is doubtful
// (a shadow edge, judged with the float error of the hit point added), the
// pixel must lie between the reference with that light blocked and lit.
constexpr double kBand = 1e-4;
constexpr double kMaxDoubtfulFraction = 0.03;

class RenderTest : public ::testing::TestWithParam<Isa> {
 protected:
  void SetUp() override { RAYPACK_SKIP_IF_UNSUPPORTED(GetParam()); }
  RenderOptions options(Shading shading = Shading::Lambert, bool shadows = true) const {
    RenderOptions o;
    o.isa = GetParam(), o.shading = shading, o.shadows = shadows, o.threads = 2;
    return o;
  }
};

struct Comparison {
  std::size_t doubtful = 0, shadow_doubtful = 0, mismatched = 0;
  double worst = 0.0;  ///< largest |difference| on a pixel that is not doubtful
};

Comparison compare_with_reference(const tools::SceneDesc& desc, const Camera& camera,
                                  const RenderOptions& options) {
  const Scene scene = scene_of(desc);
  const std::vector<float> got = render_image(scene, camera, options);
  reference::RefShadeOptions ref_options;
  ref_options.shading = options.shading, ref_options.shadows = options.shadows, ref_options.band = kBand;
  const std::vector<reference::RefPixel> want = reference::ref_render(ref_scene_of(desc), camera, ref_options);
  Comparison c;
  for (std::size_t p = 0; p < want.size(); ++p) {
    if (want[p].doubtful) {
      ++c.doubtful;
      continue;
    }
    c.shadow_doubtful += want[p].shadow_doubtful;
    const double lo[3] = {want[p].low.x, want[p].low.y, want[p].low.z};
    const double hi[3] = {want[p].high.x, want[p].high.y, want[p].high.z};
    for (int k = 0; k < 3; ++k) {
      const double v = got[p * 3 + k];
      // Distance outside [low, high]; 0 inside (the usual case: low = high).
      const double diff = std::max({0.0, lo[k] - v, v - hi[k]});
      if (!want[p].shadow_doubtful) c.worst = std::max(c.worst, diff);
      if (diff > kAbsTol + kRelTol * std::fabs(hi[k]) && ++c.mismatched <= 5)
        ADD_FAILURE() << "pixel (" << p % camera.width << ", " << p / camera.width << ") channel " << k
                      << ": " << v << " vs reference [" << lo[k] << ", " << hi[k] << "]";
    }
  }
  EXPECT_EQ(c.mismatched, 0u);
  EXPECT_LE(double(c.doubtful), kMaxDoubtfulFraction * double(want.size()));
  return c;
}

Camera sized(Camera camera, uint32_t width, uint32_t height) {
  camera.width = width, camera.height = height;
  return camera;
}

TEST_P(RenderTest, DefaultSceneMatchesReference) {
  const tools::SceneDesc desc = tools::default_scene();
  const Comparison c = compare_with_reference(desc, sized(desc.camera, 160, 120), options());
  RecordProperty("doubtful_pixels", int(c.doubtful));
  RecordProperty("shadow_doubtful_pixels", int(c.shadow_doubtful));
  RecordProperty("worst_difference", std::to_string(c.worst));
}

TEST_P(RenderTest, DefaultSceneWithoutShadowsMatchesReference) {
  const tools::SceneDesc desc = tools::default_scene();
  compare_with_reference(desc, sized(desc.camera, 96, 72), options(Shading::Lambert, false));
}

TEST_P(RenderTest, FacingRatioMatchesReference) {
  const tools::SceneDesc desc = tools::default_scene();
  compare_with_reference(desc, sized(desc.camera, 96, 72), options(Shading::Facing));
}

TEST_P(RenderTest, FiftyLightsMatchReference) {
  tools::SceneDesc desc = tools::default_scene();
  tools::SplitMix64 rng{2024};
  desc.lights.clear();
  for (int i = 0; i < 50; ++i) {
    DistantLight l = light_along(rng.uniform(-1, 1), rng.uniform(-1, 0.3f), rng.uniform(-1, 1), rng.uniform(0.05f, 0.4f));
    l.color[0] = rng.uniform(0.2f, 1), l.color[1] = rng.uniform(0.2f, 1), l.color[2] = rng.uniform(0.2f, 1);
    desc.lights.push_back(l);
  }
  compare_with_reference(desc, sized(desc.camera, 64, 48), options());
}

// The workers fill the tiles no sphere reaches, a stretch of a band at a
// time: spheres with sky between and around them, an image whose sides are
// no multiple of the tile, and thread counts that split the bands unevenly
// all match the reference (the image starts as -1 everywhere).
TEST_P(RenderTest, SkyAroundSpheresMatchesReferenceOnAnyThreadCount) {
  tools::SceneDesc desc;
  desc.spheres = {sphere_at(-3.f, 0.5f, -10.f, 0.8f), sphere_at(0.f, -0.4f, -9.f, 1.f), sphere_at(2.5f, 1.f, -11.f, 0.6f)};
  desc.lights = {light_along(-1.f, -1.f, -1.f)};
  desc.background[0] = 0.3f, desc.background[1] = 0.6f, desc.background[2] = 0.9f;
  Camera camera;  // at the origin looking down -z
  camera.vfov_deg = 40.f;
  for (unsigned threads : {1u, 2u, 3u, 5u}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    RenderOptions o = options();
    o.threads = threads;
    compare_with_reference(desc, sized(camera, 141, 67), o);
  }
}

TEST_P(RenderTest, RandomSceneMatchesReference) {
  const tools::SceneDesc desc = tools::random_scene(64, 3);
  compare_with_reference(desc, sized(desc.camera, 80, 60), options());
}

TEST_P(RenderTest, EmptySceneIsBackground) {
  tools::SceneDesc desc;
  desc.background[0] = 0.25f, desc.background[1] = 0.5f, desc.background[2] = 0.75f;
  const Scene scene = scene_of(desc);
  const std::vector<float> rgb = render_image(scene, sized(desc.camera, 37, 19), options());
  for (std::size_t i = 0; i < rgb.size(); ++i) ASSERT_EQ(rgb[i], desc.background[i % 3]) << "float " << i;
}

// A sphere behind the camera (even a large one, and one enclosing the
// camera's backward half-space edge) is never seen: primary rays start at t = 0.
TEST_P(RenderTest, SphereBehindCameraIsNotSeen) {
  tools::SceneDesc desc;
  desc.spheres = {sphere_at(0, 0, 5, 1), sphere_at(0, 0, 30, 20)};
  desc.background[0] = 0.5f, desc.background[1] = 0.25f, desc.background[2] = 0.125f;
  const Scene scene = scene_of(desc);
  Camera camera;  // at the origin looking down -z
  camera.vfov_deg = 90.f;
  const std::vector<float> rgb = render_image(scene, sized(camera, 33, 17), options(Shading::Facing));
  for (std::size_t i = 0; i < rgb.size(); ++i) ASSERT_EQ(rgb[i], desc.background[i % 3]) << "float " << i;
}

TEST_P(RenderTest, StatsCountRays) {
  const tools::SceneDesc desc = tools::default_scene();
  const Scene scene = scene_of(desc);
  const Camera camera = sized(desc.camera, 40, 30);
  std::vector<float> rgb(40 * 30 * 3);
  RenderStats stats;
  ASSERT_TRUE(render(scene, camera, options(), rgb.data(), &stats).ok());
  EXPECT_EQ(stats.primary_rays, 1200u);
  EXPECT_EQ(stats.isa, GetParam());
  // One shadow ray per lit-side hit and light: the reference counts the same.
  const reference::RefScene ref = ref_scene_of(desc);
  const reference::RefCamera cam = reference::make_ref_camera(camera);
  std::size_t want = 0;
  for (uint32_t y = 0; y < 30; ++y)
    for (uint32_t x = 0; x < 40; ++x) {
      const reference::RefHit hit = reference::ref_nearest(ref.spheres, {cam.pos, reference::ref_pixel_dir(cam, x, y)});
      if (hit.sphere >= 0) want += dot(hit.normal, ref.lights[0].to_light) > 0.0;
    }
  EXPECT_NEAR(double(stats.shadow_rays), double(want), 0.01 * double(want) + 2.0);
  ASSERT_TRUE(render(scene, camera, options(Shading::Lambert, false), rgb.data(), &stats).ok());
  EXPECT_EQ(stats.shadow_rays, 0u);
}

// The camera convention, without the reference: a small sphere placed up and
// to the right of the view must land in the top-right quadrant (row 0 is the
// top, right = cross(forward, up)), for two different camera frames.
TEST_P(RenderTest, CameraConventionPutsSphereTopRight) {
  struct Case {
    float pos[3], look_at[3], up[3], sphere[3];
  };
  const Case cases[] = {
      // Looking down -z, up +y: right is +x.
      {{0, 0, 0}, {0, 0, -1}, {0, 1, 0}, {2, 1.5f, -10}},
      // Looking along +x, up +z: right = cross(+x, +z) = -y.
      {{1, 2, 3}, {5, 2, 3}, {0, 0, 1}, {11, 0.5f, 4.5f}},
  };
  for (const Case& c : cases) {
    tools::SceneDesc desc;
    desc.spheres = {sphere_at(c.sphere[0], c.sphere[1], c.sphere[2], 0.5f)};
    desc.background[0] = desc.background[1] = desc.background[2] = -1.f;
    Camera camera;
    std::copy(c.pos, c.pos + 3, camera.pos), std::copy(c.look_at, c.look_at + 3, camera.look_at);
    std::copy(c.up, c.up + 3, camera.up);
    camera.vfov_deg = 40.f, camera.width = 64, camera.height = 48;
    const Scene scene = scene_of(desc);
    const std::vector<float> rgb = render_image(scene, camera, options(Shading::Facing));
    std::size_t quadrant_hits[4] = {0, 0, 0, 0};  // TL, TR, BL, BR
    for (uint32_t y = 0; y < 48; ++y)
      for (uint32_t x = 0; x < 64; ++x)
        if (rgb[(y * 64 + x) * 3] >= 0.f) ++quadrant_hits[(y >= 24) * 2 + (x >= 32)];
    EXPECT_GT(quadrant_hits[1], 10u);
    EXPECT_EQ(quadrant_hits[0] + quadrant_hits[2] + quadrant_hits[3], 0u);
  }
}

// vfov is the full vertical angle: a sphere of angular radius a on the axis
// covers 2·tan(a)/(2·tan(vfov/2)) of the image height in the centre column.
TEST_P(RenderTest, VerticalFieldOfViewIsFullAngle) {
  const double distance = 10.0, radius = 1.0, vfov = 30.0;
  tools::SceneDesc desc;
  desc.spheres = {sphere_at(0, 0, -float(distance), float(radius))};
  desc.background[0] = desc.background[1] = desc.background[2] = -1.f;
  Camera camera;
  camera.vfov_deg = float(vfov), camera.width = 161, camera.height = 121;
  const Scene scene = scene_of(desc);
  const std::vector<float> rgb = render_image(scene, camera, options(Shading::Facing));
  std::size_t rows = 0, cols = 0;
  for (uint32_t y = 0; y < camera.height; ++y) rows += rgb[(y * camera.width + 80) * 3] >= 0.f;
  for (uint32_t x = 0; x < camera.width; ++x) cols += rgb[(60 * camera.width + x) * 3] >= 0.f;
  const double tan_a = radius / std::sqrt(distance * distance - radius * radius);
  const double want = camera.height * tan_a / std::tan(vfov * reference::kPi / 360.0);
  EXPECT_NEAR(double(rows), want, 2.0);
  // Square pixels: the same extent across.
  EXPECT_NEAR(double(cols), want, 2.0);
}

INSTANTIATE_TEST_SUITE_P(Isas, RenderTest, ::testing::ValuesIn(kAllIsas), IsaName());

}  // namespace
}  // namespace raypack::testing
