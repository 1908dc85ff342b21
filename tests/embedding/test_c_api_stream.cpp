// Ray streams through the C API: hits and occlusion of coherent and
// incoherent rays against the double-precision reference, for every ISA and
// method, at every count around the packet widths and at odd alignments.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "c_api_fixtures.hpp"

namespace raypack::testing {
namespace {

class StreamTest : public ::testing::TestWithParam<IsaMethod> {
 protected:
  void SetUp() override {
    if (!rp_isa_supported(GetParam().isa)) GTEST_SKIP() << isa_label(GetParam().isa) << " not supported here";
  }
};

/// Checks every clear ray of `rays` against the reference; returns how many were judged.
std::size_t check_against_reference(const IsaMethod& c, const Spheres& spheres, const Rays& rays) {
  RPscene scene = make_c_scene(spheres);
  const std::size_t n = rays.size();
  Hits hits(n);
  std::vector<uint8_t> blocked(n, 7);
  const RPrays view = rays.c_view();
  RPhits out = hits.c_view();
  EXPECT_EQ(rp_intersect(scene, c.isa, c.method, n, &view, &out), RP_OK) << rp_last_error();
  EXPECT_EQ(rp_occluded(scene, c.isa, c.method, n, &view, blocked.data()), RP_OK) << rp_last_error();
  rp_scene_release(scene);
  // Relative to the distance to the centre: stable and precise keep float
  // precision (errors seen ~2e-7); the textbook formula and the geometric one
  // lose digits near tangency (seen up to ~2e-5), which is what they are kept to show.
  const bool exact_method = c.method == RP_METHOD_STABLE || c.method == RP_METHOD_PRECISE;
  const double tolerance = exact_method ? 4e-6 : 1e-4;
  const double normal_tolerance = exact_method ? 1e-4 : 2e-3;
  std::size_t judged = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const ReferenceHit ref = reference_nearest(spheres, rays, i);
    const ReferenceHit any = reference_occluded(spheres, rays, i);
    if (any.clear) {
      EXPECT_EQ(blocked[i], any.sphere >= 0 ? 1 : 0) << "ray " << i;
    }
    if (!ref.clear) continue;
    ++judged;
    EXPECT_EQ(hits.sphere[i], ref.sphere) << "ray " << i;
    if (hits.sphere[i] != ref.sphere) continue;
    if (ref.sphere < 0) {
      EXPECT_TRUE(std::isinf(hits.t[i]) && hits.t[i] > 0) << "ray " << i << " t " << hits.t[i];
      EXPECT_TRUE(hits.ng_x[i] == 0.f && hits.ng_y[i] == 0.f && hits.ng_z[i] == 0.f) << "ray " << i;
      continue;
    }
    const int k = ref.sphere;
    const double dlen = std::sqrt(double(rays.dir_x[i]) * rays.dir_x[i] + double(rays.dir_y[i]) * rays.dir_y[i] +
                                  double(rays.dir_z[i]) * rays.dir_z[i]);
    const double f[3] = {double(rays.org_x[i]) - spheres.cx[k], double(rays.org_y[i]) - spheres.cy[k],
                         double(rays.org_z[i]) - spheres.cz[k]};
    // Float errors scale with the distance to the centre and the radius, in t units.
    const double scale = (std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) + spheres.radius[k]) / dlen;
    EXPECT_NEAR(hits.t[i], ref.t, tolerance * scale) << "ray " << i;
    if (std::getenv("EMBEDDING_TEST_REPORT_ERRORS"))
      std::printf("terr %s %g\n", method_label(c.method), std::fabs(hits.t[i] - ref.t) / scale);
    // The normal: unit length and pointing from the centre to the hit point.
    const double p[3] = {rays.org_x[i] + ref.t * rays.dir_x[i], rays.org_y[i] + ref.t * rays.dir_y[i],
                         rays.org_z[i] + ref.t * rays.dir_z[i]};
    const double n_ref[3] = {(p[0] - spheres.cx[k]) / spheres.radius[k], (p[1] - spheres.cy[k]) / spheres.radius[k],
                             (p[2] - spheres.cz[k]) / spheres.radius[k]};
    const double ng[3] = {hits.ng_x[i], hits.ng_y[i], hits.ng_z[i]};
    EXPECT_NEAR(std::sqrt(ng[0] * ng[0] + ng[1] * ng[1] + ng[2] * ng[2]), 1.0, 1e-5) << "ray " << i;
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(ng[j], n_ref[j], normal_tolerance) << "ray " << i << " axis " << j;
      if (std::getenv("EMBEDDING_TEST_REPORT_ERRORS"))
        std::printf("nerr %s %g\n", method_label(c.method), std::fabs(ng[j] - n_ref[j]));
    }
  }
  return judged;
}

