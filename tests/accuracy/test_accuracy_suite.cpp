// Pins what `raypack accuracy` finds, for every method on every ISA: every
// count and error here is measured against the __float128 reference.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "cases.hpp"
#include "isa_paths.hpp"
#include "measure.hpp"

namespace raypack::testing {
namespace {

// The harness behind `raypack accuracy` (tools/accuracy).
using namespace raypack::accuracy;

constexpr std::size_t kRaysPerCase = 600;

const std::vector<AccuracyCase>& suite() {
  static const std::vector<AccuracyCase> cases = build_suite(kRaysPerCase, 7);
  return cases;
}

const std::vector<CaseReference>& references() {
  static const std::vector<CaseReference> refs = [] {
    std::vector<CaseReference> out;
    for (const AccuracyCase& c : suite()) out.push_back(reference_for(c));
    return out;
  }();
  return refs;
}

// Results per method and ISA, measured once for the whole binary.
const std::vector<CaseResult>& results(Method method, Isa isa) {
  static std::map<std::pair<int, int>, std::vector<CaseResult>> cache;
  auto& slot = cache[{int(method), int(isa)}];
  if (slot.empty()) {
    for (std::size_t i = 0; i < suite().size(); ++i) {
      CaseResult r;
      std::string error;
      EXPECT_TRUE(measure_case(suite()[i], references()[i], method, isa, &r, &error)) << error;
      slot.push_back(r);
    }
  }
  return slot;
}

const CaseResult& result(Method method, Isa isa, const std::string& name) {
  for (const CaseResult& r : results(method, isa))
    if (r.case_name == name) return r;
  ADD_FAILURE() << "no case " << name;
  static const CaseResult none;
  return none;
}

std::size_t misclassified(const CaseResult& r) { return r.false_hits + r.false_misses + r.missed_near_hits; }

class AccuracyOnIsa : public ::testing::TestWithParam<Isa> {
 protected:
  void SetUp() override {
    RAYPACK_SKIP_IF_UNSUPPORTED(GetParam());
  }
};

TEST(AccuracySuite, InputsAreExactlyWhatTheKernelSees) {
  // Float length exactly 1 makes the kernel's normalisation the identity.
  auto length = [](const float* d) { return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]); };
  for (const AccuracyCase& c : suite()) {
    float light[3];
    light_vector(c.light_direction, light);
    EXPECT_EQ(length(light), 1.f) << c.name;
    if (c.directions != Directions::Unit) continue;
    for (std::size_t i = 0; i < c.rays.size(); ++i) ASSERT_EQ(length(c.rays[i].dir), 1.f) << c.name << " ray " << i;
  }
}

TEST_P(AccuracyOnIsa, NaiveAndGeometricMisjudgeTheSilhouetteFarAway) {
  // About 4096 radii away c = |f|² - r² (naive) and d² = L·L - tca² (geometric)
  // have lost r² to rounding: many rays outside the undecidable band are misjudged.
  for (const char* name : {"far_4.1e+03", "tangent_4.1e+03", "far_1e+05"}) {
    for (Method m : {Method::Naive, Method::Geometric}) {
      const CaseResult& r = result(m, GetParam(), name);
      EXPECT_GT(misclassified(r), r.rays / 50) << name << " " << method_name(m);
      EXPECT_GT(r.worst_misclassified_bands, 10.0) << name << " " << method_name(m);
    }
  }
  // ...while close by they still classify correctly but t already drifts by tens of ulps.
  const CaseResult& close = result(Method::Naive, GetParam(), "far_31.6");
  EXPECT_EQ(misclassified(close), 0u);
  EXPECT_GT(spread_of(close.t_ulps).p99, 16.0);
}

