// mofa sample: one clip from the model, from a keyframe request file or
// re-created from a BVH clip's trajectory and a few of its poses.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "args.h"
#include "bvh/bvh.h"
#include "clip/clip_ops.h"
#include "model/path_rests.h"
#include "commands.h"
#include "model/live.h"
#include "clip/window.h"
#include "export/clip_export.h"
#include "model/request_file.h"
#include "io/resources.h"
#include "model/generate.h"
#include "retarget/retarget.h"
#include "rig.h"

namespace mofa::cli {
namespace {

const char kUsage[] =
    "usage: mofa sample [--model M] (--keys FILE.json | --from-bvh CLIP [--keys K | --key-every S])\n"
    "                   [--frames N] [--steps S] [--sampler dpmpp|ddim|ddpm | --live] [--seed X]\n"
    "                   [--no-exact | --path-fit S] [--lock-feet] [--rig RIG.bvh|.fbx|.glb]\n"
    "                   --out OUT.bvh|OUT.glb|OUT.gltf\n"
    "  Generates one clip at 20 fps and writes it as BVH or glTF (by the extension). Same inputs and seed, "
    "same bytes.\n"
    "  --model M       a .mofa file (default: the shipped model, assets/models/mofa-cpu.mofa)\n"
    "  --keys FILE     a keyframe request (docs/file-formats.md, \"Keyframe request (.json)\");\n"
    "                  --frames/--steps/--sampler/--seed override its fields\n"
    "  --from-bvh CLIP take the root trajectory (x, y, z, heading on every frame) and K\n"
    "                  evenly spread keyframe poses (--keys K, default 5; both ends included;\n"
    "                  K = 1 is the middle frame, K = 0 none) from CLIP, resampled to 20 fps;\n"
    "                  its first N frames (--frames, default all of it up to 2400) on the ground\n"
    "                  at the origin, facing +Z; --key-every S: a key every S seconds instead\n"
    "  --frames N      up to 2400 (2 min); past the model's window (120) the clip is sampled as\n"
    "                  overlapping windows denoised together\n"
    "  --steps S       sampler steps (default 35)   --sampler NAME (default dpmpp)\n"
    "  --live          the editor's live setting (model/live.h: 4 DPM-Solver++ steps, and the\n"
    "                  live model, assets/models/mofa-live.mofa, unless --model)\n"
    "  --seed X        noise seed (default 1)       --no-exact  keyframes and path as conditions only\n"
    "  --path-fit S    follow the path above S seconds, the model's own sway kept (the request's\n"
    "                  path_fit_seconds, default 0.5; 0: the path imputed on every frame)\n"
    "  --lock-feet     hold each foot still while the model says it is in contact (two-bone IK;\n"
    "                  a model without a contact head: the velocity rule's contacts)\n"
    "  --rig RIG       write the clip on RIG (a BVH rig, or an FBX/glTF character: the glTF\n"
    "                  then carries its mesh and joint axes; mofa retarget); a --from-bvh CLIP of\n"
    "                  another skeleton than the model's is retargeted onto the model's first\n"
    "  Exit 0 on success, 1 when a file cannot be read or written or the model fails,\n"
    "  2 for a wrong command line.\n";

}  // namespace

int cmd_sample(const Argv& argv) {
  Args args(argv,
            {"model", "keys", "key-every", "from-bvh", "frames", "steps", "sampler", "seed", "out", "rig", "path-fit"},
            {"no-exact", "lock-feet", "live"});
  if (args.help()) return std::printf("%s", kUsage), kExitOk;
  if (!args.ok()) return usage_error(kUsage, args.error());
  if (!args.positional().empty())
    return usage_error(kUsage, "unexpected argument '" + args.positional()[0] + "'");
  const bool from_bvh = args.has("from-bvh");
  if (!from_bvh && !args.has("keys")) return usage_error(kUsage, "give --keys FILE.json or --from-bvh CLIP");
  if (!args.has("out")) return usage_error(kUsage, "--out OUT.bvh|.glb|.gltf is required");
  long frames = 0, steps = 0, keys = 5;
  if (!args.get_int("frames", 0, &frames) || !args.get_int("steps", 35, &steps))
    return usage_error(kUsage, args.error());
  if (from_bvh && !args.get_int("keys", 5, &keys))
    return usage_error(kUsage, "with --from-bvh, --keys is a count");
  if (args.has("frames") && frames < 1) return usage_error(kUsage, "--frames must be at least 1");
  if (args.has("steps") && steps < 1) return usage_error(kUsage, "--steps must be at least 1");
  if (keys < 0) return usage_error(kUsage, "--keys must be 0 or more");
  double key_every = 0.0;
  if (args.has("key-every")) {
    if (!from_bvh) return usage_error(kUsage, "--key-every goes with --from-bvh");
    if (args.has("keys")) return usage_error(kUsage, "give --keys K or --key-every S, not both");
    if (!args.get_double("key-every", 0.0, &key_every) || !(key_every > 0.0))
      return usage_error(kUsage, "--key-every expects seconds above 0");
  }
  uint64_t seed = 0;
  if (args.has("seed")) {
    const std::string s = args.get("seed");
    size_t used = 0;
    try {
      if (s.empty() || s[0] == '-') throw std::invalid_argument(s);
      seed = std::stoull(s, &used, 10);
    } catch (const std::exception&) {
      used = std::string::npos;
    }
    if (used != s.size())
      return usage_error(kUsage, "--seed expects a non-negative integer, got '" + s + "'");
  }

  const std::string model_path = args.get("model", default_model_path(args.has("live")));
  if (!args.has("model") && !std::ifstream(model_path)) {
    return command_error("sample",
                         "no model at " + model_path + " (train one with mofa train or pass --model)");
  }
  std::string error;
  const std::unique_ptr<MotionGenerator> gen = MotionGenerator::load(model_path, &error);
  if (!gen) return command_error("sample", error);
  gen->set_workers(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));

