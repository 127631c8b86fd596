// mofa-editor's command line and start-up failures: exit codes and
// messages that name what is wrong.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace mofa {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int code = -1;
  std::string output;
};

Outcome run(const std::string& env_and_args) {
  const std::string cmd = "MOFA_STATE_DIR=/nonexistent " + env_and_args + " 2>&1";
  Outcome r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 512> buf;
  while (fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const std::string kBin = std::string("'") + MOFA_EDITOR_BIN + "'";

TEST(HeadlessErrors, UnreadableFilesExitOneNamingThem) {
  const std::string bad = std::string(MOFA_TEST_DATA) + "/bvh_bad/channel_count_4.bvh";
  Outcome r = run(kBin + " --headless --open '" + bad + "' --screenshot /tmp/never.png");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("channel_count_4.bvh:"), std::string::npos) << r.output;

  r = run(kBin + " --headless --open /no/such/project.json --screenshot /tmp/never.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("/no/such/project.json"), std::string::npos) << r.output;
}

// File > Open of a character or a README named what it is and where it goes
// (it used to print a raw JSON parse error).
TEST(HeadlessErrors, OpeningTheWrongKindOfFileSaysWhereItGoes) {
  const std::string figure = std::string(MOFA_TEST_DATA) + "/characters/RiggedFigure.glb";
  Outcome r = run(kBin + " --headless --open '" + figure + "' --screenshot /tmp/never.png");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("RiggedFigure.glb: a character file; use File > Import Character"), std::string::npos)
      << r.output;
  r = run(kBin + " --headless --open '" + std::string(MOFA_SOURCE_DIR) + "/README.md' --screenshot /tmp/never.png");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("README.md: not a project (.json) or a clip (.bvh)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("parse error"), std::string::npos) << r.output;
}

TEST(HeadlessErrors, BadFlagsExitTwo) {
  EXPECT_EQ(run(kBin + " --headless --size 10x10").code, 2);
  EXPECT_EQ(run(kBin + " --headless --frame -3").code, 2);
  EXPECT_EQ(run(kBin + " --frobnicate").code, 2);
  EXPECT_EQ(run(kBin + " --screenshot x.png").code, 2);  // needs --headless
}

TEST(HeadlessErrors, BrokenShaderIsNamed) {
  const fs::path dir = fs::temp_directory_path() / ("mofa_res_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(std::string(MOFA_SOURCE_DIR) + "/shaders", dir / "shaders");
  fs::copy(std::string(MOFA_SOURCE_DIR) + "/assets", dir / "assets", fs::copy_options::recursive);
  std::ofstream(dir / "shaders/mesh.frag") << "#version 330 core\nvoid main() { this is not glsl }\n";
  Outcome r = run("MOFA_RESOURCE_DIR='" + dir.string() + "' " + kBin + " --headless --screenshot /tmp/never.png");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("shaders/mesh.frag:"), std::string::npos) << r.output;

  fs::remove(dir / "shaders/line.vert");
  r = run("MOFA_RESOURCE_DIR='" + dir.string() + "' " + kBin + " --headless --screenshot /tmp/never.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("shaders/"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST(HeadlessErrors, NoDisplaySaysHowToRunHeadless) {
  const Outcome r = run("env -u DISPLAY -u WAYLAND_DISPLAY " + kBin);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("--headless"), std::string::npos) << r.output;
}

TEST(HeadlessErrors, BenchPrintsJsonLast) {
  const Outcome r = run(kBin + " --headless --size 320x240 --bench-frames 5");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string last = r.output.substr(r.output.rfind('{'));
  EXPECT_NE(last.find("\"mean_ms\""), std::string::npos) << last;
  EXPECT_NE(last.find("\"p95_ms\""), std::string::npos) << last;
}

}  // namespace
}  // namespace mofa
