// raypack::intersect (ray streams) on every ISA path against the double
// reference: random rays, partial packets, misses, origins inside spheres,
// spheres behind the origin, t ranges, empty scenes.
#include <algorithm>
#include <cmath>

#include "reference/ref_intersect.hpp"
#include "stream_fixtures.hpp"

namespace raypack::testing {
namespace {

using reference::RefDoubt;
using reference::RefHit;

// Tolerances, for rays the reference calls well conditioned (not within
// kBand of a tangent, a t-range end or another sphere's root, and meeting the
// surface at |cos| >= kMinCos). The kernel rounds the direction to unit length
// (about 1 ulp per component), forms f = o - c and its dot products in float
// (a few ulps of |f|), then the stable roots (no cancellation). So t is good
// to a few float epsilons (2^-24) of the ray's length scale |t| + |f|/|d|:
// relative to t itself for rays that travel, absolute for origins next to a
// surface (tiny t). Measured worst here: about 2.4 epsilons; we allow 8, so
// the test fails on a real formula error (a lost term or a cancellation costs
// thousands), not on rounding order.
constexpr double kBand = 1e-3;
constexpr double kMinCos = 0.2;
constexpr double kTEps = 8.0;

/// |got - want| in units of 2^-24 · (|want| + |o - c| / |d|).
double t_error(float got, double want, const reference::RefRay& ray, const reference::RefSphere& s) {
  const double scale = std::fabs(want) + length(ray.org - s.center) / length(ray.dir);
  return std::fabs(double(got) - want) / (scale / 16777216.0);
}
// Normals: built from perp = f - (f.d)d and the half chord in float, so each
// component carries a few ulps of |f| = |o - c| relative to r. Allowed:
// 16 ulps of (1 + |f|/r) per component.
double normal_tol(const reference::RefRay& ray, const reference::RefSphere& s) {
  return 16.0 / 16777216.0 * (1.0 + length(ray.org - s.center) / s.radius);
}

class IntersectTest : public ::testing::TestWithParam<Isa> {
 protected:
  void SetUp() override { RAYPACK_SKIP_IF_UNSUPPORTED(GetParam()); }
};

/// Checks every well-conditioned ray of a stream against the reference;
/// returns how many rays were judged (the rest were doubtful).
std::size_t expect_matches_reference(const std::vector<Sphere>& spheres, const StreamRays& rays,
                                     const StreamHits& hits) {
  const reference::RefScene ref = stream_ref_scene(spheres);
  std::size_t judged = 0;
  double worst_t_error = 0.0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const reference::RefRay ray = rays.ref(i);
    const RefDoubt doubt = reference::ref_doubt(ref.spheres, ray, kBand);
    const RefHit want = reference::ref_nearest(ref.spheres, ray);
    if (doubt.tangent || doubt.boundary) continue;
    if (want.sphere >= 0 && std::fabs(dot(want.normal, normalize(ray.dir))) < kMinCos) continue;
    ++judged;
    if (want.sphere < 0) {
      EXPECT_EQ(hits.sphere[i], -1) << "ray " << i << " should miss, got t " << hits.t[i];
      continue;
    }
    if (!doubt.tie) {
      EXPECT_EQ(hits.sphere[i], want.sphere) << "ray " << i;
    }
    const double err = t_error(hits.t[i], want.t, ray, ref.spheres[std::size_t(want.sphere)]);
    worst_t_error = std::max(worst_t_error, err);
    EXPECT_LE(err, kTEps) << "ray " << i << ": t " << hits.t[i] << " vs " << want.t;
    if (hits.sphere[i] == want.sphere) {
      const double tol = normal_tol(ray, ref.spheres[std::size_t(want.sphere)]);
      EXPECT_NEAR(hits.nx[i], want.normal.x, tol) << "ray " << i;
      EXPECT_NEAR(hits.ny[i], want.normal.y, tol) << "ray " << i;
      EXPECT_NEAR(hits.nz[i], want.normal.z, tol) << "ray " << i;
    }
  }
  ::testing::Test::RecordProperty("worst_t_error_eps", std::to_string(worst_t_error));
  return judged;
}

TEST_P(IntersectTest, RandomRaysMatchReference) {
  const std::vector<Sphere> spheres = random_spheres(40, 11);
  const Scene scene = stream_scene(spheres);
  const StreamRays rays = random_rays(4000, 12);
  const StreamHits hits = intersect_all(scene, GetParam(), Method::Stable, rays);
  const std::size_t judged = expect_matches_reference(spheres, rays, hits);
  // Nearly every ray is well conditioned; a test that judges none proves nothing.
  EXPECT_GT(judged, rays.size() * 9 / 10);
  std::size_t hit_count = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) hit_count += hits.sphere[i] >= 0;
  EXPECT_GT(hit_count, rays.size() / 4) << "the scene should be hit often";
}

