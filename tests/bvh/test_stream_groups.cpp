// Caller streams whose rays share one origin go through the BVH in groups
// over the spheres each group's pyramid reaches (kernel/src/stream_groups.hpp):
// their hits and occlusion against brute force's, bit for bit.
#include <cmath>
#include <cstdint>
#include <string>

#include "bvh_rays.hpp"

namespace raypack::testing {
namespace {

class StreamGroups : public ::testing::TestWithParam<Isa> {};

/// Camera rays an embedder makes: one eye, a width x height grid of
/// directions in row-major order (lengths varying with the row), plus a few
/// extra rays so the count is no multiple of a packet, a group or a chunk.
/// With `behind`, one ray of the second row starts behind the eye
/// (tnear < 0), which its group must not cull with a pyramid. Without
/// `scaled`, every direction has length 1 and the stream's rows are found
/// (stream_groups.hpp's find_rows), so groups are patches of four rows.
StreamRays one_eye_rays(uint32_t width, uint32_t height, const float eye[3], float half_fov, bool behind,
                        bool scaled = true) {
  StreamRays rays;
  const float target[3] = {-eye[0], -eye[1], -eye[2]};  // the box centre is the origin
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width + (y == height - 1 ? 37u : 0u); ++x) {
      const float sx = (2.f * (float(x % width) + 0.5f) / float(width) - 1.f) * half_fov;
      const float sy = (2.f * (float(y) + 0.5f) / float(height) - 1.f) * half_fov;
      const float d[3] = {target[0] + sx * 4.f, target[1] + sy * 4.f, target[2]};
      const float scale = scaled ? 0.5f + float(y % 7) : 1.f / std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const float dir[3] = {d[0] * scale, d[1] * scale, d[2] * scale};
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

// Camera rays in image rows, unit length, go as patches of four rows by 16
// rays: widths that are and are not a multiple of 16, a stream of two
// chunks whose second starts mid-row, rows that end in a partial patch, and
// the tail of rays after the last whole band. Hits and occlusion must be
// brute force's, and a patch that drops a row fails.
TEST_P(StreamGroups, RowMajorCameraRaysGoAsPatches) {
  const Isa isa = GetParam();
  RAYPACK_SKIP_IF_UNSUPPORTED(isa);
  const float eye[3] = {0.3f, 0.4f, 7.f};
  const tools::SceneDesc desc = tools::random_scene(2500, 5);
  const Scene scene = scene_of(desc);
  const uint32_t sizes[][2] = {{96, 40}, {90, 41}, {300, 70}};
  for (const auto& size : sizes) {
    const StreamRays rays = one_eye_rays(size[0], size[1], eye, 0.12f, false, false);
    for (Method m : {Method::Stable, Method::Precise}) {
      const std::size_t hits = expect_bvh_matches_brute(scene, isa, m, rays, desc.name + " rows " + std::to_string(size[0]));
      EXPECT_GT(hits, rays.size() / 8) << desc.name << ": the rays should hit something";
    }
  }
  // A dense scene and a wide view: patches overflow their lists and join
  // the walk, next to patches of the same band that do not, in rows whose
  // length is no multiple of a packet (a row's last packet is partial and
  // must not touch the next row's rays).
  const tools::SceneDesc dense = tools::random_scene(20000, 5);
  const Scene dense_scene = scene_of(dense);
  for (uint32_t width : {17u, 90u}) {
    const StreamRays rays = one_eye_rays(width, 3000 / width, eye, 0.5f, false, false);
    expect_bvh_matches_brute(dense_scene, isa, Method::Stable, rays, dense.name + " dense rows " + std::to_string(width));
  }
}

INSTANTIATE_TEST_SUITE_P(Isas, StreamGroups, ::testing::ValuesIn(kAllIsas), IsaName());

}  // namespace
}  // namespace raypack::testing
