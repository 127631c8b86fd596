#include "rig.h"

#include "bvh/bvh.h"
#include "character/import_character.h"
#include "io/file_io.h"
#include "io/resources.h"
#include "retarget/retarget.h"

namespace mofa::cli {

bool load_rig(const std::string& path, Character* out, bool* has_body, std::string* error,
              std::vector<Vec3>* first_frame) {
  *has_body = lower_extension(path) != ".bvh";
  if (first_frame) first_frame->clear();
  if (*has_body) {
    std::vector<std::string> notes;
    return load_character(path, out, &notes, error);
  }
  Clip rig;
  if (!load_bvh_clip(path, &rig, error)) return false;
  *out = Character{};
  out->skeleton = rig.skeleton;
  if (first_frame) *first_frame = first_frame_positions(rig);
  return true;
}

const Quat* standing_pose(const Skeleton& source, bool has_body, Clip* storage) {
  std::string why;
  if (!has_body || !load_bvh_clip(resource_path("assets/rigs/default.bvh"), storage, &why) ||
      storage->num_frames < 1 || !same_joints(source, storage->skeleton, &why))
    return nullptr;
  return storage->frame_rotations(0);
}

}  // namespace mofa::cli
