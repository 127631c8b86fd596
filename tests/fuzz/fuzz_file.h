// The readers under fuzz take a path, as a user's file reaches them: each
// input is written to one file per fuzzing process and read back from it.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace mofa_fuzz {

// A broken promise aborts (libFuzzer keeps the input), naming the line.
inline void check_at(bool ok, int line) {
  if (!ok) {
    std::fprintf(stderr, "fuzz check failed at line %d\n", line);
    std::abort();
  }
}
#define check(ok) check_at((ok), __LINE__)

inline std::string input_path(const char* ext) { return "/tmp/mofa_fuzz_" + std::to_string(getpid()) + ext; }

inline std::string write_input(const uint8_t* data, size_t size, const char* ext) {
  const std::string path = input_path(ext);
  FILE* f = std::fopen(path.c_str(), "wb");
  check(f != nullptr);
  check(size == 0 || std::fwrite(data, 1, size, f) == size);
  std::fclose(f);
  return path;
}

// An error is one line that starts with the file's path.
inline void check_error(const std::string& error, const std::string& path) {
  check(error.compare(0, path.size(), path) == 0 && error.find('\n') == std::string::npos);
}

}  // namespace mofa_fuzz
