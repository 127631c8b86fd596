// The exported glTF against the tools people will open it with: the Khronos
// glTF-Validator (npm gltf-validator, run by tests/tools/gltf_validate.js)
// and Blender 3.4's importer (Debian `blender`, driven by its own scripting
// interface, the only way to ask it what it imported). Each test skips with
// a message when its tool is absent, and fails instead under CI (CI set):
// scripts/setup.sh installs both, so a missing tool there is a broken setup.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>

#include "bvh/bvh.h"
#include "character/import_character.h"
#include "export/clip_export.h"
#include "retarget/retarget.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

std::string run(const std::string& cmd, int* code) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::array<char, 512> buf;
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

bool have(const std::string& tool) {
  int code = 0;
  run("command -v " + tool, &code);
  return code == 0;
}

bool under_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && *ci != '\0' && std::string(ci) != "false" && std::string(ci) != "0";
}

// Skips with `why`, or fails under CI.
#define MISSING_TOOL(why)                 \
  do {                                    \
    if (under_ci()) FAIL() << (why);      \
    GTEST_SKIP() << "SKIPPED: " << (why); \
  } while (0)

class GltfTools : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mofa_gltf_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    std::string error;
    ASSERT_TRUE(load_bvh_clip(std::string(MOFA_TEST_DATA) + "/editor/walk.bvh", &clip_, &error)) << error;
    for (const char* name : {"walk.glb", "walk.gltf"})
      ASSERT_TRUE(export_clip(clip_, (dir_ / name).string(), &error)) << error;
    // The clip on the Blender-made figure: its nodes, axes and mesh.
    std::vector<std::string> notes;
    ASSERT_TRUE(load_character(std::string(MOFA_TEST_DATA) + "/characters/blender_figure.glb", &figure_, &notes,
                               &error))
        << error;
    Clip on_figure;
    ASSERT_TRUE(retarget_by_names(clip_, figure_.skeleton, &on_figure, nullptr, nullptr, &error)) << error;
    ASSERT_TRUE(export_clip(on_figure, (dir_ / "figure_walk.glb").string(), &error, &figure_)) << error;
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  Clip clip_;
  Character figure_;
};

TEST_F(GltfTools, KhronosValidatorFindsNothing) {
  const std::string modules = std::string(MOFA_SOURCE_DIR) + "/tools/node/node_modules";
  if (!have("node") || !fs::exists(modules + "/gltf-validator"))
    MISSING_TOOL("needs node and " + modules + "/gltf-validator (scripts/setup.sh installs it)");
  for (const char* name : {"walk.glb", "walk.gltf", "figure_walk.glb"}) {
    int code = 0;
    const std::string out = run("NODE_PATH='" + modules + "' node '" + MOFA_SOURCE_DIR +
                                    "/tests/tools/gltf_validate.js' '" + (dir_ / name).string() + "'",
                                &code);
    ASSERT_EQ(code, 0) << out;
    EXPECT_NE(out.find("\"errors\":0,\"warnings\":0"), std::string::npos) << name << ": " << out;
  }
}

TEST_F(GltfTools, BlenderImportsOneArmatureWithEveryBone) {
  if (!have("blender")) MISSING_TOOL("needs blender (Debian package; scripts/setup.sh installs it)");
  // Ours on the mannequin, and the clip written onto the Blender-made figure
  // (its bone names come back, its mesh is the one mesh).
  for (const auto& [file, bone] : {std::pair<const char*, const char*>{"walk.glb", "UpperLeg_L"},
                                   {"figure_walk.glb", "thigh.L"}}) {
    SCOPED_TRACE(file);
    // numpy.bool: Debian's Blender 3.4 glTF importer still uses it; numpy 1.24 removed it.
    const std::string script =
        "import bpy, numpy\n"
        "numpy.bool = bool\n"
        "bpy.ops.wm.read_factory_settings(use_empty=True)\n"
        "bpy.context.scene.render.fps = " +
        std::to_string(static_cast<int>(clip_.fps)) +
        "\n"
        "bpy.ops.import_scene.gltf(filepath='" +
        (dir_ / file).string() +
        "')\n"
        "arms = [o for o in bpy.data.objects if o.type == 'ARMATURE']\n"
        "meshes = [o for o in bpy.data.objects if o.type == 'MESH']\n"
        "r = bpy.data.actions[0].frame_range if bpy.data.actions else (0, -1)\n"
        "named = int(bool(arms) and '" + std::string(bone) + "' in arms[0].data.bones)\n"
        "print('MOFA_RESULT %d %d %d %d %d %d' % (len(arms), len(arms[0].data.bones) if arms else 0, len(meshes), "
        "round(r[0]), round(r[1]), named))\n";
    const fs::path py = dir_ / "check.py";
    FILE* f = std::fopen(py.c_str(), "w");
    std::fputs(script.c_str(), f);
    std::fclose(f);
    int code = 0;
    const std::string out = run("blender -b --factory-startup --python '" + py.string() + "'", &code);
    std::smatch m;
    ASSERT_TRUE(std::regex_search(out, m, std::regex("MOFA_RESULT (\\d+) (\\d+) (\\d+) (-?\\d+) (-?\\d+) (\\d)")))
        << out;
    EXPECT_EQ(std::stoi(m[1]), 1) << "armatures";
    EXPECT_EQ(std::stoi(m[2]), clip_.num_joints()) << "bones";
    EXPECT_EQ(std::stoi(m[3]), 1) << "meshes";
    EXPECT_EQ(std::stoi(m[4]), 0) << "first frame";
    EXPECT_EQ(std::stoi(m[5]), clip_.num_frames - 1) << "last frame";
    EXPECT_EQ(std::stoi(m[6]), 1) << bone;
  }
}

}  // namespace
}  // namespace mofa
