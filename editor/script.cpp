#include "script.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <fstream>
#include <map>
#include <sstream>

namespace mofa {

namespace {

int key_code(const std::string& name) {
  if (name.size() == 1 && name[0] >= 'a' && name[0] <= 'z') return GLFW_KEY_A + (name[0] - 'a');
  if (name.size() == 1 && name[0] >= '0' && name[0] <= '9') return GLFW_KEY_0 + (name[0] - '0');
  static const std::map<std::string, int> named = {
      {"space", GLFW_KEY_SPACE}, {"left", GLFW_KEY_LEFT},   {"right", GLFW_KEY_RIGHT},
      {"home", GLFW_KEY_HOME},   {"end", GLFW_KEY_END},     {"enter", GLFW_KEY_ENTER},
      {"escape", GLFW_KEY_ESCAPE}, {"delete", GLFW_KEY_DELETE}};
  const auto it = named.find(name);
  return it == named.end() ? -1 : it->second;
}

}  // namespace

bool parse_script_key(const std::string& text, int* code, bool* ctrl, bool* shift) {
  std::string k = text;
  *ctrl = *shift = false;
  for (bool again = true; again;) {
    again = false;
    if (k.rfind("ctrl+", 0) == 0) k = k.substr(5), *ctrl = again = true;
    if (k.rfind("shift+", 0) == 0) k = k.substr(6), *shift = again = true;
  }
  *code = key_code(k);
  return *code >= 0;
}

bool read_script(const std::string& path, std::vector<ScriptEvent>* out, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open script";
    return false;
  }
  static const std::map<std::string, std::pair<int, int>> arity = {
      {"move", {2, 2}}, {"down", {0, 1}}, {"up", {0, 1}},     {"click", {2, 2}},      {"drag", {4, 5}},
      {"wheel", {1, 1}}, {"key", {1, 1}}, {"frames", {1, 1}}, {"screenshot", {1, 1}}, {"type", {1, 1}}};
  std::string text;
  int line = 0;
  std::vector<ScriptEvent> events;
  while (std::getline(in, text)) {
    ++line;
    if (const size_t hash = text.find('#'); hash != std::string::npos) text.resize(hash);
    std::istringstream s(text);
    ScriptEvent e;
    e.line = line;
    if (!(s >> e.op)) continue;
    for (std::string a; s >> a;) e.args.push_back(a);
    const auto it = arity.find(e.op);
    const std::string at = path + ":" + std::to_string(line) + ": ";
    if (it == arity.end()) {
      *error = at + "unknown event '" + e.op + "'";
      return false;
    }
    const int n = static_cast<int>(e.args.size());
    if (n < it->second.first || n > it->second.second) {
      *error = at + "'" + e.op + "' takes " + std::to_string(it->second.first) +
               (it->second.first == it->second.second ? "" : " to " + std::to_string(it->second.second)) + " arguments";
      return false;
    }
    if (e.op == "drag" && n == 5 && e.args[4] != "shift") {
      *error = at + "drag's fifth argument is 'shift' or nothing";
      return false;
    }
    if (e.op != "key" && e.op != "screenshot" && e.op != "down" && e.op != "up" && e.op != "type") {
      for (size_t i = 0; i < e.args.size() && !(e.op == "drag" && i == 4); ++i) {
        const std::string& a = e.args[i];
        char* end = nullptr;
        std::strtod(a.c_str(), &end);
        if (a.empty() || *end != '\0') {
          *error = at + "'" + a + "' is not a number";
          return false;
        }
      }
    }
    if ((e.op == "down" || e.op == "up") && n == 1 && e.args[0] != "left" && e.args[0] != "right" && e.args[0] != "middle") {
      *error = at + "button is left, right or middle";
      return false;
    }
    if (e.op == "key") {
      int code = 0;
      bool ctrl = false, shift = false;
      if (!parse_script_key(e.args[0], &code, &ctrl, &shift)) {
        *error = at + "unknown key '" + e.args[0] + "'";
        return false;
      }
    }
    events.push_back(std::move(e));
  }
  *out = std::move(events);
  return true;
}

}  // namespace mofa
