// The open project: its data, where it lives, and its history. Every edit
// goes through apply(), which records an undo step; edits that share a
// merge key while a gesture is open (a drag) coalesce into one step.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "document/document_data.h"

namespace mofa {

class Document {
 public:
  explicit Document(DocumentData initial = {});

  const DocumentData& data() const { return data_; }
  // Replaces the data as one undoable step called `label`. With a merge key
  // != 0 equal to the previous step's, and that step not sealed, the
  // previous step is extended instead (one undo for a whole drag). False
  // (nothing changes) when `next` breaks a document rule; *error says which.
  bool apply(const std::string& label, DocumentData next, uint64_t merge_key = 0, std::string* error = nullptr);
  // Ends the current gesture: the next edit starts a new step.
  void seal();
  // A drag is under way: its edits merge into the last step until seal().
  bool gesture_open() const { return !sealed_ && !undo_.empty() && undo_.back().merge_key != 0; }
  // Replaces the data without an undo step of its own: what an edit
  // derives later (the live preview's clip) belongs to that edit's step, so
  // undo returns to the state before the edit. False as apply() is.
  bool amend(DocumentData next, std::string* error = nullptr);

  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  std::string undo_label() const { return can_undo() ? undo_.back().label : ""; }
  std::string redo_label() const { return can_redo() ? redo_.back().label : ""; }
  void undo();
  void redo();

  // The project file path; empty for an unsaved document.
  const std::string& path() const { return path_; }
  void set_path(const std::string& p) { path_ = p; }
  // Changed since the last save (undoing back to the saved state is clean).
  bool dirty() const { return revision_ != saved_revision_; }
  void mark_saved() { saved_revision_ = revision_; }
  // Increases with every change of the data, undo and redo included.
  uint64_t change_count() const { return changes_; }

  static constexpr size_t kMaxUndo = 500;

 private:
  struct Step {
    std::string label;
    DocumentData before;
    uint64_t merge_key = 0;
    uint64_t revision_before = 0;  // the revision `before` had
  };
  DocumentData data_;
  std::vector<Step> undo_, redo_;
  bool sealed_ = true;
  std::string path_;
  // Revisions name states: a new edit gets a fresh number, undo returns to
  // the number the earlier state had, so "dirty" is a comparison.
  uint64_t revision_ = 0, next_revision_ = 1, saved_revision_ = 0, changes_ = 0;
};

}  // namespace mofa
