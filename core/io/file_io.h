// Whole-file reads, and writes that never leave a file half-written (full
// disk, read-only folder, a crash half-way): a temporary file beside it,
// flushed to disk, then renamed over it.
#pragma once

#include <string>

namespace mofa {

// False with *error "PATH: cannot open (reason)".
bool read_file(const std::string& path, std::string* bytes, std::string* error);

// False with *error naming `path`; the file on disk is then unchanged.
bool write_file_atomic(const std::string& path, const std::string& bytes, std::string* error);

}  // namespace mofa