TEST_P(IntersectTest, RandomRangesMatchReference) {
  const std::vector<Sphere> spheres = random_spheres(40, 21);
  const Scene scene = stream_scene(spheres);
  const StreamRays rays = random_rays(3000, 22, /*random_range=*/true);
  const StreamHits hits = intersect_all(scene, GetParam(), Method::Stable, rays);
  EXPECT_GT(expect_matches_reference(spheres, rays, hits), rays.size() * 9 / 10);
}

// Counts that are not multiples of 8 or 16 leave a partial last packet; the
// kernel must answer exactly `count` rays and write nothing past them (the
// hit arrays carry sentinel guards, checked in intersect_all).
TEST_P(IntersectTest, PartialPacketsAnswerExactlyCountRays) {
  const std::vector<Sphere> spheres = random_spheres(23, 31);
  const Scene scene = stream_scene(spheres);
  for (std::size_t count : {1u, 7u, 9u, 15u, 17u, 33u, 47u}) {
    SCOPED_TRACE("count " + std::to_string(count));
    const StreamRays rays = random_rays(count, 100 + count);
    const StreamHits hits = intersect_all(scene, GetParam(), Method::Stable, rays);
    expect_matches_reference(spheres, rays, hits);
  }
}

// Scenes whose sphere count is not a multiple of the padding: the padding
// spheres must never be hit (a hit would report an index >= count).
TEST_P(IntersectTest, PaddingSpheresAreNeverHit) {
  for (std::size_t n : {1u, 15u, 17u}) {
    SCOPED_TRACE("spheres " + std::to_string(n));
    const std::vector<Sphere> spheres = random_spheres(n, 41);
    const Scene scene = stream_scene(spheres);
    const StreamRays rays = random_rays(500, 42);
    const StreamHits hits = intersect_all(scene, GetParam(), Method::Stable, rays);
    for (std::size_t i = 0; i < rays.size(); ++i) EXPECT_LT(hits.sphere[i], int32_t(n));
    expect_matches_reference(spheres, rays, hits);
  }
}

TEST_P(IntersectTest, AllMissPacketReportsMisses) {
  // Spheres below the plane y = 0, rays from above it going up.
  const std::vector<Sphere> spheres = {sphere_at(0, -2, 0, 1), sphere_at(3, -5, 1, 2), sphere_at(-1, -1.5f, -4, 1)};
  const Scene scene = stream_scene(spheres);
  StreamRays rays;
  tools::SplitMix64 rng{5};
  for (int i = 0; i < 37; ++i) {
    const float org[3] = {rng.uniform(-5, 5), rng.uniform(0.5f, 3), rng.uniform(-5, 5)};
    const float dir[3] = {rng.uniform(-1, 1), rng.uniform(0.1f, 1), rng.uniform(-1, 1)};
    rays.add(org, dir);
  }
  const StreamHits hits = intersect_all(scene, GetParam(), Method::Stable, rays);
  const std::vector<uint8_t> blocked = occluded_all(scene, GetParam(), Method::Stable, rays);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    EXPECT_EQ(hits.sphere[i], -1) << "ray " << i;
    EXPECT_EQ(blocked[i], 0) << "ray " << i;
  }
}

