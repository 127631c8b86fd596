// mofa bvh check|convert: BVH files from the command line.
#include <cmath>
#include <cstdio>
#include <string>

#include "args.h"
#include "bvh/bvh.h"
#include "clip/clip_ops.h"
#include "commands.h"
#include "io/file_io.h"

namespace mofa::cli {
namespace {

const char kUsage[] =
    "usage: mofa bvh <subcommand> ... (mofa bvh <subcommand> --help for more)\n"
    "  check FILE                  validate FILE; one-line summary, or FILE:LINE: message\n"
    "  convert IN OUT [--fps N] [--canonical] [--order ZXY]\n"
    "                              read IN, optionally resample/canonicalise, write OUT\n";

const char kCheckUsage[] =
    "usage: mofa bvh check FILE\n"
    "  Parses and builds FILE. Valid: prints 'FILE: J joints, F frames, FPS fps, S s'\n"
    "  and exits 0. Invalid: prints 'FILE:LINE: message' on stderr and exits 1.\n";

const char kConvertUsage[] =
    "usage: mofa bvh convert IN OUT [--fps N] [--canonical] [--order ZXY]\n"
    "  Reads IN and writes OUT as BVH (root: 6 channels, other joints: 3).\n"
    "  --fps N       resample to N frames per second (SLERP rotations, LERP root)\n"
    "  --canonical   frame 0 on the ground, root at the x/z origin, facing +Z\n"
    "  --order ABC   Euler order of the written rotation channels (default ZXY)\n"
    "  Exit 0 on success, 1 when IN cannot be read or OUT cannot be written.\n";

int check(const Argv& argv) {
  Args args(argv, {}, {});
  if (args.help()) return std::printf("%s", kCheckUsage), kExitOk;
  if (!args.ok()) return usage_error(kCheckUsage, args.error());
  if (args.positional().size() != 1) return usage_error(kCheckUsage, "bvh check takes exactly one FILE");
  const std::string& path = args.positional()[0];
  Clip clip;
  std::string error;
  if (!load_bvh_clip(path, &clip, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitError;
  }
  std::printf("%s: %d joints, %d frames, %g fps, %.3f s\n", path.c_str(), clip.num_joints(), clip.num_frames, clip.fps,
              clip.duration_s());
  return kExitOk;
}

int convert(const Argv& argv) {
  Args args(argv, {"fps", "order"}, {"canonical"});
  if (args.help()) return std::printf("%s", kConvertUsage), kExitOk;
  if (!args.ok()) return usage_error(kConvertUsage, args.error());
  if (args.positional().size() != 2) return usage_error(kConvertUsage, "bvh convert takes IN and OUT");
  double fps = 0.0;
  if (!args.get_double("fps", 0.0, &fps)) return usage_error(kConvertUsage, args.error());
  // The reader rejects Frame Times outside 1e-6..3600 s, so must the writer.
  if (args.has("fps") && !(std::isfinite(fps) && fps >= 1.0 / 3600.0 && fps <= 1e6))
    return usage_error(kConvertUsage, "--fps must be a positive number of frames per second");
  EulerOrder order;
  if (args.has("order") && !parse_euler_order(args.get("order"), &order))
    return usage_error(kConvertUsage,
                       "--order expects three distinct axes such as ZXY, got '" + args.get("order") + "'");

  const std::string& in = args.positional()[0];
  const std::string& out = args.positional()[1];
  // BVH only: a .glb here used to get BVH text under its name.
  if (lower_extension(out) != ".bvh")
    return usage_error(kConvertUsage, "OUT must be a .bvh file (glTF: mofa retarget IN --to IN --out OUT.glb), got '" +
                                          out + "'");
  Clip clip;
  std::string error;
  if (!load_bvh_clip(in, &clip, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitError;
  }
  if (args.has("fps")) clip = resample(clip, static_cast<float>(fps));
  if (args.has("canonical")) canonicalize(&clip);
  if (!write_bvh_file(out, clip, &error, order)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitError;
  }
  std::printf("%s: %d joints, %d frames, %g fps, %.3f s\n", out.c_str(), clip.num_joints(), clip.num_frames, clip.fps,
              clip.duration_s());
  return kExitOk;
}

}  // namespace

int cmd_bvh(const Argv& argv) {
  if (argv.empty()) return usage_error(kUsage, "bvh needs a subcommand");
  const std::string& sub = argv[0];
  if (sub == "--help" || sub == "-h" || sub == "help") return std::printf("%s", kUsage), kExitOk;
  const Argv rest(argv.begin() + 1, argv.end());
  if (sub == "check") return check(rest);
  if (sub == "convert") return convert(rest);
  return usage_error(kUsage, "unknown bvh subcommand '" + sub + "'");
}

}  // namespace mofa::cli
