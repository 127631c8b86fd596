// Whole-file reads, and writes that never leave a file half-written (full
// disk, read-only folder, a crash half-way): a temporary file beside it,
// flushed to disk, then renamed over it.
#pragma once

#include <string>

namespace mofa {

// The file name's extension in lower case, with its dot (".glb"; "" for none).
std::string lower_extension(const std::string& path);

// False with *error "PATH: cannot open (reason)".
bool read_file(const std::string& path, std::string* bytes, std::string* error);

// False with *error naming `path`; the file on disk is then unchanged.
bool write_file_atomic(const std::string& path, const std::string& bytes, std::string* error);

// Appends all of `bytes` (creating the file) or, when the write fails (a
// full disk), none of them: the file is cut back to what it held. False with
// *error naming `path`.
bool append_file(const std::string& path, const std::string& bytes, std::string* error);

}  // namespace mofa
