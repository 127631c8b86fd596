// Tiny argument parser shared by every `mofa` command. A command declares the
// options it knows; anything else is a usage error (exit 2).
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

namespace mofa::cli {

constexpr int kExitOk = 0;
constexpr int kExitError = 1;  // the command ran and failed (bad file, ...)
constexpr int kExitUsage = 2;  // the command line itself is wrong

class Args {
 public:
  // valued: options that take a value ("--fps"); flags: options that do not.
  Args(std::vector<std::string> argv, std::set<std::string> valued, std::set<std::string> flags);

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  bool help() const { return help_; }
  const std::vector<std::string>& positional() const { return positional_; }
  bool has(const std::string& name) const;
  std::string get(const std::string& name, const std::string& fallback = "") const;
  // Numeric options: false (and error()) if present but not a number.
  bool get_double(const std::string& name, double fallback, double* out);
  bool get_int(const std::string& name, long fallback, long* out);

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_set_;
  std::vector<std::string> positional_;
  std::string error_;
  bool help_ = false;
};

// Prints "mofa <cmd>: <message>" and the usage to stderr; returns kExitUsage.
int usage_error(const std::string& usage, const std::string& message);
// Prints "mofa <command>: <message>" to stderr; returns kExitError.
int command_error(const std::string& command, const std::string& message);

}  // namespace mofa::cli
