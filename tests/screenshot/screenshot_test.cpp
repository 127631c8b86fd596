// Golden-image tests: scenes rendered by `mofa-editor --headless` (OSMesa,
// llvmpipe) compared with tests/golden/NAME.png. A failure leaves the
// actual image and a diff (differing pixels red) in <build>/screenshots/.
// Regenerate every golden after an intended visual change with
//   MOFA_UPDATE_GOLDENS=1 ctest --test-dir build -L screenshot
// and look at them before committing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "image_diff.h"
#include "io/png.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

constexpr int kTolerance = 16;           // per channel, of 255
constexpr double kMaxDiffering = 0.002;  // share of pixels beyond the tolerance
constexpr int kMaxDenseBlock = 40;       // of kDiffBlock^2 = 64 in the densest block

struct Shot {
  const char* name;
  const char* args;  // after --headless --size 960x540; paths relative to tests/data/editor
};

const Shot kShots[] = {
    {"empty", ""},
    {"rest_front", "--script rest_front.txt"},
    {"walk_mid_stride", "--open walk.bvh --frame 20"},
    {"walk_follow", "--open walk.bvh --frame 20 --follow"},  // the window's opening view: framed on the body
    {"bones_only", "--open walk.bvh --frame 20 --follow --script bones_only.txt"},  // B: no mannequin
    {"imported_character",
     "--open walk.bvh --frame 20 --follow --script import_character.txt"},  // the Blender figure walks
    {"rigged_figure",
     "--open walk.bvh --frame 5 --follow --script rigged_figure.txt"},  // Khronos' figure, from the side
    {"selected_joint", "--open walk.bvh --frame 20 --script select_knee.txt"},
    {"timeline_keys", "--open keys.json --frame 45"},
    {"timeline_range", "--open keys.json --frame 45 --script timeline_range.txt"},  // start/end typed, zoomed
    {"project_path", "--open path.json --frame 12"},
    {"fast_path", "--open fast_path.json --frame 12 --script fast_path.txt"},  // 15 m in 7 frames: red, named
    {"path_tool", "--script draw_path.txt"},
    {"slide_curve", "--open walk.bvh --frame 20 --script slide_curve.txt"},
    {"path_undo", "--script path_undo.txt"},      // undo/redo through the tools: 3 points, no keys
    {"path_sketch", "--script path_sketch.txt"},  // one drag sketches the path; undone and redone
    {"live_drag", "--live --script live_drag.txt"},  // live mode: the preview while a path point is dragged
    {"menu_shortcuts", "--script menu_shortcuts.txt"},  // Ctrl+Z through an open menu; Escape closes one
    {"candidates",
     "--open strafe.json --script candidates.txt"},  // generated: one chosen, two ghosts; facing arrows
    {"waypoints",
     "--open strafe.json --script waypoints.txt"},  // waypoint mode, a selected point's timing and facing
    {"regenerate_range",
     "--open strafe.json --script regenerate_range.txt"},  // frames 20-35 redone, the rest kept
    {"long_path",
     "--open long_path.json --follow --script long_path.txt"},  // 600 frames (7 windows); timeline zoomed
    {"rotate_hover", "--open walk.bvh --frame 20 --select 6 --script rotate_hover.txt"},
    {"rotate_gizmo", "--open walk.bvh --frame 20 --select 6 --script rotate_gizmo.txt"},  // mid-drag
    {"rotate_undo", "--open walk.bvh --frame 20 --select 6 --script rotate_undo.txt"},
    {"joint_fields", "--size 1280x720 --open strafe.json --select 6 --script joint_fields.txt"},
};

void PrintTo(const Shot& s, std::ostream* os) { *os << s.name; }

const Shot* shot_named(const std::string& name) {
  const Shot* s = std::find_if(std::begin(kShots), std::end(kShots), [&](const Shot& s) { return s.name == name; });
  return s == std::end(kShots) ? nullptr : s;
}

std::string data_dir() { return std::string(MOFA_TEST_DATA) + "/editor"; }

// Renders a shot into DIR/NAME.png; false with the command on failure. Each
// test has its own DIR, so tests running at once (ctest -j) never share a file.
bool render(const Shot& s, std::string* out_path, std::string* error,
            const std::string& dir = "screenshots") {
  fs::create_directories(dir);
  const std::string out = fs::absolute(dir + "/" + std::string(s.name) + ".png").string();
  fs::remove(out);
  const std::string cmd = "cd '" + data_dir() + "' && MOFA_STATE_DIR=/nonexistent '" + MOFA_EDITOR_BIN +
                          "' --headless --size 960x540 " + s.args + " --screenshot '" + out + "'";
  if (std::system(cmd.c_str()) != 0 || !fs::exists(out)) {
    *error = "failed: " + cmd;
    return false;
  }
  *out_path = out;
  return true;
}