  GenerateRequest request;
  std::string source;  // what request errors are about
  if (from_bvh) {
    source = args.get("from-bvh");
    Clip clip;
    if (!load_bvh_clip(source, &clip, &error)) return command_error("sample", error);
    std::string why;
    if (!same_joints(clip.skeleton, gen->skeleton(), &why)) {  // another skeleton: onto the model's
      Clip on_rig;
      int driven = 0;
      std::vector<std::string> warnings;
      if (!retarget_by_names(clip, gen->skeleton(), &on_rig, &driven, &warnings, &error))
        return command_error("sample", source + ": " + why + ", and " + error);
      std::fprintf(stderr, "%s: %d joints retargeted onto the model's %d (%d driven)\n", source.c_str(),
                   clip.num_joints(), gen->skeleton().num_joints(), driven);
      clip = std::move(on_rig);
    }
    clip = resample(clip, kModelFps);
    const int n =
        args.has("frames") ? static_cast<int>(frames) : std::min(gen->max_frames(), clip.num_frames);
    if (n < 1 || n > clip.num_frames) {
      return command_error("sample", source + ": " + std::to_string(clip.num_frames) +
                                         " frames at 20 fps, --frames asks for " + std::to_string(n));
    }
    // Both ends and every S seconds between, spread evenly.
    if (key_every > 0.0) keys = std::lround((n - 1) / (key_every * kModelFps)) + 1;
    if (keys > n) {
      return command_error("sample", source + ": --keys " + std::to_string(keys) + " is more than its " +
                                         std::to_string(n) + " frames");
    }
    request = request_from_clip(window_clip(clip, 0, n), static_cast<int>(keys));
  } else {
    source = args.get("keys");
    if (!read_request_file(source, gen->skeleton(), &request, &error)) return command_error("sample", error);
    if (args.has("frames")) request.frames = static_cast<int>(frames);
  }
  if (args.has("live")) {
    if (args.has("steps") || args.has("sampler")) return usage_error(kUsage, "--live sets --steps and --sampler");
    make_live(&request);
  }
  if (args.has("steps")) request.steps = static_cast<int>(steps);
  if (args.has("sampler")) request.sampler = args.get("sampler");
  if (args.has("seed")) request.seed = seed;
  if (args.has("no-exact")) request.exact_keyframes = request.exact_path = false;
  if (args.has("path-fit")) {
    double fit = 0.0;
    if (args.has("no-exact") || !args.get_double("path-fit", 0.0, &fit))
      return usage_error(kUsage, args.has("no-exact") ? "--path-fit needs the path exact (no --no-exact)" : args.error());
    request.path_fit_seconds = static_cast<float>(fit);  // validate() names a value out of range
  }
  request.candidates = 1;
  if (!gen->validate(request, &error)) return command_error("sample", source + ": " + error);

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Clip> clips;
  std::vector<std::vector<float>> contacts;
  if (!gen->generate(request, nullptr, &clips, &error, &contacts)) return command_error("sample", error);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (args.has("lock-feet")) {
    Clip locked;
    if (!lock_request_feet(clips[0], contacts[0], request.keyframes, request.path, request.exact_path, &locked, &error))
      return command_error("sample", "--lock-feet: " + error);
    clips[0] = std::move(locked);
  }
  Character rig;  // written on the user's rig or character: its skeleton, and in glTF its axes and mesh
  bool has_body = false;
  if (args.has("rig")) {
    Clip on_rig;
    if (!load_rig(args.get("rig"), &rig, &has_body, &error)) return command_error("sample", error);
    Clip standing;
    if (!retarget_by_names(clips[0], rig.skeleton, &on_rig, nullptr, nullptr, &error, RootPath::kStride,
                           standing_pose(clips[0].skeleton, has_body, &standing)))
      return command_error("sample", args.get("rig") + ": " + error);
    clips[0] = std::move(on_rig);
  }
  const std::string out = args.get("out");
  if (!export_clip(clips[0], out, &error, has_body ? &rig : nullptr)) return command_error("sample", error);
  std::printf("%s: %d joints, %d frames, %g fps, %.3f s (%s, %d steps, seed %llu, %zu keyframes, %.2f s)\n",
              out.c_str(), clips[0].num_joints(), clips[0].num_frames, clips[0].fps, clips[0].duration_s(),
              request.sampler.c_str(), request.steps, static_cast<unsigned long long>(request.seed),
              request.keyframes.size(), seconds);
  return kExitOk;
}

}  // namespace mofa::cli
