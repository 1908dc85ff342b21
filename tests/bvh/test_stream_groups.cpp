// Caller streams whose rays share one origin go through the BVH in groups
// over the spheres each group's pyramid reaches (kernel/src/stream_groups.hpp):
// their hits and occlusion against brute force's, bit for bit.
#include <cstdint>

#include "bvh_rays.hpp"

namespace raypack::testing {
namespace {

class StreamGroups : public ::testing::TestWithParam<Isa> {};

/// Camera rays an embedder makes: one eye, a width x height grid of
/// directions in row-major order (lengths varying with the row), plus a few
/// extra rays so the count is no multiple of a packet, a group or a chunk.
/// With `behind`, one ray of the second row starts behind the eye
/// (tnear < 0), which its group must not cull with a pyramid.
StreamRays one_eye_rays(uint32_t width, uint32_t height, const float eye[3], float half_fov, bool behind) {
  StreamRays rays;
  const float target[3] = {-eye[0], -eye[1], -eye[2]};  // the box centre is the origin
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width + (y == height - 1 ? 37u : 0u); ++x) {
      const float sx = (2.f * (float(x % width) + 0.5f) / float(width) - 1.f) * half_fov;
      const float sy = (2.f * (float(y) + 0.5f) / float(height) - 1.f) * half_fov;
      const float scale = 0.5f + float(y % 7);
      const float dir[3] = {(target[0] + sx * 4.f) * scale, (target[1] + sy * 4.f) * scale, target[2] * scale};
      rays.add(eye, dir, behind && y == 1 && x == 5 ? -1.f : 0.f);
    }
  }
  return rays;
}

// Streams whose rays all start at one eye go through the BVH in groups, each
// over the spheres its pyramid reaches (kernel/src/stream_groups.hpp): hits
// and occlusion must be brute force's, bit for bit, narrowing no pyramid.
TEST_P(StreamGroups, OneEyeStreamsMatchBruteForce) {
  const Isa isa = GetParam();
  RAYPACK_SKIP_IF_UNSUPPORTED(isa);
  const float outside[3] = {0.3f, 0.4f, 7.f}, inside[3] = {0.2f, -0.1f, 0.3f};
  for (const tools::SceneDesc& desc : {tools::random_scene(2500, 5), tools::points_scene(1000, 6)}) {
    const Scene scene = scene_of(desc);
    for (const float* eye : {outside, inside}) {
      for (bool behind : {false, true}) {
        const StreamRays rays = one_eye_rays(96, 40, eye, eye == outside ? 0.12f : 0.6f, behind);
        for (Method m : kMethods) {
          const std::size_t hits = expect_bvh_matches_brute(scene, isa, m, rays, desc.name + " one eye");
          EXPECT_GT(hits, rays.size() / 8) << desc.name << ": the rays should hit something";
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Isas, StreamGroups, ::testing::ValuesIn(kAllIsas), IsaName());

}  // namespace
}  // namespace raypack::testing