ImageDiff diff_against_golden(const RgbImage& actual, const std::string& golden_name, std::string* error) {
  RgbImage golden;
  if (!read_png_rgb(std::string(MOFA_GOLDEN_DIR) + "/" + golden_name + ".png", &golden, error)) return {};
  return compare_images(actual, golden, kTolerance);
}

bool matches(const ImageDiff& d) {
  return d.same_size && d.differing_share <= kMaxDiffering && d.densest_block <= kMaxDenseBlock;
}

class Screenshot : public ::testing::TestWithParam<Shot> {};

TEST_P(Screenshot, MatchesGolden) {
  const Shot& s = GetParam();
  std::string path, error;
  ASSERT_TRUE(render(s, &path, &error)) << error;
  RgbImage actual;
  ASSERT_TRUE(read_png_rgb(path, &actual, &error)) << error;
  const std::string golden = std::string(MOFA_GOLDEN_DIR) + "/" + s.name + ".png";
  if (const char* u = std::getenv("MOFA_UPDATE_GOLDENS"); u && std::string(u) == "1") {
    fs::copy_file(path, golden, fs::copy_options::overwrite_existing);
    GTEST_SKIP() << "golden updated: " << golden;
  }
  const ImageDiff d = diff_against_golden(actual, s.name, &error);
  ASSERT_TRUE(error.empty()) << error << " (regenerate: MOFA_UPDATE_GOLDENS=1 ctest -L screenshot)";
  if (!matches(d)) {
    const std::string diff_path = "screenshots/" + std::string(s.name) + ".diff.png";
    if (d.same_size) write_png_rgb(diff_path, d.diff.width, d.diff.height, d.diff.rgb, &error);
    FAIL() << s.name << ": " << (d.same_size ? "" : "size differs; ") << d.differing_share * 100.0
           << "% of pixels differ by more than " << kTolerance << " (max " << d.max_channel_diff << "), "
           << d.densest_block << " of " << kDiffBlock * kDiffBlock << " in the densest " << kDiffBlock << "x"
           << kDiffBlock << " block; actual " << path << ", diff " << fs::absolute(diff_path).string();
  }
}

INSTANTIATE_TEST_SUITE_P(Golden, Screenshot, ::testing::ValuesIn(kShots),
                         [](const ::testing::TestParamInfo<Shot>& i) { return std::string(i.param.name); });

// The comparison is not vacuous: a different scene fails it, and so does
// a golden with a small patch painted over it, in every scene.
TEST(ScreenshotCompare, ASelectedJointIsADifference) {
  std::string path, error;
  ASSERT_NE(shot_named("selected_joint"), nullptr);
  ASSERT_TRUE(render(*shot_named("selected_joint"), &path, &error, "screenshots/compare_selected")) << error;
  RgbImage actual;
  ASSERT_TRUE(read_png_rgb(path, &actual, &error)) << error;
  const ImageDiff d = diff_against_golden(actual, "walk_mid_stride", &error);
  ASSERT_TRUE(error.empty()) << error;
  EXPECT_FALSE(matches(d)) << d.differing_share;
}

// A ring drag turns the arm, and Ctrl+Z after it (one step) turns it back.
TEST(ScreenshotCompare, UndoingARingDragRestoresThePose) {
  const Shot* undone = shot_named("rotate_undo");
  for (const Shot* s : {shot_named("rotate_gizmo"), undone}) {
    ASSERT_NE(s, nullptr);
    std::string path, error;
    ASSERT_TRUE(render(*s, &path, &error, "screenshots/compare_undo")) << error;
    RgbImage actual;
    ASSERT_TRUE(read_png_rgb(path, &actual, &error)) << error;
    const ImageDiff d = diff_against_golden(actual, "rotate_hover", &error);
    ASSERT_TRUE(error.empty()) << error;
    EXPECT_EQ(matches(d), s == undone) << s->name << ": " << d.differing_share;
  }
}

TEST(ScreenshotCompare, APatchOnAnyGoldenIsCaught) {
  for (const Shot& s : kShots) {
    RgbImage golden;
    std::string error;
    ASSERT_TRUE(read_png_rgb(std::string(MOFA_GOLDEN_DIR) + "/" + s.name + ".png", &golden, &error)) << error;
    RgbImage patched = golden;
    // 16 x 16 pixels (0.05% of 960 x 540, a quarter of the share limit) in
    // the viewport, colour inverted, at an offset that straddles blocks.
    for (int y = 203; y < 219; ++y)
      for (int x = 301; x < 317; ++x)
        for (int c = 0; c < 3; ++c) {
          uint8_t& v = patched.rgb[(static_cast<size_t>(y) * patched.width + x) * 3 + c];
          v = static_cast<uint8_t>(v < 128 ? 255 : 0);
        }
    EXPECT_TRUE(matches(compare_images(golden, golden, kTolerance))) << s.name;
    EXPECT_FALSE(matches(compare_images(patched, golden, kTolerance))) << s.name;
  }
}

}  // namespace
}  // namespace mofa
