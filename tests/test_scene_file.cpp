// JSON scene files (tools/scenes/scene_file.hpp): errors name the JSON path of
// the bad value; good files give the values written in them.
#include "scenes/scene_file.hpp"
#include "test_support.hpp"

#ifndef RAYPACK_TEST_SCENES_DIR
#error "RAYPACK_TEST_SCENES_DIR must name tests/scenes"
#endif

namespace raypack::testing {
namespace {

using ::testing::HasSubstr;

std::string fixture(const char* name) { return std::string(RAYPACK_TEST_SCENES_DIR) + "/" + name; }

std::string load_error(const std::string& path) {
  tools::SceneDesc desc;
  std::string error;
  EXPECT_FALSE(tools::load_scene_file(path, &desc, &error)) << path << " should be rejected";
  return error;
}

std::string parse_error(const std::string& text) {
  tools::SceneDesc desc;
  std::string error;
  EXPECT_FALSE(tools::parse_scene_json(text, &desc, &error)) << text << " should be rejected";
  return error;
}

TEST(SceneFile, ValidFileGivesItsValues) {
  tools::SceneDesc desc;
  std::string error;
  ASSERT_TRUE(tools::load_scene_file(fixture("valid_small.json"), &desc, &error)) << error;
  ASSERT_EQ(desc.spheres.size(), 3u);
  EXPECT_EQ(desc.spheres[0].radius, 100.f);
  EXPECT_EQ(desc.spheres[1].albedo[1], 0.25f);
  EXPECT_EQ(desc.spheres[2].albedo[2], 0.5f) << "a number albedo sets all three channels";
  ASSERT_EQ(desc.lights.size(), 1u);
  EXPECT_EQ(desc.lights[0].intensity, 6.f);
  EXPECT_EQ(desc.lights[0].direction[1], -1.5f);
  EXPECT_EQ(desc.camera.width, 32u);
  EXPECT_EQ(desc.camera.height, 24u);
  EXPECT_EQ(desc.camera.vfov_deg, 45.f);
  EXPECT_EQ(desc.background[2], 0.3f);
  Scene scene;
  EXPECT_TRUE(tools::build_scene(desc, &scene).ok());
}

TEST(SceneFile, NegativeRadiusOfFourthSphereNamesIt) {
  const std::string e = load_error(fixture("bad_radius_fourth.json"));
  EXPECT_THAT(e, HasSubstr("spheres[3].radius"));
  EXPECT_THAT(e, HasSubstr("-1"));
  EXPECT_THAT(e, HasSubstr("bad_radius_fourth.json")) << "the message names the file";
}

TEST(SceneFile, ZeroLengthLightDirectionIsRejected) {
  const std::string e = load_error(fixture("zero_light_direction.json"));
  EXPECT_THAT(e, HasSubstr("lights[0].direction"));
  EXPECT_THAT(e, HasSubstr("zero length"));
}

TEST(SceneFile, UnknownKeyIsNamed) {
  const std::string e = load_error(fixture("unknown_key.json"));
  EXPECT_THAT(e, HasSubstr("spheres[0]"));
  EXPECT_THAT(e, HasSubstr("colour"));
}

TEST(SceneFile, NotJsonIsRejected) {
  EXPECT_THAT(load_error(fixture("not_json.json")), HasSubstr("not valid JSON"));
  EXPECT_THAT(parse_error(""), HasSubstr("not valid JSON"));
  EXPECT_THAT(parse_error("{\"spheres\": [}"), HasSubstr("not valid JSON"));
}

TEST(SceneFile, WrongTypesNameTheField) {
  EXPECT_THAT(load_error(fixture("wrong_type.json")), HasSubstr("spheres[0].radius"));
  EXPECT_THAT(parse_error(R"({"spheres": {"center": [0, 0, 0]}})"), HasSubstr("spheres"));
  EXPECT_THAT(parse_error(R"({"spheres": [{"center": [0, 0]}]})"), HasSubstr("spheres[0].center"));
  EXPECT_THAT(parse_error(R"({"spheres": [{"center": [0, "y", 0]}]})"), HasSubstr("spheres[0].center[1]"));
  EXPECT_THAT(parse_error(R"({"camera": {"width": 12.5}})"), HasSubstr("camera.width"));
  EXPECT_THAT(parse_error(R"({"camera": {"vfov": 200}})"), HasSubstr("camera.vfov"));
  EXPECT_THAT(parse_error(R"({"lights": [{"intensity": -3}]})"), HasSubstr("lights[0].intensity"));
  EXPECT_THAT(parse_error(R"({"background": 0.5})"), HasSubstr("background"));
  EXPECT_THAT(parse_error(R"([1, 2, 3])"), HasSubstr("scene"));
}

TEST(SceneFile, MissingFileIsNamed) {
  const std::string e = load_error(fixture("no_such_file.json"));
  EXPECT_THAT(e, HasSubstr("no_such_file.json"));
  EXPECT_THAT(e, HasSubstr("cannot open"));
}

TEST(SceneFile, NonFiniteAndHugeNumbersAreRejected) {
  EXPECT_THAT(parse_error(R"({"spheres": [{"radius": 1e39}]})"), HasSubstr("spheres[0].radius"));
  EXPECT_THAT(parse_error(R"({"spheres": [{"radius": 0}]})"), HasSubstr("spheres[0].radius"));
}

}  // namespace
}  // namespace raypack::testing