TEST_P(AccuracyOnIsa, StableAndPreciseClassifyEveryCase) {
  for (Method m : {Method::Stable, Method::Precise}) {
    for (const CaseResult& r : results(m, GetParam())) {
      // Origins near a huge surface are where stable's float c = |f|² - r²
      // has no digits left (the issue exempts them; precise is for them): a
      // build whose libm rounds the case inputs differently (the sanitizer
      // build) found one false hit of stable in "planet".
      if (m == Method::Stable && r.near_surface) continue;
      EXPECT_LT(r.undecidable, r.rays) << r.case_name;  // something was judged
      if (m == Method::Stable && r.directions != Directions::Unit) {
        // Stable decides hit or miss in float on the direction normalised in
        // float, which turns by up to about an ulp: at millions of radii
        // (far_3.16e+06/scaled, far_1e+07/scaled) that is beyond the band
        // of half-ulp input moves, and a few rays just outside it (measured:
        // 1 and 9 of 2000, within 1.81 bands) are misjudged.
        EXPECT_LE(r.worst_misclassified_bands, 2.0) << r.case_name;
        EXPECT_LE(misclassified(r), r.rays / 100) << r.case_name;
        continue;
      }
      EXPECT_EQ(r.false_hits, 0u) << r.case_name << " " << method_name(m);
      EXPECT_EQ(r.false_misses, 0u) << r.case_name << " " << method_name(m);
      EXPECT_EQ(r.missed_near_hits, 0u) << r.case_name << " " << method_name(m);
    }
  }
}

TEST_P(AccuracyOnIsa, StableIsBackwardStable) {
  // t and the normal within a few times what half-ulp moves of the float
  // inputs cause, everywhere (measured: at most ~2 at 2000 rays per case);
  // the median within an ulp away from near-surface origins.
  std::vector<double> ulps;
  for (const CaseResult& r : results(Method::Stable, GetParam())) {
    EXPECT_LE(spread_of(r.t_cond).max, 3.0) << r.case_name;
    EXPECT_LE(spread_of(r.normal_cond).max, 3.0) << r.case_name;
    if (!r.near_surface) ulps.insert(ulps.end(), r.t_ulps.begin(), r.t_ulps.end());
  }
  EXPECT_LE(spread_of(ulps).median, 1.0);
}

TEST_P(AccuracyOnIsa, StableStreamsBeatEmbreesBoundsOnEveryCase) {
  // The target: median at most 0.5 ulp and p99 at most 2 on every
  // case, directions as given included (Embree 3.13.5 measured a worst
  // median of 0.72 and a worst p99 of 4.05 there). The float t errs by
  // about an ulp where f = o - c rounds (far spheres: medians 0.4 to 1.1
  // before) and by many ulps near tangency once the direction is normalised
  // in float (tangent_64/scaled: p99 23.6 before); every hit's t is now
  // refined in double on the caller's own ray (kernel/src/refine.hpp): a
  // Newton step, or the full root where one step may fall short. Each of
  // the three guards sending lanes to the full root (grazing, near the
  // surface, over 1024 radii) is needed for the maximum below.
  for (const CaseResult& r : results(Method::Stable, GetParam())) {
    EXPECT_LE(spread_of(r.t_ulps).median, 0.5) << r.case_name;
    EXPECT_LE(spread_of(r.t_ulps).p99, 2.0) << r.case_name;
    // Measured: the refined t rounded once, at most half an ulp and a hair.
    EXPECT_LE(spread_of(r.t_ulps).max, 0.5 + 1e-6) << r.case_name;
  }
}

TEST_P(AccuracyOnIsa, PreciseIsCorrectlyRoundedForDirectionsAsGiven) {
  // Precise traces the caller's direction (times a power of two) in double,
  // never normalised in float; its t is correctly rounded on every case and
  // style, the normal within 1e-7 rad (measured: at most 5e-8).
  // Normalising in float, t was 8.2 ulps off at p99 on tangent_64/given
  // and 23.6 on tangent_64/scaled.
  for (Directions style : {Directions::Given, Directions::Scaled}) {
    std::size_t cases = 0;
    for (const CaseResult& r : results(Method::Precise, GetParam())) {
      if (r.directions != style) continue;
      ++cases;
      EXPECT_LE(spread_of(r.t_ulps).max, 0.5 + 1e-6) << r.case_name;
      EXPECT_LE(spread_of(r.normal_rad).max, 1e-7) << r.case_name;
      EXPECT_EQ(misclassified(r), 0u) << r.case_name;
    }
    EXPECT_EQ(cases, suite().size() / 3) << directions_name(style);
  }
}

