// Ray sets and the brute-vs-BVH comparison shared by the BVH tests.
#include "bvh_rays.hpp"

#include <cmath>

namespace raypack::testing {

using tools::SplitMix64;

StreamRays camera_like_rays(std::size_t groups, float lo, float hi, float distance, uint64_t seed) {
  SplitMix64 rng{seed};
  StreamRays rays;
  for (std::size_t g = 0; g < groups; ++g) {
    // An eye on a sphere of `distance` around the box centre, looking at a random target.
    const float c = 0.5f * (lo + hi);
    float eye[3] = {rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f)};
    const float len = std::sqrt(eye[0] * eye[0] + eye[1] * eye[1] + eye[2] * eye[2]) + 1e-3f;
    for (float& e : eye) e = c + e / len * distance;
    const float target[3] = {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
    const float spread = 0.002f * distance;
    for (int k = 0; k < 16; ++k) {
      const float dir[3] = {target[0] - eye[0] + spread * float(k % 4), target[1] - eye[1] + spread * float(k / 4),
                            target[2] - eye[2]};
      rays.add(eye, dir);
    }
  }
  return rays;
}

StreamRays scattered_rays(std::size_t count, float lo, float hi, uint64_t seed) {
  SplitMix64 rng{seed};
  StreamRays rays;
  for (std::size_t i = 0; i < count; ++i) {
    const float org[3] = {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
    float dir[3] = {rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f), rng.uniform(-1.f, 1.f)};
    if (i % 7 == 0) dir[i % 3] = 0.f;  // axis-parallel components: zero reciprocals
    if (dir[0] == 0.f && dir[1] == 0.f && dir[2] == 0.f) dir[0] = 1.f;
    const float t0 = i % 5 == 0 ? rng.uniform(0.f, 0.5f) : 0.f;
    const float t1 = i % 3 == 0 ? rng.uniform(0.5f, 3.f) : std::numeric_limits<float>::infinity();
    rays.add(org, dir, t0, t1);
  }
  return rays;
}

StreamRays parallel_rays(std::size_t count, float lo, float hi, const float dir[3], uint64_t seed) {
  SplitMix64 rng{seed};
  StreamRays rays;
  for (std::size_t i = 0; i < count; ++i) {
    const float org[3] = {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
    rays.add(org, dir);
  }
  return rays;
}

namespace {

StreamHits run_intersect(const Scene& scene, Isa isa, Method method, Accel accel, const StreamRays& rays) {
  StreamHits hits(rays.size());
  const Status s = intersect(scene, isa, method, accel, rays.size(), rays.view(), hits.view(true));
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_TRUE(hits.guards_intact());
  return hits;
}

std::vector<uint8_t> run_occluded(const Scene& scene, Isa isa, Method method, Accel accel, const StreamRays& rays) {
  std::vector<uint8_t> flags(rays.size() + 1, 0xAB);
  const Status s = occluded(scene, isa, method, accel, rays.size(), rays.view(), flags.data());
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(flags.back(), 0xAB) << "occluded wrote past the end";
  return flags;
}

}  // namespace

std::size_t expect_bvh_matches_brute(const Scene& scene, Isa isa, Method method, const StreamRays& rays,
                                     const std::string& what) {
  const StreamHits brute = run_intersect(scene, isa, method, Accel::Brute, rays);
  const StreamHits bvh = run_intersect(scene, isa, method, Accel::Bvh, rays);
  std::size_t hit_count = 0, mismatches = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    hit_count += brute.sphere[i] >= 0;
    const bool same = brute.sphere[i] == bvh.sphere[i] && float_bits(brute.t[i]) == float_bits(bvh.t[i]) &&
                      float_bits(brute.nx[i]) == float_bits(bvh.nx[i]) &&
                      float_bits(brute.ny[i]) == float_bits(bvh.ny[i]) &&
                      float_bits(brute.nz[i]) == float_bits(bvh.nz[i]);
    if (!same && ++mismatches <= 5)
      ADD_FAILURE() << what << " " << isa_name(isa) << "/" << method_name(method) << " ray " << i
                    << ": brute sphere " << brute.sphere[i] << " t " << brute.t[i] << ", bvh sphere "
                    << bvh.sphere[i] << " t " << bvh.t[i];
  }
  EXPECT_EQ(mismatches, 0u) << what << ": nearest hits differing from brute force";
  const std::vector<uint8_t> brute_occ = run_occluded(scene, isa, method, Accel::Brute, rays);
  const std::vector<uint8_t> bvh_occ = run_occluded(scene, isa, method, Accel::Bvh, rays);
  std::size_t occ_mismatches = 0;
  for (std::size_t i = 0; i < rays.size(); ++i)
    if (brute_occ[i] != bvh_occ[i] && ++occ_mismatches <= 5)
      ADD_FAILURE() << what << " " << isa_name(isa) << "/" << method_name(method) << " ray " << i
                    << ": occluded brute " << int(brute_occ[i]) << " bvh " << int(bvh_occ[i]);
  EXPECT_EQ(occ_mismatches, 0u) << what << ": occlusion differing from brute force";
  return hit_count;
}

}  // namespace raypack::testing
