// Identifiers of the actions that may wait on a "save changes?" answer and
// of the path dialogs; private to the editor's App sources.
#pragma once

namespace mofa {

enum : int { kActionNone = 0, kActionNew, kActionOpen, kActionOpenPath, kActionQuit };
enum : int { kDialogNone = 0, kDialogOpen, kDialogSaveAs, kDialogImport, kDialogExport, kDialogCharacter };

}  // namespace mofa