TEST_P(StreamTest, CoherentCameraRaysMatchTheReference) {
  const Spheres spheres = random_spheres(40, 11);
  const Rays rays = camera_rays(61, 23);  // a width no packet divides
  const std::size_t judged = check_against_reference(GetParam(), spheres, rays);
  EXPECT_GT(judged, rays.size() * 9 / 10);
}

TEST_P(StreamTest, IncoherentRaysMatchTheReference) {
  const Spheres spheres = random_spheres(40, 12);
  const Rays rays = random_rays(3001, 13);
  const std::size_t judged = check_against_reference(GetParam(), spheres, rays);
  EXPECT_GT(judged, rays.size() * 9 / 10);
}

// Every count around the packet widths (1, 8, 16) and every start offset,
// so tails and unaligned loads are exercised: results equal those of the
// same rays traced in one aligned stream, and nothing past the count is written.
TEST_P(StreamTest, AnyCountAndAlignmentGiveTheSameHits) {
  const Spheres spheres = random_spheres(25, 14);
  const Rays all = random_rays(80, 15);
  RPscene scene = make_c_scene(spheres);
  const IsaMethod c = GetParam();
  Hits whole(all.size());
  RPrays view = all.c_view();
  RPhits out = whole.c_view();
  std::vector<uint8_t> whole_blocked(all.size());
  ASSERT_EQ(rp_intersect(scene, c.isa, c.method, all.size(), &view, &out), RP_OK) << rp_last_error();
  ASSERT_EQ(rp_occluded(scene, c.isa, c.method, all.size(), &view, whole_blocked.data()), RP_OK);
  for (std::size_t offset : {0, 1, 3, 5}) {
    for (std::size_t count : {0, 1, 2, 7, 8, 9, 15, 16, 17, 31, 33, 47, 64, 65, 75}) {
      if (offset + count > all.size()) continue;
      const RPrays part = {all.org_x.data() + offset, all.org_y.data() + offset, all.org_z.data() + offset,
                           all.dir_x.data() + offset, all.dir_y.data() + offset, all.dir_z.data() + offset,
                           all.tnear.data() + offset, all.tfar.data() + offset};
      Hits hits(offset + count + 20);
      RPhits part_out = {hits.t.data() + offset, hits.sphere.data() + offset, hits.ng_x.data() + offset,
                         hits.ng_y.data() + offset, hits.ng_z.data() + offset};
      std::vector<uint8_t> blocked(offset + count + 20, 9);
      ASSERT_EQ(rp_intersect(scene, c.isa, c.method, count, &part, &part_out), RP_OK) << rp_last_error();
      ASSERT_EQ(rp_occluded(scene, c.isa, c.method, count, &part, blocked.data() + offset), RP_OK);
      for (std::size_t j = 0; j < hits.t.size(); ++j) {
        const bool inside = j >= offset && j < offset + count;
        SCOPED_TRACE("offset " + std::to_string(offset) + " count " + std::to_string(count) + " slot " +
                     std::to_string(j));
        if (!inside) {
          EXPECT_EQ(hits.t[j], kMarkerFloat);
          EXPECT_EQ(hits.sphere[j], kMarkerId);
          EXPECT_EQ(hits.ng_z[j], kMarkerFloat);
          EXPECT_EQ(blocked[j], 9);
          continue;
        }
        EXPECT_EQ(hits.sphere[j], whole.sphere[j]);
        EXPECT_EQ(hits.t[j], whole.t[j]);
        EXPECT_EQ(hits.ng_x[j], whole.ng_x[j]);
        EXPECT_EQ(blocked[j], whole_blocked[j]);
      }
    }
  }
  rp_scene_release(scene);
}

// Normals are optional: without them t and sphere are the same.
TEST_P(StreamTest, NormalsAreOptional) {
  const Spheres spheres = random_spheres(10, 16);
  const Rays rays = random_rays(50, 17);
  RPscene scene = make_c_scene(spheres);
  Hits with(rays.size()), without(rays.size());
  const RPrays view = rays.c_view();
  RPhits a = with.c_view(true), b = without.c_view(false);
  ASSERT_EQ(rp_intersect(scene, GetParam().isa, GetParam().method, rays.size(), &view, &a), RP_OK);
  ASSERT_EQ(rp_intersect(scene, GetParam().isa, GetParam().method, rays.size(), &view, &b), RP_OK);
  EXPECT_EQ(with.t, without.t);
  EXPECT_EQ(with.sphere, without.sphere);
  EXPECT_EQ(without.ng_x, std::vector<float>(rays.size(), kMarkerFloat));
  rp_scene_release(scene);
}

INSTANTIATE_TEST_SUITE_P(EveryIsaAndMethod, StreamTest, ::testing::ValuesIn(isa_method_cases(false)),
                         IsaMethodName());

}  // namespace
}  // namespace raypack::testing
