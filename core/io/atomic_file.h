// Writing a file so that a failure (full disk, read-only folder, a crash
// half-way) never leaves it half-written: a temporary file beside it,
// flushed to disk, then renamed over it.
#pragma once

#include <string>

namespace mofa {

// False with *error naming `path`; the file on disk is then unchanged.
bool write_file_atomic(const std::string& path, const std::string& bytes, std::string* error);

}  // namespace mofa
