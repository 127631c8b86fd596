#include "file_dialog.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace mofa {
namespace {

namespace fs = std::filesystem;

class FileDialogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mofa_file_dialog_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // An executable shell script standing in for zenity.
  std::string tool(const std::string& name, const std::string& body) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << "#!/bin/sh\n" << body << "\n";
    chmod(p.c_str(), 0755);
    return p.string();
  }

  // Polls until the dialog is no longer open (10 s at most).
  NativeFileDialog::State wait(NativeFileDialog* d, std::string* out) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    NativeFileDialog::State s;
    while ((s = d->poll(out)) == NativeFileDialog::State::kOpen && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return s;
  }

  fs::path dir_;
};

TEST_F(FileDialogTest, ListsFoldersFirstThenMatchingFilesAndSkipsHiddenOnes) {
  for (const char* f : {"a.bvh", "B.BVH", "c.json", ".hidden.bvh", "z.txt"}) std::ofstream(dir_ / f) << "x";
  fs::create_directories(dir_ / "sub");
  fs::create_directories(dir_ / ".git");
  std::vector<DirEntry> e;
  std::string error;
  ASSERT_TRUE(list_folder(dir_.string(), {".bvh"}, &e, &error)) << error;
  ASSERT_EQ(e.size(), 3u);
  EXPECT_TRUE(e[0].directory);
  EXPECT_EQ(e[0].name, "sub");
  EXPECT_EQ(e[1].name, "B.BVH");  // extensions match whatever their case
  EXPECT_EQ(e[2].name, "a.bvh");
  ASSERT_TRUE(list_folder(dir_.string(), {}, &e, &error));
  EXPECT_EQ(e.size(), 5u);  // sub and the four visible files

  EXPECT_FALSE(list_folder((dir_ / "missing").string(), {}, &e, &error));
  EXPECT_NE(error.find("missing"), std::string::npos) << error;
}

TEST_F(FileDialogTest, TheToolsAnswerBecomesThePathWithTheRequestOnItsCommandLine) {
  const std::string args = (dir_ / "args.txt").string();
  const std::string t = tool("zenity", "for a in \"$@\"; do echo \"$a\"; done > " + args + "\necho /some/where/walk.bvh");
  NativeFileDialog d;
  std::string out;
  ASSERT_TRUE(d.start(t, {false, "Import BVH", dir_.string(), "BVH clips", {".bvh"}}, &out)) << out;
  EXPECT_TRUE(d.open());
  ASSERT_EQ(wait(&d, &out), NativeFileDialog::State::kChosen);
  EXPECT_EQ(out, "/some/where/walk.bvh");  // without the newline
  EXPECT_FALSE(d.open());
  std::ifstream in(args);
  std::stringstream got;
  got << in.rdbuf();
  EXPECT_NE(got.str().find("--file-selection\n"), std::string::npos) << got.str();
  EXPECT_NE(got.str().find("--title=Import BVH\n"), std::string::npos) << got.str();
  EXPECT_NE(got.str().find("--filename=" + dir_.string() + "/\n"), std::string::npos) << got.str();
  EXPECT_NE(got.str().find("--file-filter=BVH clips | *.bvh\n"), std::string::npos) << got.str();
  EXPECT_EQ(got.str().find("--save"), std::string::npos);

  // A save dialog asks before replacing a file.
  ASSERT_TRUE(d.start(t, {true, "Export", "clip.glb", "glTF or BVH", {".glb", ".bvh"}}, &out));
  ASSERT_EQ(wait(&d, &out), NativeFileDialog::State::kChosen);
  std::ifstream in2(args);
  std::stringstream got2;
  got2 << in2.rdbuf();
  EXPECT_NE(got2.str().find("--save\n--confirm-overwrite\n"), std::string::npos) << got2.str();
  EXPECT_NE(got2.str().find("*.glb *.bvh"), std::string::npos) << got2.str();
}

TEST_F(FileDialogTest, CancelFailureAndAMissingToolAreToldApart) {
  NativeFileDialog d;
  std::string out;
  ASSERT_TRUE(d.start(tool("cancel", "exit 1"), {}, &out));
  EXPECT_EQ(wait(&d, &out), NativeFileDialog::State::kCancelled);
  ASSERT_TRUE(d.start(tool("broken", "echo 'Gtk-WARNING: cannot open display' >&2\nexit 5"), {}, &out));
  EXPECT_EQ(wait(&d, &out), NativeFileDialog::State::kFailed);
  EXPECT_NE(out.find("status 5"), std::string::npos) << out;
  ASSERT_TRUE(d.start((dir_ / "no-such-tool").string(), {}, &out));
  EXPECT_EQ(wait(&d, &out), NativeFileDialog::State::kFailed);
  EXPECT_NE(out.find("could not run"), std::string::npos) << out;
  EXPECT_EQ(d.poll(&out), NativeFileDialog::State::kIdle);
}

TEST_F(FileDialogTest, ADialogLeftOpenIsClosedWithTheEditor) {
  const auto t0 = std::chrono::steady_clock::now();
  {
    NativeFileDialog d;
    std::string out;
    ASSERT_TRUE(d.start(tool("slow", "exec sleep 30"), {}, &out));
    EXPECT_EQ(d.poll(&out), NativeFileDialog::State::kOpen);
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
}

TEST_F(FileDialogTest, TheToolIsTheOverrideOrNoneWithoutADisplay) {
  const char* saved_display = std::getenv("DISPLAY");
  const std::string display = saved_display ? saved_display : "";
  setenv("MOFA_FILE_DIALOG", "none", 1);
  EXPECT_EQ(NativeFileDialog::find_tool(), "");
  setenv("MOFA_FILE_DIALOG", "/opt/my-zenity", 1);
  EXPECT_EQ(NativeFileDialog::find_tool(), "/opt/my-zenity");
  unsetenv("MOFA_FILE_DIALOG");
  unsetenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if (!wayland || !*wayland) EXPECT_EQ(NativeFileDialog::find_tool(), "");  // no desktop, no desktop dialog
  if (saved_display) setenv("DISPLAY", display.c_str(), 1);
}

}  // namespace
}  // namespace mofa
