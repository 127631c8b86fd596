// Whole editor sessions through `mofa-editor --headless --script`: autosave
// and crash recovery after SIGKILL, Ctrl+S, the unsaved-changes prompt on
// quit, and the number fields' commit on Enter. Each test works on its own
// copy of a project and its own state folder ($MOFA_STATE_DIR).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "document/project_file.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Session : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("mofa_session_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "state");
    project_ = dir_ / "p.json";
    fs::copy_file(std::string(MOFA_TEST_DATA) + "/editor/keys.json", project_);
    saved_ = read_all(project_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  std::string script(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string command(const std::string& args) const {
    return "cd '" + dir_.string() + "' && MOFA_STATE_DIR='" + (dir_ / "state").string() + "' exec '" +
           MOFA_EDITOR_BIN + "' --headless --size 960x540 " + args + " > '" + (dir_ / "out.txt").string() +
           "' 2>&1";
  }
  // Runs to the end; the exit code.
  int run(const std::string& args) const {
    const int s = std::system(command(args).c_str());
    return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  }
  // Starts it in the background; its pid (the shell execs the editor).
  pid_t spawn(const std::string& args) const {
    const pid_t pid = fork();
    if (pid == 0) {
      execl("/bin/sh", "sh", "-c", command(args).c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    return pid;
  }
  size_t keys_in(const fs::path& p) const {
    DocumentData d;
    std::string error;
    std::vector<std::string> warnings;
    EXPECT_TRUE(load_project(p.string(), &d, &error, &warnings)) << error;
    return d.keys.size();
  }
  fs::path recovery() const { return dir_ / "state" / "recovery.json"; }

  fs::path dir_, project_;
  std::string saved_;
};

// An edit (a key at the last frame) autosaved, then SIGKILL; the next start
// offers the recovery file, Restore brings the edit back, Ctrl+S writes it
// into the project and removes the recovery file. The project on disk is
// the saved one until then.
TEST_F(Session, AKilledSessionIsRestoredAndCtrlSSavesIt) {
  const size_t before = keys_in(project_);
  const pid_t pid = spawn("--open p.json --autosave-seconds 1 --script " +
                          script("edit.txt", "frames 3\nkey end\nkey k\nframes 1000000\n"));
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(recovery()) && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(recovery())) << read_all(dir_ / "out.txt");
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_TRUE(read_all(project_) == saved_);  // nothing saved is touched by autosave or the kill

  // Restore (Enter in the dialog), then Ctrl+S.
  ASSERT_EQ(run("--recover --autosave-seconds 1 --script " +
                script("restore.txt", "frames 3\nscreenshot offer.png\nkey enter\nframes 3\nkey ctrl+s\nframes 2\n")),
            0)
      << read_all(dir_ / "out.txt");
  EXPECT_EQ(keys_in(project_), before + 1) << "see " << (dir_ / "offer.png");
  EXPECT_FALSE(fs::exists(recovery()));  // saved: nothing left to recover
}

// Killed before its first autosave: no recovery file, nothing offered, the
// project as saved.
TEST_F(Session, AKillBeforeTheFirstAutosaveLosesNothingSaved) {
  const pid_t pid = spawn("--open p.json --autosave-seconds 600 --script " +
                          script("edit.txt", "frames 3\nkey end\nkey k\nframes 1000000\n"));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  EXPECT_FALSE(fs::exists(recovery()));
  EXPECT_TRUE(read_all(project_) == saved_);
}

// Quit with unsaved changes asks first: the script goes on (a screenshot
// after Ctrl+Q is written); Discard quits without touching the file; Save
// writes the edit and quits.
TEST_F(Session, QuitWithUnsavedChangesAsksFirst) {
  const size_t before = keys_in(project_);
  ASSERT_EQ(run("--open p.json --script " +
                script("discard.txt", "frames 3\nkey end\nkey k\nkey ctrl+q\nframes 3\nscreenshot asked.png\n"
                                      "click 492 288\nframes 3\nscreenshot after.png\n")),
            0)
      << read_all(dir_ / "out.txt");
  EXPECT_TRUE(fs::exists(dir_ / "asked.png"));   // still running after Ctrl+Q: the prompt is up
  EXPECT_FALSE(fs::exists(dir_ / "after.png"));  // Discard quit
  EXPECT_NE(read_all(dir_ / "out.txt").find("quit"), std::string::npos);
  EXPECT_TRUE(read_all(project_) == saved_);

  ASSERT_EQ(run("--open p.json --script " +
                script("save.txt", "frames 3\nkey end\nkey k\nkey ctrl+q\nframes 3\nkey enter\nframes 3\n"
                                   "screenshot after.png\n")),
            0);
  EXPECT_FALSE(fs::exists(dir_ / "after.png"));
  EXPECT_EQ(keys_in(project_), before + 1);
}

// Typing 42 into the frames field (double-click makes it a text field)
// applies nothing until Enter, then 42 as one undo step: the path points
// and keys up to frame 41 survive, which applying "4" first would have cut.
TEST_F(Session, ANumberFieldCommitsOnEnterOnly) {
  ASSERT_EQ(run("--open p.json --script " +
                script("frames.txt",
                       "frames 3\nclick 788 78\nclick 788 78\nkey ctrl+a\ntype 42\nframes 2\nscreenshot typing.png\n"
                       "key enter\nframes 2\nkey ctrl+s\nframes 2\n")),
            0)
      << read_all(dir_ / "out.txt");
  DocumentData d;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(load_project(project_.string(), &d, &error, &warnings)) << error;
  EXPECT_EQ(d.settings.frames, 42);
  ASSERT_FALSE(d.keys.empty());
  int kept = 0;
  for (const Keyframe& k : d.keys) kept += k.frame < 42;
  EXPECT_EQ(static_cast<size_t>(kept), d.keys.size());
  EXPECT_GE(kept, 2);  // keys.json keys frames 0 and 30 (below 42), which "4" would have dropped
}

}  // namespace
}  // namespace mofa
