#include "io/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace mofa {

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

bool read_file(const std::string& path, std::string* bytes, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot open (" + std::strerror(errno) + ")";
    return false;
  }
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) {
    *error = path + ": read failed";
    return false;
  }
  *bytes = s.str();
  return true;
}

namespace {

// All of `bytes` to fd, through short writes and EINTR; 0, else the errno.
int write_all(int fd, const std::string& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : EIO;
    done += static_cast<size_t>(n);
  }
  return 0;
}

}  // namespace

bool write_file_atomic(const std::string& path, const std::string& bytes, std::string* error) {
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) {
    *error = path + ": cannot write (" + std::strerror(errno) + ")";
    return false;
  }
  // A full disk is named as one: it is what a user can do something about.
  auto failed = [&](int err) {
    ::unlink(tmp.c_str());
    const std::string why = err == ENOSPC || err == EDQUOT ? "disk full: " + std::string(std::strerror(err))
                                                           : std::string(std::strerror(err));
    *error = path + ": write failed (" + why + "); the file on disk is unchanged";
    return false;
  };
  if (const int err = write_all(fd, bytes); err != 0) {
    ::close(fd);
    return failed(err);
  }
  // fsync before rename: otherwise a crash can leave the new name pointing
  // at an empty file on some filesystems.
  if (::fsync(fd) != 0 || ::close(fd) != 0) return failed(errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    *error = path + ": cannot replace (" + std::strerror(err) + "); the file on disk is unchanged";
    return false;
  }
  return true;
}

bool append_file(const std::string& path, const std::string& bytes, std::string* error) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644);
  if (fd < 0) {
    *error = path + ": cannot write (" + std::strerror(errno) + ")";
    return false;
  }
  struct stat st {};
  const off_t before = ::fstat(fd, &st) == 0 ? st.st_size : -1;
  if (const int err = write_all(fd, bytes); err != 0) {
    if (before >= 0) (void)!::ftruncate(fd, before);  // best effort: what was there stays either way
    ::close(fd);
    *error = path + ": write failed (" + std::strerror(err) + ")";
    return false;
  }
  if (::close(fd) != 0) {
    *error = path + ": write failed (" + std::strerror(errno) + ")";
    return false;
  }
  return true;
}

}  // namespace mofa