TEST_P(AccuracyOnIsa, PreciseIsCorrectlyRoundedEvenNearAHugeSurface) {
  for (const CaseResult& r : results(Method::Precise, GetParam())) {
    // The double root, and exact sign tests in quad where its error bound
    // reaches the midpoint between two floats: t is the float nearest the
    // reference (the hair is the reference's own rounding to double).
    EXPECT_LE(spread_of(r.t_ulps).max, 0.5 + 1e-6) << r.case_name;
    EXPECT_LE(spread_of(r.t_rel).max, 1e-7) << r.case_name;
    EXPECT_LE(spread_of(r.normal_rad).max, 1e-7) << r.case_name;
  }
}

TEST_P(AccuracyOnIsa, StreamsHoldTNearAHugeSurface) {
  // Camera one unit above a sphere of radius 1e5: |f|² - r² rounds at
  // ulp(1e10) in float. Precise is in double throughout; stable's stream t
  // is the double root of the hit its float test found.
  for (const char* name : {"ground_r1e5", "ground_r1e5/given", "ground_r1e5/scaled"}) {
    EXPECT_LE(spread_of(result(Method::Stable, GetParam(), name).t_rel).max, 1e-7) << name;
    EXPECT_LE(spread_of(result(Method::Precise, GetParam(), name).t_rel).max, 1e-7) << name;
  }
}

TEST_P(AccuracyOnIsa, NoShadowAcneAndNoSwallowedGaps) {
  for (Method m : {Method::Stable, Method::Naive, Method::Geometric, Method::Precise}) {
    for (const CaseResult& r : results(m, GetParam())) {
      EXPECT_EQ(r.self_intersections, 0u) << r.case_name << " " << method_name(m);
      EXPECT_EQ(r.origin_inside, 0u) << r.case_name << " " << method_name(m);
      EXPECT_EQ(r.gaps_swallowed, 0u) << r.case_name << " " << method_name(m);
      if (m == Method::Stable || m == Method::Precise) {
        EXPECT_EQ(r.false_occlusions, 0u) << r.case_name << " " << method_name(m);
        EXPECT_EQ(r.missed_occlusions, 0u) << r.case_name << " " << method_name(m);
      }
    }
  }
}

TEST_P(AccuracyOnIsa, GapCasesReallyCastShadows) {
  // Without blocked rays "no swallowed gap" would prove nothing.
  for (const char* name : {"touching", "pair_gap1e-05", "shell_r1_gap1e-05", "shell_r1000_gap1e-04"}) {
    const CaseResult& r = result(Method::Stable, GetParam(), name);
    EXPECT_GT(r.reference_blocked, r.shadow_rays / 20) << name;
  }
}

TEST_P(AccuracyOnIsa, AnswersAreBitIdenticalToScalar) {
  for (Method m : {Method::Stable, Method::Naive, Method::Geometric, Method::Precise}) {
    const std::vector<CaseResult>& here = results(m, GetParam());
    const std::vector<CaseResult>& scalar = results(m, Isa::Scalar);
    for (std::size_t i = 0; i < here.size(); ++i)
      EXPECT_EQ(here[i].answer_hash, scalar[i].answer_hash) << here[i].case_name << " " << method_name(m);
  }
}

INSTANTIATE_TEST_SUITE_P(Isas, AccuracyOnIsa, ::testing::Values(Isa::Scalar, Isa::Avx2, Isa::Avx512),
                         [](const ::testing::TestParamInfo<Isa>& info) { return std::string(isa_name(info.param)); });

}  // namespace
}  // namespace raypack::testing
