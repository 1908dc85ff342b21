// raypack::occluded (any hit within [tnear, tfar]) on every ISA path against
// the double reference, and its agreement with raypack::intersect.
#include "reference/ref_intersect.hpp"
#include "stream_fixtures.hpp"

namespace raypack::testing {
namespace {

// Rays within this relative band of a tangent or of a t-range end are not
// judged: float rounding of the direction and of f = o - c moves them by
// about 1e-7 relative, so 1e-4 leaves a wide margin either side.
constexpr double kBand = 1e-4;

class OccludedTest : public ::testing::TestWithParam<Isa> {
 protected:
  void SetUp() override { RAYPACK_SKIP_IF_UNSUPPORTED(GetParam()); }
};

TEST_P(OccludedTest, RandomRangesMatchReference) {
  const std::vector<Sphere> spheres = random_spheres(40, 61);
  const Scene scene = stream_scene(spheres);
  const reference::RefScene ref = stream_ref_scene(spheres);
  const StreamRays rays = random_rays(3001, 62, /*random_range=*/true);
  const std::vector<uint8_t> blocked = occluded_all(scene, GetParam(), Method::Stable, rays);
  std::size_t judged = 0, blocked_count = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const reference::RefRay ray = rays.ref(i);
    const reference::RefDoubt doubt = reference::ref_doubt(ref.spheres, ray, kBand);
    if (doubt.tangent || doubt.boundary) continue;
    ++judged;
    const bool want = reference::ref_any_hit(ref.spheres, ray);
    blocked_count += want;
    EXPECT_EQ(blocked[i], want ? 1 : 0) << "ray " << i;
  }
  EXPECT_GT(judged, rays.size() * 95 / 100);
  // Both answers must occur often for the comparison to mean anything.
  EXPECT_GT(blocked_count, judged / 10);
  EXPECT_LT(blocked_count, judged * 9 / 10);
}

TEST_P(OccludedTest, PartialPacketsAnswerExactlyCountRays) {
  const std::vector<Sphere> spheres = random_spheres(17, 71);
  const Scene scene = stream_scene(spheres);
  const reference::RefScene ref = stream_ref_scene(spheres);
  for (std::size_t count : {1u, 7u, 9u, 17u, 33u}) {
    SCOPED_TRACE("count " + std::to_string(count));
    const StreamRays rays = random_rays(count, 200 + count, true);
    const std::vector<uint8_t> blocked = occluded_all(scene, GetParam(), Method::Stable, rays);
    for (std::size_t i = 0; i < count; ++i) {
      const reference::RefRay ray = rays.ref(i);
      const reference::RefDoubt doubt = reference::ref_doubt(ref.spheres, ray, kBand);
      if (!doubt.tangent && !doubt.boundary) {
        EXPECT_EQ(blocked[i], reference::ref_any_hit(ref.spheres, ray) ? 1 : 0) << "ray " << i;
      }
    }
  }
}

// occluded is the any-hit form of intersect: same method, same t range, so
// the two must agree on every ray, grazing ones included, bit for bit.
TEST_P(OccludedTest, AgreesWithIntersectOnEveryRay) {
  const std::vector<Sphere> spheres = random_spheres(30, 81);
  const Scene scene = stream_scene(spheres);
  StreamRays rays = random_rays(1000, 82, true);
  const StreamRays grazing = grazing_rays(spheres[0], 300, 1e-7, 83);
  for (std::size_t i = 0; i < grazing.size(); ++i) {
    const float o[3] = {grazing.ox[i], grazing.oy[i], grazing.oz[i]};
    const float d[3] = {grazing.dx[i], grazing.dy[i], grazing.dz[i]};
    rays.add(o, d);
  }
  for (Method method : {Method::Stable, Method::Naive, Method::Geometric, Method::Precise}) {
    SCOPED_TRACE(method_name(method));
    const StreamHits hits = intersect_all(scene, GetParam(), method, rays);
    const std::vector<uint8_t> blocked = occluded_all(scene, GetParam(), method, rays);
    for (std::size_t i = 0; i < rays.size(); ++i)
      EXPECT_EQ(blocked[i], hits.sphere[i] >= 0 ? 1 : 0) << "ray " << i << " t " << hits.t[i];
  }
}

INSTANTIATE_TEST_SUITE_P(Isas, OccludedTest, ::testing::ValuesIn(kAllIsas), IsaName());

}  // namespace
}  // namespace raypack::testing
