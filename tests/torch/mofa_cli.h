// The CLI tests' way to run the `mofa` binary built next to the test binary.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace mofa::test {

inline std::filesystem::path mofa_binary() {
  return std::filesystem::read_symlink("/proc/self/exe").parent_path() / "mofa";
}

struct CliRun {
  int status = -1;     // the exit status; -1 when killed by a signal
  std::string output;  // stdout and stderr
};

// Runs `mofa ARGS` (a shell command line's arguments) to the end. With the
// OpenMP policy set, mofa does not re-execute itself: half the start-up.
inline CliRun run_mofa(const std::filesystem::path& binary, const std::string& args) {
  CliRun r;
  const std::string cmd = "OMP_WAIT_POLICY=PASSIVE '" + binary.string() + "' " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace mofa::test
