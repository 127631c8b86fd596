#include "rig.h"

#include "bvh/bvh.h"
#include "character/import_character.h"
#include "io/file_io.h"

namespace mofa::cli {

bool load_rig(const std::string& path, Character* out, bool* has_body, std::string* error) {
  *has_body = lower_extension(path) != ".bvh";
  if (*has_body) {
    std::vector<std::string> notes;
    return load_character(path, out, &notes, error);
  }
  Clip rig;
  if (!load_bvh_clip(path, &rig, error)) return false;
  *out = Character{};
  out->skeleton = rig.skeleton;
  return true;
}

}  // namespace mofa::cli
