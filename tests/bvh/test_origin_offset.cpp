// A brute-force tile bounds its occlusion-ray origins by the surface points
// they are offset from, widened by origin_offset_bound
// (kernel/src/shadow/tile_casters.hpp): every origin occlusion_origin makes
// (kernel/src/shade.hpp) must lie within that bound of its point on every
// axis, or the tile's casters could miss a sphere. Checked on the scalar
// lane code, which every ISA's lanes compute bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "scene.hpp"
#include "scenes/scene_desc.hpp"

#define RAYPACK_ISA origin_offset_test
#include "shade.hpp"
#include "shadow/tile_casters.hpp"

namespace raypack::testing {
namespace {

using namespace raypack::origin_offset_test;

/// Doubles in [0, 1), and log-uniform in [lo, hi), from the tools' SplitMix64.
struct Draw {
  tools::SplitMix64 rng;
  double unit() { return double(rng.next() >> 11) * 0x1p-53; }
  double log_uniform(double lo, double hi) { return lo * std::pow(hi / lo, unit()); }
};

// Spheres from 1e-3 to 1e6 across, centres up to 1e6 from the world origin,
// normals everywhere (along an axis, on a diagonal, at random): the offset
// of each origin from its point stays within the bound, and comes within a
// factor 64 of it somewhere, so the bound is no wider than it needs to be
// by much more than the three times its comment claims.
TEST(OriginOffset, OriginsLieWithinTheTilesBoundOfTheirPoints) {
  Draw draw{{12345}};
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    SphereLanes<float> s;
    const float r = float(draw.log_uniform(1e-3, 1e6));
    const double far = draw.log_uniform(1e-3, 1e6);
    s.center = {float((2 * draw.unit() - 1) * far), float((2 * draw.unit() - 1) * far),
                float((2 * draw.unit() - 1) * far)};
    s.radius = r, s.radius2 = r * r;
    double v[3];
    const int kind = i % 4;
    for (int k = 0; k < 3; ++k) v[k] = kind == 0 ? (k == i % 3 ? 1.0 : 0.0) : kind == 1 ? 1.0 : 2 * draw.unit() - 1;
    if (kind != 0)
      for (double& x : v) x *= draw.unit() < 0.5 ? -1.0 : 1.0;
    const float len = std::sqrt(float(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    if (!(len > 0.f)) continue;
    const Vec3<float> n = {float(v[0]) / len, float(v[1]) / len, float(v[2]) / len};
    const Vec3<float> p = surface_point(s, n), o = occlusion_origin(s, n);
    const float reach = std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
    const double bound = origin_offset_bound(r, reach);
    const double off[3] = {std::fabs(double(o.x) - p.x), std::fabs(double(o.y) - p.y), std::fabs(double(o.z) - p.z)};
    for (int k = 0; k < 3; ++k) {
      ASSERT_LE(off[k], bound) << "sphere r " << r << " at (" << s.center.x << ", " << s.center.y << ", "
                               << s.center.z << "), normal (" << n.x << ", " << n.y << ", " << n.z << "), axis " << k;
      worst = std::max(worst, off[k] / bound);
    }
  }
  EXPECT_GT(worst, 1.0 / 64) << "the bound is far wider than any offset";
}

}  // namespace
}  // namespace raypack::testing
