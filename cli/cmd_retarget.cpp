// mofa retarget: a clip played by another skeleton (core/retarget).
#include <chrono>
#include <cstdio>

#include "args.h"
#include "bvh/bvh.h"
#include "commands.h"
#include "export/clip_export.h"
#include "io/file_io.h"
#include "retarget/joint_map.h"
#include "retarget/retarget.h"
#include "rig.h"

namespace mofa::cli {
namespace {

const char kUsage[] =
    "usage: mofa retarget IN.bvh --to RIG --out OUT.bvh|OUT.glb|OUT.gltf [--map M.json] [--write-map M.json]\n"
    "  IN's motion on RIG's skeleton (its hierarchy, names and rest pose; a BVH's\n"
    "  frames are ignored). RIG: a BVH rig, or a character (FBX, glTF, COLLADA)\n"
    "  whose mesh and joint axes a glTF OUT keeps. Each joint's rotation carried\n"
    "  in world space through the two rest poses, unmapped joints spanning the\n"
    "  mapped ones around them or at rest, the hips' height and strides (from\n"
    "  where IN starts) scaled by the rigs' leg lengths. Joints are matched by\n"
    "  name (our rig, CMU, Mixamo, Rigify/Blender .L/.R, Left*/Right*), the spine\n"
    "  by its chain, and names of no known scheme by the rig's shape (the hips\n"
    "  where two legs and the spine meet, limbs the chains below, sides from the\n"
    "  rest pose or a BVH's first frame); --map takes a hand-edited map instead,\n"
    "  --write-map writes the one used ({\"map\": {\"RigJoint\": \"InJoint\" or\n"
    "  null}}). Exit 1 naming the file or what could not be matched (a rig\n"
    "  without hips, spine and legs).\n";

}  // namespace

int cmd_retarget(const Argv& argv) {
  Args args(argv, {"to", "out", "map", "write-map"}, {});
  if (args.help()) return std::printf("%s", kUsage), kExitOk;
  if (!args.ok()) return usage_error(kUsage, args.error());
  if (args.positional().size() != 1) return usage_error(kUsage, "one input clip (.bvh)");
  if (!args.has("to") || !args.has("out")) return usage_error(kUsage, "--to and --out are required");
  Clip in;
  Character rig;
  bool has_body = false;
  std::string error;
  std::vector<Vec3> rig_frame;  // a BVH rig's first frame: its sides where its rest pose does not stand
  if (!load_bvh_clip(args.positional()[0], &in, &error) ||
      !load_rig(args.get("to"), &rig, &has_body, &error, &rig_frame))
    return command_error("retarget", error);
  JointMap map;
  std::vector<std::string> warnings;
  if (args.has("map")) {
    if (!read_joint_map(args.get("map"), in.skeleton, rig.skeleton, &map, &error))
      return command_error("retarget", error);
  } else {
    const std::vector<Vec3> in_frame = first_frame_positions(in);
    if (!auto_joint_map(in.skeleton, rig.skeleton, &map, &warnings, &error, in_frame.empty() ? nullptr : &in_frame,
                        rig_frame.empty() ? nullptr : &rig_frame))
      return command_error("retarget", args.positional()[0] + " -> " + args.get("to") + ": " + error);
  }
  for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (args.has("write-map") &&
      !write_file_atomic(args.get("write-map"), joint_map_json(in.skeleton, rig.skeleton, map), &error))
    return command_error("retarget", error);
  Clip out;
  const auto t0 = std::chrono::steady_clock::now();
  Clip standing;
  if (!retarget_clip(in, rig.skeleton, map, &out, &error, RootPath::kStride,
                     standing_pose(in.skeleton, has_body, &standing)))
    return command_error("retarget", error);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!export_clip(out, args.get("out"), &error, has_body ? &rig : nullptr)) return command_error("retarget", error);
  std::printf("%s: %d frames at %.0f fps on %s (%d of %d joints driven, legs %.1f -> %.1f cm; retargeted in %.1f ms)\n",
              args.get("out").c_str(), out.num_frames, out.fps, args.get("to").c_str(), driven_joints(map), rig.skeleton.num_joints(),
              leg_length(in.skeleton), leg_length(rig.skeleton), ms);
  return kExitOk;
}

}  // namespace mofa::cli
