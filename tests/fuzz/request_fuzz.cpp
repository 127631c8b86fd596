// libFuzzer target for the keyframe request reader (model/request_file.h),
// against the default rig: any bytes give a request that validates or an
// error that names the file; never a crash, hang or huge allocation.
#include <cmath>

#include "bvh/bvh.h"
#include "fuzz_file.h"
#include "model/request_file.h"

using mofa_fuzz::check_at;

namespace {

mofa::Skeleton g_rig;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  mofa::Clip rig;
  std::string error;
  check(mofa::load_bvh_clip(MOFA_SOURCE_DIR "/assets/rigs/default.bvh", &rig, &error));
  g_rig = rig.skeleton;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = mofa_fuzz::write_input(data, size, ".json");
  mofa::GenerateRequest r;
  std::string error;
  if (mofa::read_request_file(path, g_rig, &r, &error)) {
    for (const mofa::Keyframe& k : r.keyframes) {
      check(k.local_rotations.size() == static_cast<size_t>(g_rig.num_joints()));
      for (const mofa::Quat& q : k.local_rotations) check(std::isfinite(q.w + q.x + q.y + q.z));
      check(std::isfinite(k.root_position.x + k.root_position.y + k.root_position.z));
    }
    for (const mofa::PathPoint& p : r.path) check(std::isfinite(p.x + p.z + p.y + p.heading));
  } else {
    mofa_fuzz::check_error(error, path);
  }
  return 0;
}
