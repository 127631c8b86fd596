#include "args.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>

namespace mofa::cli {

Args::Args(std::vector<std::string> argv, std::set<std::string> valued, std::set<std::string> flags) {
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
    } else if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
      std::string name = a.substr(2), value;
      const size_t eq = name.find('=');
      const bool inline_value = eq != std::string::npos;
      if (inline_value) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      if (valued.count(name)) {
        if (!inline_value) {
          if (i + 1 >= argv.size()) {
            error_ = "option --" + name + " needs a value";
            return;
          }
          value = argv[++i];
        }
        values_[name] = value;
      } else if (flags.count(name) && !inline_value) {
        flags_set_.insert(name);
      } else {
        error_ = "unknown option " + a;
        return;
      }
    } else {
      positional_.push_back(a);
    }
  }
}

bool Args::has(const std::string& name) const { return values_.count(name) || flags_set_.count(name); }

std::string Args::get(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

namespace {

// values[name] read by parse (strtod, strtol): the whole string, in range;
// else *error names the option, what it expects and what it got.
template <class T, class Parse>
bool get_number(const std::map<std::string, std::string>& values, const std::string& name, T fallback,
                const char* expects, Parse parse, T* out, std::string* error) {
  auto it = values.find(name);
  if (it == values.end()) {
    *out = fallback;
    return true;
  }
  char* end = nullptr;
  errno = 0;
  *out = parse(it->second.c_str(), &end);
  if (it->second.empty() || *end != '\0' || errno != 0) {
    *error = "--" + name + " expects " + expects + ", got '" + it->second + "'";
    return false;
  }
  return true;
}

}  // namespace

bool Args::get_double(const std::string& name, double fallback, double* out) {
  return get_number(values_, name, fallback, "a number", [](const char* s, char** e) { return std::strtod(s, e); },
                    out, &error_);
}

bool Args::get_int(const std::string& name, long fallback, long* out) {
  return get_number(values_, name, fallback, "an integer",
                    [](const char* s, char** e) { return std::strtol(s, e, 10); }, out, &error_);
}

int usage_error(const std::string& usage, const std::string& message) {
  std::fprintf(stderr, "mofa: %s\n%s", message.c_str(), usage.c_str());
  return kExitUsage;
}

int command_error(const std::string& command, const std::string& message) {
  std::fprintf(stderr, "mofa %s: %s\n", command.c_str(), message.c_str());
  return kExitError;
}

}  // namespace mofa::cli
