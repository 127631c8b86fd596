#include "script.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

namespace mofa {
namespace {

// Reads `text` as a script file; returns the error without the file name
// ("" when it reads), and the events.
std::string script_error(const std::string& text, std::vector<ScriptEvent>* events = nullptr) {
  const std::string path = "/tmp/mofa_script_" + std::to_string(getpid()) + ".txt";
  std::ofstream(path) << text;
  std::vector<ScriptEvent> read;
  std::string error;
  const bool ok = read_script(path, &read, &error);
  std::remove(path.c_str());
  if (events) *events = read;
  return ok ? "" : error.substr(error.find(':') + 1);
}

TEST(Script, ReadsEveryEvent) {
  std::vector<ScriptEvent> e;
  ASSERT_EQ(script_error("# comment\nmove 10 20\ndown\nup right\nclick 5 5\ndrag 1 2 3 4\ndrag 1 2 3 4 shift\nwheel -2\n"
                         "\nkey ctrl+shift+z\nkey space\nframes 3\nscreenshot out.png\ntype 4.2/x\n",
                         &e),
            "");
  // One event per non-comment line, in order, with its arguments and line.
  const std::vector<std::pair<std::string, std::vector<std::string>>> want = {
      {"move", {"10", "20"}},     {"down", {}},          {"up", {"right"}},       {"click", {"5", "5"}},
      {"drag", {"1", "2", "3", "4"}}, {"drag", {"1", "2", "3", "4", "shift"}}, {"wheel", {"-2"}},
      {"key", {"ctrl+shift+z"}},  {"key", {"space"}},    {"frames", {"3"}},       {"screenshot", {"out.png"}}, {"type", {"4.2/x"}}};
  ASSERT_EQ(e.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(e[i].op, want[i].first) << i;
    EXPECT_EQ(e[i].args, want[i].second) << i;
  }
  EXPECT_EQ(e[0].line, 2);
  EXPECT_EQ(e[7].line, 10);  // after the blank line 9
  EXPECT_EQ(e.back().line, 14);
}

TEST(Script, ErrorsGiveTheLine) {
  EXPECT_EQ(script_error("move 1 2\njump 3\n"), "2: unknown event 'jump'");
  EXPECT_EQ(script_error("move 1\n"), "1: 'move' takes 2 arguments");
  EXPECT_EQ(script_error("\n\nclick a 2\n"), "3: 'a' is not a number");
  EXPECT_EQ(script_error("key ctrl+f13\n"), "1: unknown key 'ctrl+f13'");
  EXPECT_EQ(script_error("down sideways\n"), "1: button is left, right or middle");
  EXPECT_EQ(script_error("drag 1 2 3 4 ctrl\n"), "1: drag's fifth argument is 'shift' or nothing");
}

TEST(Script, KeysParseModifiers) {
  int code = 0;
  bool ctrl = false, shift = false;
  ASSERT_TRUE(parse_script_key("shift+ctrl+s", &code, &ctrl, &shift));
  EXPECT_TRUE(ctrl);
  EXPECT_TRUE(shift);
  int plain = 0;
  ASSERT_TRUE(parse_script_key("s", &plain, &ctrl, &shift));
  EXPECT_EQ(code, plain);
  EXPECT_FALSE(ctrl);
}

}  // namespace
}  // namespace mofa
