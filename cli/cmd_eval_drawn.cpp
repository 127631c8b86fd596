// mofa eval-drawn: the model on requests as the editor builds them
// (core/eval/drawn_cases.h): per case, how often a foot stands, how far the
// feet slide, how far the root strays from the drawn path, whether the body
// comes to rest when the path ends; and a raised-hand key from another clip
// held by the right arm alone in the middle of a walk. JSON on the last line.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "args.h"
#include "clip/clip_ops.h"
#include "model/path_rests.h"
#include "commands.h"
#include "model/live.h"
#include "corpus_args.h"
#include "data/corpus.h"
#include "data/split.h"
#include "clip/window.h"
#include "eval/drawn_cases.h"
#include "eval/metrics.h"
#include "io/file_io.h"
#include "io/resources.h"
#include "model/generate.h"
#include "retarget/body_groups.h"

namespace mofa::cli {
namespace {

constexpr const char* kArmCase = "walk + right-arm key";

const char kUsage[] =
    "usage: mofa eval-drawn [--model M] [--seeds N] [--lock-feet] [--path-fit S] [--steps N | --live] [--json OUT]\n"
    "  The editor's requests: a click a second along a straight line (0.6, 1.0, 1.5 m/s), a curve,\n"
    "  a right angle, a zig-zag, a tight circle, a strafe, backwards, a run, each 5 s then 2 s of\n"
    "  standing; and a 1.0 m/s walk with a right-arm key (the middle of the corpus' first validation\n"
    "  raise-up-right-hand clip) at frame 50. N seeds each (3). Stance is over the moving frames;\n"
    "  'still' counts the final frames in which both feet move under 1 cm a frame.\n"
    "  --path-fit S: GenerateRequest::path_fit_seconds (default: the request's default)\n"
    "  --steps N: sampler steps (35); --live: the editor's live setting (model/live.h; the\n"
    "  live model unless --model)\n";

double degrees_between(const Quat& a, const Quat& b) {
  const float d = std::min(1.0f, std::fabs(glm::dot(glm::normalize(a), glm::normalize(b))));
  return 2.0 * std::acos(d) * 180.0 / 3.14159265358979;
}

// The middle pose of the first validation clip whose path holds `name`.
bool gesture_pose(const Skeleton& rig, const std::string& name, Keyframe* out, std::string* error) {
  Corpus corpus;
  CorpusOptions o;
  o.root = default_corpus_root();
  o.cache_path = default_cache_path(o.root);
  if (!load_corpus(o, &corpus, error, nullptr)) return false;
  for (size_t i = 0; i < corpus.clips.size(); ++i) {
    if (split_of(corpus.infos[i].path) != Split::kVal || corpus.infos[i].path.find(name) == std::string::npos)
      continue;
    std::string why;
    if (!same_joints(corpus.clips[i].skeleton, rig, &why)) continue;
    const Clip c = resample(corpus.clips[i], 20.0f);
    *out = keyframe_from_clip(c, c.num_frames / 2);
    return true;
  }
  *error = "no validation clip named *" + name + "* in " + o.root;
  return false;
}

}  // namespace

int cmd_eval_drawn(const Argv& argv) {
  Args args(argv, {"model", "seeds", "path-fit", "json", "steps"}, {"lock-feet", "live"});
  if (args.help()) return std::printf("%s", kUsage), kExitOk;
  long seeds = 3, steps = GenerateRequest{}.steps;
  double fit = GenerateRequest{}.path_fit_seconds;
  if (!args.ok() || !args.get_int("seeds", 3, &seeds) || !args.get_double("path-fit", fit, &fit) ||
      !args.get_int("steps", steps, &steps))
    return usage_error(kUsage, args.error());
  if (!args.positional().empty() || seeds < 1 || seeds > 100 || !(fit >= 0 && fit <= kMaxPathFitSeconds) ||
      steps < 1 || steps > kMaxSamplerSteps || (args.has("live") && args.has("steps")))
    return usage_error(kUsage, "bad arguments");
  const bool live = args.has("live");
  std::string error;
  const std::string model = args.get("model", default_model_path(live));
  const std::unique_ptr<MotionGenerator> gen = MotionGenerator::load(model, &error);
  if (!gen) return command_error("eval-drawn", error);
  const bool locking = args.has("lock-feet");

  std::vector<DrawnCase> cases = drawn_cases();
  Keyframe arm;
  bool have_arm = gen->config().key_joints;
  if (!have_arm) std::fprintf(stderr, "mofa eval-drawn: no arm key: the model takes whole-pose keys only\n");
  if (have_arm && !(have_arm = gesture_pose(gen->skeleton(), "raise-up-right-hand", &arm, &error)))
    std::fprintf(stderr, "mofa eval-drawn: no arm key: %s\n", error.c_str());
  arm.frame = 50;
  arm.has_root = false;
  arm.joints = body_group_joints(gen->skeleton(), BodyGroup::kRightArm);
  if (have_arm) {
    DrawnCase c = cases[1];  // straight 1.0 m/s
    c.name = kArmCase;
    cases.push_back(c);
  }

  nlohmann::json rows = nlohmann::json::array();
  std::printf(
      "| case | stance | FS (cm) | JS (m/s^2) | path err (cm) | still at end (frames) | key (deg) |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const DrawnCase& c : cases) {
    const bool keyed = c.name == kArmCase;
    double stance = 0, fs = 0, js = 0, path_err = 0, still = 0, key_deg = 0;
    for (long s = 1; s <= seeds; ++s) {
      GenerateRequest r = drawn_request(c);
      r.seed = static_cast<uint64_t>(s);
      r.path_fit_seconds = static_cast<float>(fit);
      r.steps = static_cast<int>(steps);
      if (live) make_live(&r);
      if (keyed) r.keyframes = {arm};
      std::vector<Clip> clips;
      std::vector<std::vector<float>> contacts;
      if (!gen->generate(r, nullptr, &clips, &error, &contacts))
        return command_error("eval-drawn", c.name + ": " + error);
      Clip clip = clips[0];
      if (locking && !lock_request_feet(clips[0], contacts[0], r.keyframes, r.path, r.exact_path, &clip, &error))
        return command_error("eval-drawn", c.name + ": " + error);
      const Positions all(clip);
      const Positions moving(window_clip(clip, 0, c.moving + 1));
      stance += stance_share(moving);
      fs += foot_sliding_cm(moving);
      js += joint_smoothness(all);
      path_err += path_error_cm(clip, r.path);
      still += still_frames_at_end(all);
      if (keyed) {
        double worst = 0;
        for (int j : arm.joints)
          worst =
              std::max(worst, degrees_between(clip.frame_rotations(arm.frame)[j], arm.local_rotations[j]));
        key_deg += worst;
      }
    }
    const double n = static_cast<double>(seeds);
    nlohmann::json row = {{"case", c.name},        {"walk", c.walk}, {"stance", stance / n},
                          {"fs", fs / n},          {"js", js / n},   {"path_err", path_err / n},
                          {"still_end", still / n}};
    if (keyed) row["key_deg"] = key_deg / n;
    std::printf("| %s | %.2f | %.2f | %.2f | %.1f | %.1f | %s |\n", c.name.c_str(), stance / n, fs / n,
                js / n, path_err / n, still / n,
                keyed ? std::to_string(key_deg / n).substr(0, 5).c_str() : "");
    rows.push_back(row);
  }
  const nlohmann::json out = {
      {"model", model}, {"seeds", seeds}, {"lock_feet", locking}, {"path_fit_seconds", fit},
      {"steps", live ? kLiveSteps : steps}, {"live", live}, {"cases", rows}};
  if (args.has("json")) {
    if (!write_file_atomic(args.get("json"), out.dump(2) + "\n", &error))
      return command_error("eval-drawn", error);
  }
  std::printf("%s\n", out.dump().c_str());
  return kExitOk;
}

}  // namespace mofa::cli
