// Choosing a file: the desktop's own dialog (zenity or kdialog, as
// portable-file-dialogs does it) run as a child process, so the window
// keeps drawing while it is open; and the folder listing the editor's own
// browser shows where neither is installed (ui_files.cpp). No ImGui here.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace mofa {

struct FileDialogRequest {
  bool save = false;  // a file to write (may not exist yet), else one to read
  std::string title;
  std::string start;                    // the folder or file it opens at
  std::string filter_name;              // "Clips and projects"
  std::vector<std::string> extensions;  // ".bvh", ".json"; empty: any file
};

class NativeFileDialog {
 public:
  // "zenity" or "kdialog" when one is on the PATH and a display is set,
  // else "". $MOFA_FILE_DIALOG names another program of the same command
  // line as zenity's (tests), or "none".
  static std::string find_tool();

  NativeFileDialog() = default;
  NativeFileDialog(const NativeFileDialog&) = delete;
  NativeFileDialog& operator=(const NativeFileDialog&) = delete;
  ~NativeFileDialog();  // a dialog still open is closed (SIGTERM)

  // Starts `tool` on the request; false with *error when it cannot run.
  bool start(const std::string& tool, const FileDialogRequest& request, std::string* error);
  enum class State { kIdle, kOpen, kChosen, kCancelled, kFailed };
  // Non-blocking, once a frame. kChosen: *out is the path; kFailed: *out says
  // why (the tool crashed or said something unexpected). After kChosen,
  // kCancelled or kFailed the dialog is idle again.
  State poll(std::string* out);
  bool open() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;  // the child's stdout
  std::string tool_, output_;
};

struct DirEntry {
  std::string name;
  bool directory = false;
};
// Folders first, then files with one of `extensions` (case-insensitive;
// empty: all), each group by name; hidden entries left out. False with
// *error naming the folder when it cannot be read.
bool list_folder(const std::string& folder, const std::vector<std::string>& extensions,
                 std::vector<DirEntry>* entries, std::string* error);

}  // namespace mofa
