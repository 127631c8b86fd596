#include "file_dialog.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace mofa {
namespace {

namespace fs = std::filesystem;

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  size_t at = 0;
  while (at <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', at), dirs.size());
    const std::string dir = dirs.substr(at, end - at);
    if (!dir.empty() && access((dir + "/" + program).c_str(), X_OK) == 0) return true;
    at = end + 1;
  }
  return false;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// "*.bvh *.json": the patterns both tools take.
std::string patterns(const std::vector<std::string>& extensions) {
  std::string p;
  for (const std::string& e : extensions) p += (p.empty() ? "*" : " *") + e;
  return p.empty() ? "*" : p;
}

std::vector<std::string> command_line(const std::string& tool, const FileDialogRequest& r) {
  std::string start = r.start;
  std::error_code ec;
  if (fs::is_directory(start, ec) && !start.empty() && start.back() != '/') start += '/';  // open inside it
  const std::string name = r.filter_name.empty() ? "Files" : r.filter_name;
  if (fs::path(tool).filename() == "kdialog") {
    return {tool, "--title", r.title, r.save ? "--getsavefilename" : "--getopenfilename", start,
            patterns(r.extensions) + "|" + name};
  }
  std::vector<std::string> a = {tool, "--file-selection", "--title=" + r.title, "--filename=" + start};
  if (r.save) a.insert(a.begin() + 2, {"--save", "--confirm-overwrite"});
  if (!r.extensions.empty()) {
    a.push_back("--file-filter=" + name + " | " + patterns(r.extensions));
    a.push_back("--file-filter=All files | *");
  }
  return a;
}

}  // namespace

std::string NativeFileDialog::find_tool() {
  if (const char* t = std::getenv("MOFA_FILE_DIALOG"); t && *t) return std::strcmp(t, "none") ? t : "";
  const char* x = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  if (!(x && *x) && !(w && *w)) return "";
  const char* desktop = std::getenv("XDG_CURRENT_DESKTOP");
  const bool kde = desktop && std::strstr(desktop, "KDE");
  for (const char* t : kde ? std::vector<const char*>{"kdialog", "zenity"} : std::vector<const char*>{"zenity", "kdialog"})
    if (on_path(t)) return t;
  return "";
}

NativeFileDialog::~NativeFileDialog() {
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
  }
  if (fd_ >= 0) close(fd_);
}

bool NativeFileDialog::start(const std::string& tool, const FileDialogRequest& request, std::string* error) {
  if (pid_ > 0) {
    *error = "a file dialog is already open";
    return false;
  }
  const std::vector<std::string> args = command_line(tool, request);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int fds[2];
  if (pipe(fds) != 0) {
    *error = std::string("file dialog: pipe: ") + std::strerror(errno);
    return false;
  }
  const pid_t pid = fork();
  if (pid < 0) {
    *error = std::string("file dialog: fork: ") + std::strerror(errno);
    close(fds[0]), close(fds[1]);
    return false;
  }
  if (pid == 0) {  // the child: its stdout is the answer; GTK's chatter on stderr goes nowhere
    dup2(fds[1], STDOUT_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) dup2(null, STDERR_FILENO);
    close(fds[0]), close(fds[1]);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  close(fds[1]);
  fcntl(fds[0], F_SETFL, fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  pid_ = pid, fd_ = fds[0], tool_ = tool;
  output_.clear();
  return true;
}

NativeFileDialog::State NativeFileDialog::poll(std::string* out) {
  if (pid_ <= 0) return State::kIdle;
  char buf[4096];
  for (ssize_t n; (n = read(fd_, buf, sizeof buf)) > 0;) output_.append(buf, static_cast<size_t>(n));
  int status = 0;
  const pid_t done = waitpid(pid_, &status, WNOHANG);
  if (done == 0) return State::kOpen;
  for (ssize_t n; (n = read(fd_, buf, sizeof buf)) > 0;) output_.append(buf, static_cast<size_t>(n));
  close(fd_);
  fd_ = -1, pid_ = -1;
  while (!output_.empty() && (output_.back() == '\n' || output_.back() == '\r')) output_.pop_back();
  const std::string name = fs::path(tool_).filename().string();
  if (done < 0) {
    *out = name + ": " + std::strerror(errno);
    return State::kFailed;
  }
  if (WIFSIGNALED(status)) {
    *out = name + " was killed by signal " + std::to_string(WTERMSIG(status));
    return State::kFailed;
  }
  const int code = WEXITSTATUS(status);
  if (code == 0 && !output_.empty() && output_.find('\n') == std::string::npos) {
    *out = output_;
    return State::kChosen;
  }
  if (code == 1 || (code == 0 && output_.empty())) return State::kCancelled;
  *out = code == 127 ? "could not run " + tool_ : name + " exited with status " + std::to_string(code);
  return State::kFailed;
}

bool list_folder(const std::string& folder, const std::vector<std::string>& extensions,
                 std::vector<DirEntry>* entries, std::string* error) {
  entries->clear();
  std::error_code ec;
  fs::directory_iterator it(folder.empty() ? "." : folder, ec), end;
  if (ec) {
    *error = folder + ": " + ec.message();
    return false;
  }
  for (; it != end; it.increment(ec)) {
    if (ec) {
      *error = folder + ": " + ec.message();
      return false;
    }
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    std::error_code type_ec;
    const bool dir = it->is_directory(type_ec);  // follows links, as a user expects
    if (!dir) {
      const std::string ext = lower(it->path().extension().string());
      if (!extensions.empty() &&
          std::none_of(extensions.begin(), extensions.end(), [&](const std::string& e) { return lower(e) == ext; }))
        continue;
    }
    entries->push_back({name, dir});
  }
  std::sort(entries->begin(), entries->end(), [](const DirEntry& a, const DirEntry& b) {
    return a.directory != b.directory ? a.directory : a.name < b.name;
  });
  return true;
}

}  // namespace mofa
