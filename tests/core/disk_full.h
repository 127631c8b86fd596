// Writes that fail as on a full disk, for real: RLIMIT_FSIZE makes write()
// past the limit fail with EFBIG (SIGXFSZ ignored), as ENOSPC fails it, and
// unlike a read-only folder it holds for root too.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace mofa::test {

template <class F>
auto with_file_size_limit(rlim_t bytes, F&& write) {
  rlimit old{};
  EXPECT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  void (*old_handler)(int) = signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = bytes;
  EXPECT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  auto result = write();
  setrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, old_handler);
  return result;
}

inline std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// No temporary file of `name` is left in its folder.
inline void expect_no_leftovers(const std::filesystem::path& file) {
  for (const auto& e : std::filesystem::directory_iterator(file.parent_path())) {
    const std::string n = e.path().filename().string();
    EXPECT_FALSE(n != file.filename().string() && n.rfind(file.filename().string(), 0) == 0)
        << "left behind: " << e.path();
  }
}

}  // namespace mofa::test
