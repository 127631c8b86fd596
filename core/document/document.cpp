#include "document/document.h"

#include <utility>

namespace mofa {

Document::Document(DocumentData initial) : data_(std::move(initial)) {}

bool Document::apply(const std::string& label, DocumentData next, uint64_t merge_key, std::string* error) {
  std::string why;
  if (!validate_document(next, &why)) {
    if (error) *error = label + ": " + why;
    return false;
  }
  const bool merge = merge_key != 0 && !sealed_ && !undo_.empty() && undo_.back().merge_key == merge_key;
  if (!merge) {
    undo_.push_back({label, std::move(data_), merge_key, revision_});
    if (undo_.size() > kMaxUndo) undo_.erase(undo_.begin());
  }
  data_ = std::move(next);
  redo_.clear();
  revision_ = next_revision_++;
  ++changes_;
  sealed_ = merge_key == 0;
  return true;
}

void Document::seal() { sealed_ = true; }

bool Document::amend(DocumentData next, std::string* error) {
  std::string why;
  if (!validate_document(next, &why)) {
    if (error) *error = why;
    return false;
  }
  data_ = std::move(next);
  revision_ = next_revision_++;
  ++changes_;
  return true;
}

void Document::undo() {
  if (undo_.empty()) return;
  Step s = std::move(undo_.back());
  undo_.pop_back();
  redo_.push_back({s.label, std::move(data_), s.merge_key, revision_});
  data_ = std::move(s.before);
  revision_ = s.revision_before;
  ++changes_;
  sealed_ = true;
}

void Document::redo() {
  if (redo_.empty()) return;
  Step s = std::move(redo_.back());
  redo_.pop_back();
  undo_.push_back({s.label, std::move(data_), s.merge_key, revision_});
  data_ = std::move(s.before);
  revision_ = s.revision_before;
  ++changes_;
  sealed_ = true;
}

}  // namespace mofa
