// Tangent and nearly tangent rays: judged against the double reference with a
// tolerance band around the tangent (inside it either answer is right, but a
// reported hit must lie near the tangent point).
#include <cmath>

#include "reference/ref_intersect.hpp"
#include "stream_fixtures.hpp"

namespace raypack::testing {
namespace {

// Band: the kernel's discriminant r² - |perp|² carries errors of a few ulps
// of r² from the float direction (about 1e-7 rad, over 3 radii of travel) and
// from perp = f - (f.d)d, i.e. it can misjudge lines within about 1e-6·r of
// the surface. Outside 1e-5·r (ten times that) hit or miss must be right.
constexpr double kTangentBand = 1e-5;
// Inside the band a hit's t must be within 1% of r of the foot point: the
// true half chord there is at most r·sqrt(2·1e-5) = 0.0045·r.
constexpr double kFootTol = 0.01;

class TangentTest : public ::testing::TestWithParam<Isa> {
 protected:
  void SetUp() override { RAYPACK_SKIP_IF_UNSUPPORTED(GetParam()); }
};

void expect_tangent_rays_judged(const Sphere& sphere, const StreamRays& rays, const StreamHits& hits,
                                std::size_t* in_band) {
  const reference::RefSphere ref{reference::from_floats(sphere.center), double(sphere.radius), {}};
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const reference::RefRay ray = rays.ref(i);
    const reference::RefRoots roots = reference::ref_roots(ray, ref);
    if (std::fabs(roots.margin) > kTangentBand) {
      EXPECT_EQ(hits.sphere[i], roots.meets ? 0 : -1) << "ray " << i << " margin " << roots.margin;
      continue;
    }
    ++*in_band;
    if (hits.sphere[i] < 0) continue;
    const double t_foot = -dot(ray.org - ref.center, ray.dir) / dot(ray.dir, ray.dir);
    EXPECT_NEAR(hits.t[i], t_foot, kFootTol * ref.radius / length(ray.dir)) << "ray " << i;
  }
}

TEST_P(TangentTest, ExactlyTangentAxisRays) {
  // |perp| = r exactly in float and in double: lines along x at height r.
  const Sphere s = sphere_at(0.f, 0.f, 0.f, 1.f);
  const Scene scene = stream_scene({s});
  StreamRays rays;
  const float dir[3] = {1.f, 0.f, 0.f};
  for (float h : {1.f, -1.f}) {
    const float o1[3] = {-5.f, h, 0.f}, o2[3] = {-5.f, 0.f, h};
    rays.add(o1, dir), rays.add(o2, dir);
  }
  const StreamHits hits = intersect_all(scene, GetParam(), Method::Stable, rays);
  std::size_t in_band = 0;
  expect_tangent_rays_judged(s, rays, hits, &in_band);
  EXPECT_EQ(in_band, rays.size());
}

TEST_P(TangentTest, FineSweepAcrossTangent) {
  // Lines at r·(1 + k·3e-8), k in [-300, 300]: all inside the band.
  for (const Sphere& s : {sphere_at(0.5f, -0.25f, 2.f, 1.f), sphere_at(-3.f, 7.f, 1.f, 0.125f)}) {
    const Scene scene = stream_scene({s});
    const StreamRays rays = grazing_rays(s, 300, 3e-8, 91);
    const StreamHits hits = intersect_all(scene, GetParam(), Method::Stable, rays);
    std::size_t in_band = 0;
    expect_tangent_rays_judged(s, rays, hits, &in_band);
    EXPECT_GT(in_band, rays.size() * 9 / 10);
  }
}

TEST_P(TangentTest, CoarseSweepAcrossTangent) {
  // Lines at r·(1 + k·2e-6), k in [-400, 400]: mostly outside the band, so
  // hit or miss is judged on nearly every ray.
  for (const Sphere& s : {sphere_at(0.f, 0.f, 0.f, 1.f), sphere_at(2.f, -1.f, 4.f, 0.3f)}) {
    const Scene scene = stream_scene({s});
    const StreamRays rays = grazing_rays(s, 400, 2e-6, 92);
    const StreamHits hits = intersect_all(scene, GetParam(), Method::Stable, rays);
    std::size_t in_band = 0;
    expect_tangent_rays_judged(s, rays, hits, &in_band);
    EXPECT_LT(in_band, rays.size() / 5);
  }
}

INSTANTIATE_TEST_SUITE_P(Isas, TangentTest, ::testing::ValuesIn(kAllIsas), IsaName());

}  // namespace
}  // namespace raypack::testing