TEST_P(IntersectTest, OriginInsideSphereGivesFarRoot) {
  const Sphere s = sphere_at(1.f, 2.f, -3.f, 2.f);
  const Scene scene = stream_scene({s});
  const reference::RefScene ref = stream_ref_scene({s});
  StreamRays rays;
  tools::SplitMix64 rng{7};
  for (int i = 0; i < 50; ++i) {
    // Origins strictly inside (at most 0.9 r from the centre), any direction.
    const float org[3] = {1.f + rng.uniform(-1, 1), 2.f + rng.uniform(-1, 1), -3.f + rng.uniform(-1, 1)};
    const float dir[3] = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1) + 0.01f};
    rays.add(org, dir);
  }
  const StreamHits hits = intersect_all(scene, GetParam(), Method::Stable, rays);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const reference::RefRay ray = rays.ref(i);
    const RefHit want = reference::ref_nearest(ref.spheres, ray);
    ASSERT_EQ(want.sphere, 0);
    EXPECT_EQ(hits.sphere[i], 0) << "ray " << i;
    EXPECT_LE(t_error(hits.t[i], want.t, ray, ref.spheres[0]), kTEps) << "ray " << i << ": t " << hits.t[i] << " vs " << want.t;
    // The far root: t > 0 and the outward normal points along the ray.
    EXPECT_GT(hits.t[i], 0.f);
    EXPECT_GT(hits.nx[i] * ray.dir.x + hits.ny[i] * ray.dir.y + hits.nz[i] * ray.dir.z, 0.0) << "ray " << i;
    const double tol = normal_tol(ray, ref.spheres[0]);
    EXPECT_NEAR(hits.nx[i], want.normal.x, tol);
    EXPECT_NEAR(hits.ny[i], want.normal.y, tol);
    EXPECT_NEAR(hits.nz[i], want.normal.z, tol);
  }
}

TEST_P(IntersectTest, OriginAtCentreHitsAtRadius) {
  const Scene scene = stream_scene({sphere_at(0.f, 0.f, 0.f, 3.f)});
  StreamRays rays;
  const float zero[3] = {0.f, 0.f, 0.f};
  const float axes[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 2, 0}, {0, -0.5f, 0}, {0, 0, 4}, {0, 0, -1}};
  for (const auto& d : axes) rays.add(zero, d);
  const StreamHits hits = intersect_all(scene, GetParam(), Method::Stable, rays);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const double len = std::sqrt(double(axes[i][0]) * axes[i][0] + double(axes[i][1]) * axes[i][1] +
                                 double(axes[i][2]) * axes[i][2]);
    EXPECT_EQ(hits.sphere[i], 0);
    EXPECT_LE(ulps_from(hits.t[i], 3.0 / len), 4.0) << "axis " << i << " t " << hits.t[i];
  }
}

TEST_P(IntersectTest, SphereBehindOriginIsMissed) {
  // Spheres entirely behind the origins: the line meets them at t < 0 only.
  const Scene scene = stream_scene({sphere_at(0, 0, 5, 1), sphere_at(0, 0, 2.5f, 0.5f)});
  StreamRays rays;
  for (int i = 0; i < 19; ++i) {
    const float org[3] = {0.01f * i, -0.02f * i, 0.f};
    const float dir[3] = {0.f, 0.f, -1.f - 0.1f * i};
    rays.add(org, dir);
  }
  const StreamHits hits = intersect_all(scene, GetParam(), Method::Stable, rays);
  const std::vector<uint8_t> blocked = occluded_all(scene, GetParam(), Method::Stable, rays);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    EXPECT_EQ(hits.sphere[i], -1) << "ray " << i << " t " << hits.t[i];
    EXPECT_EQ(blocked[i], 0) << "ray " << i;
  }
}

