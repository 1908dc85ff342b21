// ISA dispatch: resolve_isa honours RAYPACK_ISA for Auto (set in-process),
// refuses invalid values and unsupported paths, and leaves explicit requests alone.
#include <cstdlib>
#include <optional>

#include "test_support.hpp"

namespace raypack::testing {
namespace {

using ::testing::HasSubstr;

/// Sets RAYPACK_ISA for the scope of a test and restores it afterwards.
class IsaEnv {
 public:
  explicit IsaEnv(const char* value) {
    if (const char* old = std::getenv("RAYPACK_ISA")) saved_ = old;
    if (value) setenv("RAYPACK_ISA", value, 1);
    else unsetenv("RAYPACK_ISA");
  }
  ~IsaEnv() {
    if (saved_) setenv("RAYPACK_ISA", saved_->c_str(), 1);
    else unsetenv("RAYPACK_ISA");
  }
  IsaEnv(const IsaEnv&) = delete;
  IsaEnv& operator=(const IsaEnv&) = delete;

 private:
  std::optional<std::string> saved_;
};

Isa resolved(Isa requested, Status* status) {
  Isa chosen = Isa::Auto;
  *status = resolve_isa(requested, &chosen);
  return chosen;
}

TEST(Dispatch, UnsetEnvironmentPicksBestIsa) {
  IsaEnv env(nullptr);
  Status s;
  EXPECT_EQ(resolved(Isa::Auto, &s), best_isa());
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_TRUE(isa_supported(best_isa()));
  EXPECT_TRUE(isa_supported(Isa::Scalar));
}

TEST(Dispatch, EmptyOrAutoEnvironmentPicksBestIsa) {
  for (const char* value : {"", "auto"}) {
    IsaEnv env(value);
    Status s;
    EXPECT_EQ(resolved(Isa::Auto, &s), best_isa()) << "RAYPACK_ISA='" << value << "'";
    EXPECT_TRUE(s.ok()) << s.message;
  }
}

TEST(Dispatch, EnvironmentOverridesAuto) {
  for (Isa isa : kAllIsas) {
    IsaEnv env(isa_name(isa));
    Status s;
    const Isa chosen = resolved(Isa::Auto, &s);
    if (isa_supported(isa)) {
      EXPECT_TRUE(s.ok()) << s.message;
      EXPECT_EQ(chosen, isa);
    } else {
      EXPECT_EQ(s.code, StatusCode::UnsupportedIsa);
      EXPECT_THAT(s.message, HasSubstr("RAYPACK_ISA"));
      EXPECT_THAT(s.message, HasSubstr(isa_name(isa)));
    }
  }
}

TEST(Dispatch, EnvironmentReachesRender) {
  IsaEnv env("scalar");
  Scene scene;
  ASSERT_TRUE(scene.add_sphere(sphere_at(0, 0, -5, 1)).ok());
  ASSERT_TRUE(scene.commit().ok());
  Camera camera;
  camera.width = 8, camera.height = 6;
  std::vector<float> rgb(8 * 6 * 3);
  RenderStats stats;
  ASSERT_TRUE(render(scene, camera, RenderOptions{}, rgb.data(), &stats).ok());
  EXPECT_EQ(stats.isa, Isa::Scalar);
}

TEST(Dispatch, InvalidEnvironmentValueIsAnError) {
  for (const char* value : {"sse9", "AVX2", "scalar "}) {
    IsaEnv env(value);
    Status s;
    resolved(Isa::Auto, &s);
    EXPECT_EQ(s.code, StatusCode::InvalidArgument) << "RAYPACK_ISA='" << value << "'";
    EXPECT_THAT(s.message, HasSubstr("RAYPACK_ISA"));
    EXPECT_THAT(s.message, HasSubstr(value));
  }
}

TEST(Dispatch, ExplicitRequestIgnoresEnvironment) {
  IsaEnv env("not-an-isa");
  Status s;
  EXPECT_EQ(resolved(Isa::Scalar, &s), Isa::Scalar);
  EXPECT_TRUE(s.ok()) << s.message;
}

TEST(Dispatch, NamesRoundTrip) {
  for (Isa isa : {Isa::Auto, Isa::Scalar, Isa::Avx2, Isa::Avx512}) {
    Isa parsed = Isa::Scalar;
    ASSERT_TRUE(parse_isa(isa_name(isa), &parsed));
    EXPECT_EQ(parsed, isa);
  }
  Isa unchanged = Isa::Avx2;
  EXPECT_FALSE(parse_isa("neon", &unchanged));
  EXPECT_EQ(isa_width(Isa::Scalar), 1u);
  EXPECT_EQ(isa_width(Isa::Avx2), 8u);
  EXPECT_EQ(isa_width(Isa::Avx512), 16u);
}

}  // namespace
}  // namespace raypack::testing
