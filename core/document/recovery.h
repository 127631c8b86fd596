// Autosave and crash recovery. The editor writes the open document to one
// recovery file every N seconds while it has unsaved changes, and deletes
// it on a clean exit; a recovery file found at start-up means the last
// session ended without saving, and the editor offers to restore it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "document/document_data.h"

namespace mofa {

// $MOFA_STATE_DIR, else $XDG_STATE_HOME/mofa-studio, else
// ~/.local/state/mofa-studio. Created on first write.
std::string state_dir();
std::string recovery_path();

// The last generation's candidates, which the project file does not keep:
// clips and their contact probabilities (DocumentData::generated_contacts),
// one each; the chosen one is the document's `generated`, the same pointer.
struct Candidates {
  std::vector<std::shared_ptr<const Clip>> clips;
  std::vector<std::vector<float>> contacts;
};

struct Recovery {
  DocumentData data;
  Candidates candidates;
  std::string original_path;  // the project it was an unsaved copy of; empty if never saved
  std::string written_at;     // local time, "2026-12-13 14:05:09"
};

bool write_recovery(const DocumentData& data, const Candidates& candidates, const std::string& original_path,
                    std::string* error);
// False when there is no recovery file; *error is set only when there is
// one that cannot be read (it is then left in place for the user).
bool read_recovery(Recovery* out, std::string* error);
void discard_recovery();

}  // namespace mofa
