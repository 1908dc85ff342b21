// The real `raypack` binary on bad scene files: exit status 2, a message on
// stderr that names the problem, and no output file left behind.
#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "raypack/profile.hpp"
#include "test_support.hpp"

#ifndef RAYPACK_CLI_PATH
#error "RAYPACK_CLI_PATH must name the raypack binary"
#endif
#ifndef RAYPACK_TEST_SCENES_DIR
#error "RAYPACK_TEST_SCENES_DIR must name tests/scenes"
#endif

extern char** environ;

namespace raypack::testing {
namespace {

using ::testing::HasSubstr;

struct CliRun {
  int exit_status = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/raypack-cli-test-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    for (const char* f : {"/stdout", "/stderr", "/out.png", "/out.pfm"}) ::unlink((dir_ + f).c_str());
    ::rmdir(dir_.c_str());
  }

  /// Runs raypack with `args`, stdout and stderr captured to files.
  CliRun run(const std::vector<std::string>& args) {
    std::vector<std::string> argv_s = {RAYPACK_CLI_PATH};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const std::string out = dir_ + "/stdout", err = dir_ + "/stderr";
    posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid;
    CliRun r;
    const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    EXPECT_EQ(rc, 0) << "cannot start " << argv[0];
    if (rc != 0) return r;
    int status = 0;
    ::waitpid(pid, &status, 0);
    r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(out), r.err = slurp(err);
    return r;
  }

  /// A bad scene file must give status 2, `message` on stderr, and no image.
  void expect_rejected(const char* scene, const char* message, const char* image = "/out.png") {
    const std::string output = dir_ + image;
    const CliRun r = run({"render", std::string(RAYPACK_TEST_SCENES_DIR) + "/" + scene, "-o", output});
    EXPECT_EQ(r.exit_status, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr(message));
    EXPECT_FALSE(exists(output)) << output << " was written for a bad scene";
  }

  std::string dir_;
};

TEST_F(CliTest, NegativeRadiusExitsTwoWithoutOutput) {
  expect_rejected("bad_radius_fourth.json", "spheres[3].radius");
}

TEST_F(CliTest, OtherBadScenesExitTwoWithoutOutput) {
  struct Case {
    const char *file, *message;
  };
  for (const Case& c : {Case{"zero_light_direction.json", "lights[0].direction"}, Case{"unknown_key.json", "colour"},
                        Case{"not_json.json", "not valid JSON"}, Case{"wrong_type.json", "spheres[0].radius"},
                        Case{"no_such_file.json", "cannot open"}}) {
    SCOPED_TRACE(c.file);
    expect_rejected(c.file, c.message, "/out.png");
    expect_rejected(c.file, c.message, "/out.pfm");
  }
}

TEST_F(CliTest, ValidSceneWritesImage) {
  // The positive control: the same command with a good file succeeds.
  const std::string output = dir_ + "/out.png";
  const CliRun r = run({"render", std::string(RAYPACK_TEST_SCENES_DIR) + "/valid_small.json", "-o", output, "--threads", "1"});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  EXPECT_TRUE(exists(output));
  EXPECT_EQ(slurp(output).substr(1, 3), "PNG");
}

TEST_F(CliTest, BadOptionsExitTwo) {
  EXPECT_EQ(run({"render", "--scene", "default", "--no-output", "--isa", "sse9"}).exit_status, 2);
  EXPECT_EQ(run({"render", "--scene", "no-such-scene", "--no-output"}).exit_status, 2);
  EXPECT_EQ(run({"render", "--scene", "default", "--no-output", "--width", "0"}).exit_status, 2);
  EXPECT_EQ(run({"frobnicate"}).exit_status, 2);
  const CliRun r = run({"render", "--scene", "default"});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_THAT(r.err, HasSubstr("-o"));
}

TEST_F(CliTest, InfoReportsAutoChoice) {
  const CliRun r = run({"info"});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  // What the library resolves in-process, RAYPACK_ISA included.
  Isa want = Isa::Auto;
  ASSERT_TRUE(resolve_isa(Isa::Auto, &want).ok());
  EXPECT_THAT(r.out, HasSubstr(std::string("auto: ") + isa_name(want)));
}

TEST_F(CliTest, ProfilePrintsEveryStageAndTheCountersVerdict) {
  const CliRun r = run({"profile", "--scene", "default", "--width", "64", "--height", "48", "--rounds", "1"});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  for (int k = 0; k < kRenderStageCount; ++k) EXPECT_THAT(r.out, HasSubstr(stage_name(RenderStage(k))));
  EXPECT_THAT(r.out, HasSubstr("whole render"));
  EXPECT_THAT(r.out, HasSubstr("scalar"));
  // Either instructions and IPC, or why there are none.
  EXPECT_THAT(r.out, ::testing::AnyOf(HasSubstr("IPC"), HasSubstr("hardware counters: none")));
}

TEST_F(CliTest, ProfileBadOptionsExitTwo) {
  EXPECT_EQ(run({"profile", "--isa", "sse9"}).exit_status, 2);
  EXPECT_EQ(run({"profile", "--rounds", "0"}).exit_status, 2);
  EXPECT_EQ(run({"profile", "--scene", "no-such-scene"}).exit_status, 2);
}

}  // namespace
}  // namespace raypack::testing