TEST_P(IntersectTest, TRangeSelectsRoots) {
  // Sphere of radius 1 at z = -10 on the axis: roots at t = 9 and t = 11 for
  // a unit direction, 4.5 and 5.5 for a direction of length 2.
  const Scene scene = stream_scene({sphere_at(0, 0, -10, 1)});
  const float org[3] = {0.f, 0.f, 0.f};
  const float unit[3] = {0.f, 0.f, -1.f}, twice[3] = {0.f, 0.f, -2.f};
  StreamRays rays;
  rays.add(org, unit, 0.f, 8.5f);     // ends before the sphere: miss
  rays.add(org, unit, 9.5f, 100.f);   // starts inside: far root 11
  rays.add(org, unit, 11.5f, 100.f);  // starts past it: miss
  rays.add(org, unit, 0.f, 10.f);     // near root 9
  rays.add(org, twice, 0.f, 4.f);     // miss (4 < 4.5)
  rays.add(org, twice, 5.f, 9.f);     // far root 5.5
  rays.add(org, twice, 0.f, 5.f);     // near root 4.5
  const StreamHits hits = intersect_all(scene, GetParam(), Method::Stable, rays);
  const std::vector<int32_t> want_sphere = {-1, 0, -1, 0, -1, 0, 0};
  const std::vector<double> want_t = {0, 11, 0, 9, 0, 5.5, 4.5};
  for (std::size_t i = 0; i < rays.size(); ++i) {
    EXPECT_EQ(hits.sphere[i], want_sphere[i]) << "ray " << i;
    if (want_sphere[i] >= 0) {
      EXPECT_LE(ulps_from(hits.t[i], want_t[i]), 4.0) << "ray " << i << " t " << hits.t[i];
    }
  }
  // The same ranges for occlusion.
  const std::vector<uint8_t> blocked = occluded_all(scene, GetParam(), Method::Stable, rays);
  for (std::size_t i = 0; i < rays.size(); ++i) EXPECT_EQ(blocked[i], want_sphere[i] >= 0 ? 1 : 0) << "ray " << i;
}

TEST_P(IntersectTest, EmptySceneMissesEverything) {
  Scene scene;
  ASSERT_TRUE(scene.commit().ok());
  for (std::size_t count : {1u, 16u, 33u}) {
    const StreamRays rays = random_rays(count, 50 + count);
    const StreamHits hits = intersect_all(scene, GetParam(), Method::Stable, rays);
    const std::vector<uint8_t> blocked = occluded_all(scene, GetParam(), Method::Stable, rays);
    for (std::size_t i = 0; i < count; ++i) {
      EXPECT_EQ(hits.sphere[i], -1);
      EXPECT_EQ(blocked[i], 0);
    }
  }
}

TEST_P(IntersectTest, ZeroCountIsAccepted) {
  const Scene scene = stream_scene(random_spheres(3, 1));
  StreamRays rays;
  const float o[3] = {0, 0, 0}, d[3] = {0, 0, 1};
  rays.add(o, d);
  StreamHits hits(0);
  EXPECT_TRUE(intersect(scene, GetParam(), Method::Stable, 0, rays.view(), hits.view()).ok());
  EXPECT_TRUE(hits.guards_intact());
}

TEST_P(IntersectTest, NearestOfOverlappingSpheres) {
  // A row of spheres along -z, each overlapping the next: the nearest
  // surface is the first sphere's, whichever order they were added in.
  const std::vector<Sphere> spheres = {sphere_at(0, 0, -8, 1.5f), sphere_at(0, 0, -6, 1.5f),
                                       sphere_at(0, 0, -4, 1.5f), sphere_at(0, 0, -10, 1.5f)};
  const Scene scene = stream_scene(spheres);
  StreamRays rays;
  const float o[3] = {0.f, 0.f, 0.f};
  for (int i = 0; i < 20; ++i) {
    const float d[3] = {0.01f * i, 0.005f * i, -1.f};
    rays.add(o, d);
  }
  const StreamHits hits = intersect_all(scene, GetParam(), Method::Stable, rays);
  expect_matches_reference(spheres, rays, hits);
  for (std::size_t i = 0; i < rays.size(); ++i) EXPECT_EQ(hits.sphere[i], 2) << "ray " << i;
}

INSTANTIATE_TEST_SUITE_P(Isas, IntersectTest, ::testing::ValuesIn(kAllIsas), IsaName());

}  // namespace
}  // namespace raypack::testing
