// Streams traced through the options calls on several threads: cut into
// chunks for the workers, the BVH's answers stay those of one-thread brute
// force bit for bit (sphere, t, normal, occlusion) for every ISA and method,
// at counts that are multiples of no chunk or packet width, and the hits
// the double reference is sure of are its nearest.
#include <cmath>
#include <string>

#include "bvh_rays.hpp"

namespace raypack::testing {
namespace {

class StreamThreads : public ::testing::TestWithParam<Isa> {};

/// Scattered rays (some from inside spheres, some with finite or empty
/// ranges), camera-like groups and parallel rays, interleaved so each chunk
/// holds all kinds.
StreamRays mixed_stream(std::size_t count, uint64_t seed) {
  const StreamRays parts[3] = {scattered_rays(count / 2 + 1, -2.5f, 2.5f, seed),
                               camera_like_rays(count / 64 + 1, -2.f, 2.f, 7.f, seed + 1),
                               parallel_rays(count / 4 + 1, -2.5f, 2.5f, (const float[3]){0.6f, -0.64f, 0.48f},
                                             seed + 2)};
  StreamRays out;
  std::size_t next[3] = {0, 0, 0};
  for (std::size_t i = 0; out.size() < count; ++i) {
    const StreamRays& p = parts[i % 3];
    std::size_t& k = next[i % 3];
    if (k >= p.size()) continue;
    const float o[3] = {p.ox[k], p.oy[k], p.oz[k]}, d[3] = {p.dx[k], p.dy[k], p.dz[k]};
    out.add(o, d, p.tnear[k], p.tfar[k]);
    ++k;
    if (i % 97 == 0) out.add(o, d, 3.f, 1.f);  // an empty range: a miss
  }
  return out;
}

TEST_P(StreamThreads, EveryThreadCountMatchesOneThreadBruteForce) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  const tools::SceneDesc desc = tools::random_scene(1500, 31);
  const Scene scene = scene_of(desc);
  for (std::size_t count : {std::size_t(1), std::size_t(31), std::size_t(16384 * 2 + 5), std::size_t(9001)}) {
    const StreamRays rays = mixed_stream(count, 40 + count);
    for (Method m : kMethods) {
      StreamHits ref(rays.size());
      std::vector<uint8_t> ref_blocked(rays.size());
      ASSERT_TRUE(intersect(scene, GetParam(), m, Accel::Brute, rays.size(), rays.view(), ref.view()).ok());
      ASSERT_TRUE(occluded(scene, GetParam(), m, Accel::Brute, rays.size(), rays.view(), ref_blocked.data()).ok());
      for (unsigned threads : {2u, 3u, 0u}) {
        Options o;
        o.isa = GetParam(), o.method = m, o.accel = Accel::Bvh, o.threads = threads;
        StreamHits hits(rays.size());
        std::vector<uint8_t> blocked(rays.size());
        ASSERT_TRUE(intersect(scene, o, rays.size(), rays.view(), hits.view()).ok());
        ASSERT_TRUE(occluded(scene, o, rays.size(), rays.view(), blocked.data()).ok());
        EXPECT_TRUE(hits.guards_intact());
        std::size_t differ = 0;
        for (std::size_t i = 0; i < rays.size(); ++i)
          differ += hits.sphere[i] != ref.sphere[i] || float_bits(hits.t[i]) != float_bits(ref.t[i]) ||
                    float_bits(hits.nx[i]) != float_bits(ref.nx[i]) || float_bits(hits.ny[i]) != float_bits(ref.ny[i]) ||
                    float_bits(hits.nz[i]) != float_bits(ref.nz[i]) || blocked[i] != ref_blocked[i];
        EXPECT_EQ(differ, 0u) << method_name(m) << " threads " << threads << " count " << rays.size();
      }
    }
  }
}

// A thread's walk scratch outlives its calls: after a stream over a big
// scene has left hits of high sphere indices in its rows, a stream over a
// small one whose last packet is partial must read back only its own rows
// (the rows past them are misses, never the stale ids: under the sanitizer
// build, tools/sanitize.sh, reading a stale id as a sphere is a heap
// overflow). The answers are brute force's.
TEST_P(StreamThreads, PartialPacketsReadNoStaleWalkRows) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  const Scene big = scene_of(tools::random_scene(20000, 7)), small = scene_of(tools::random_scene(40, 8));
  // One chunk each (16,384 rays at most): the second's last packet has 5
  // rays, and the rows past them were last written by the first stream.
  const StreamRays fill = scattered_rays(16384, -2.5f, 2.5f, 9), rays = scattered_rays(16384 - 11, -2.5f, 2.5f, 10);
  for (Method m : kMethods) {
    Options o;
    o.isa = GetParam(), o.method = m, o.accel = Accel::Bvh, o.threads = 1;
    StreamHits filled(fill.size());
    ASSERT_TRUE(intersect(big, o, fill.size(), fill.view(), filled.view()).ok());
    expect_bvh_matches_brute(small, GetParam(), m, rays, std::string("40 spheres after 20,000, ") + method_name(m));
  }
}

// Independent of the kernel: on rays the double reference is sure of, the
// threaded stream's sphere is the reference's nearest.
TEST_P(StreamThreads, ThreadedHitsAreTheReferenceNearest) {
  RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  const tools::SceneDesc desc = tools::random_scene(1200, 17);
  const Scene scene = scene_of(desc);
  const reference::RefScene ref = ref_scene_of(desc);
  const StreamRays rays = mixed_stream(5000, 3);
  Options o;
  o.isa = GetParam(), o.threads = 2;
  StreamHits hits(rays.size());
  ASSERT_TRUE(intersect(scene, o, rays.size(), rays.view(), hits.view()).ok());
  std::size_t checked = 0, hit = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const reference::RefRay r = rays.ref(i);
    if (reference::ref_doubt(ref.spheres, r, 1e-4).any()) continue;
    const reference::RefHit h = reference::ref_nearest(ref.spheres, r);
    ++checked;
    hit += h.sphere >= 0;
    EXPECT_EQ(hits.sphere[i], h.sphere) << "ray " << i;
  }
  EXPECT_GT(checked, rays.size() / 2);
  EXPECT_GT(hit, checked / 10);
}

INSTANTIATE_TEST_SUITE_P(Isas, StreamThreads, ::testing::ValuesIn(kAllIsas), IsaName());

}  // namespace
}  // namespace raypack::testing
