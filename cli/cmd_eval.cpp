// mofa eval: the paper's metrics for a model or the interpolation baseline on
// clips of a folder (core/eval/evaluate.h; docs/metrics.md). Writes OUT.json,
// and next to it OUT.csv, OUT.md and one OUT-<metric>.png per metric against K.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "args.h"
#include "clip/clip_ops.h"
#include "model/path_rests.h"
#include "commands.h"
#include "model/live.h"
#include "corpus_args.h"
#include "data/corpus.h"
#include "data/split.h"
#include "clip/window.h"
#include "eval/evaluate.h"
#include "eval/interp.h"
#include "eval/report.h"
#include "io/file_io.h"
#include "io/resources.h"
#include "model/generate.h"
#include "model/long_windows.h"
#include "model/motion_encoder.h"

namespace mofa::cli {
namespace {

const char kUsage[] =
    "usage: mofa eval [--model M | --baseline interp] [--data DIR] --json OUT.json [options]\n"
    "  --model M          a .mofa model (default: the shipped one)\n"
    "  --baseline interp  root on the given trajectory, joint rotations SLERPed between keyframes\n"
    "  --data DIR         BVH clips to evaluate on (default: the corpus); --split val|train|all (all)\n"
    "                     picks one side of the training split; --no-cache\n"
    "  --k 1,3,5,7,10     keyframe counts     --samples N (2) per condition   --repeats R (2)\n"
    "  --seed S (0)       --max-windows N (all): that many clips, evenly spread over the sorted list\n"
    "  --match TEXT       only clips whose path holds TEXT (walk, run, dash); FID's reference stays all\n"
    "  --unpaired         trajectory from one clip, keyframe poses from another\n"
    "  --exact-path       impute the trajectory (then Traj.err only measures the keyframes)\n"
    "  --keys-as-conditions  keyframes as conditions only, not imputed (the paper's protocol)\n"
    "  --drawn-path       the path as the editor draws it: points traced off the clip's root every\n"
    "                     --drawn-every S (1) seconds, the editor's spline through them (headings\n"
    "                     marked where the capture turns 45 degrees off it); --drawn-waypoints: the\n"
    "                     points alone (waypoint mode)\n"
    "  --encoder E        FID motion encoder (default assets/models/motion-encoder.mofa)\n"
    "  --threads N (1)    threads sampling windows and candidates side by side (one LibTorch\n"
    "                     thread each)             --steps N (35) sampler steps, --sampler dpmpp|ddim|ddpm\n"
    "  --live             the editor's live setting (model/live.h: 4 DPM-Solver++ steps, and the\n"
    "                     live model, assets/models/mofa-live.mofa, unless --model)\n"
    "  --blend S (2)      seconds over which the motion is blended into imputed values (0: off)\n"
    "  --path-guidance W (1)  classifier-free guidance on the path (GenerateRequest::path_guidance)\n"
    "  --path-fit S (0)   with --exact-path: follow the path above S seconds, the gait's sway kept\n"
    "                     (GenerateRequest::path_fit_seconds; 0: the path imputed on every frame)\n"
    "  --lock-feet        feet held still on contact frames (the model's contacts, or the velocity\n"
    "                     rule's for interp and models without a contact head), as Lock feet does\n"
    "  --frames N (120)   window length, up to 2400: past the model's window (120) the model samples\n"
    "                     overlapping windows, and JS and FS are also given within 10 frames of where\n"
    "                     they meet (seams) and on the rest, for interp too (same frames); only clips\n"
    "                     of at least N frames are evaluated, and FID embeds each sample's middle 120\n"
    "  --min-frames M     evaluate only clips of at least M frames at 20 fps (the clips of a longer\n"
    "                     --frames run, for the same clips at 120)\n"
    "One window per clip: its middle N frames at 20 fps (the whole clip when shorter than 120). FID\n"
    "compares with every 120-frame window (stride 60) of every clip of the split.\n";

bool parse_ks(const std::string& text, std::vector<int>* out) {
  out->clear();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      const int k = std::stoi(item, &used);
      if (used != item.size() || k < 1 || k > 120) return false;
      out->push_back(k);
    } catch (const std::exception&) {
      return false;
    }
  }
  return !out->empty();
}

}  // namespace

int cmd_eval(const Argv& argv) {
  Args args(argv,
            {"model", "baseline", "data", "split", "k", "samples", "repeats", "seed", "max-windows",
             "encoder", "threads", "json", "steps", "blend", "path-guidance", "frames", "min-frames",
             "drawn-every", "path-fit", "match", "sampler"},
            {"unpaired", "exact-path", "keys-as-conditions", "no-cache", "lock-feet", "drawn-path",
             "drawn-waypoints", "live"});
  if (args.help()) return std::printf("%s", kUsage), kExitOk;
  if (!args.ok()) return usage_error(kUsage, args.error());
  if (!args.positional().empty())
    return usage_error(kUsage, "unexpected argument '" + args.positional()[0] + "'");
  if (!args.has("json")) return usage_error(kUsage, "--json OUT.json is required");
  if (args.has("model") && args.has("baseline"))
    return usage_error(kUsage, "--model and --baseline exclude each other");
  if (args.has("baseline") && args.get("baseline") != "interp")
    return usage_error(kUsage, "the only baseline is interp");
  const std::string split = args.get("split", "all");
  if (split != "all" && split != "val" && split != "train")
    return usage_error(kUsage, "--split is val, train or all");
  EvalOptions o;
  long samples = 2, repeats = 2, seed = 0, max_windows = 0, threads = 1, steps = 35, frames = kWindowFrames,
       min_frames = 0;
  double blend = 2.0, guidance = 1.0, drawn_every = 1.0, path_fit = 0.0;
  if (!args.get_double("blend", 2.0, &blend) || !args.get_double("drawn-every", 1.0, &drawn_every) ||
      !args.get_double("path-fit", 0.0, &path_fit) || !args.get_double("path-guidance", 1.0, &guidance) ||
      !args.get_int("samples", 2, &samples) ||
      !args.get_int("repeats", 2, &repeats) || !args.get_int("seed", 0, &seed) ||
      !args.get_int("max-windows", 0, &max_windows) || !args.get_int("threads", 1, &threads) ||
      !args.get_int("steps", 35, &steps) || !args.get_int("frames", kWindowFrames, &frames) ||
      !args.get_int("min-frames", 0, &min_frames))
    return usage_error(kUsage, args.error());
  if (frames < kWindowFrames || frames > kMaxRequestFrames)
    return usage_error(kUsage, "--frames is 120 to 2400");
  if (min_frames < 0 || min_frames > kMaxRequestFrames) return usage_error(kUsage, "--min-frames is 0 to 2400");
  min_frames = std::max(min_frames, frames > kWindowFrames ? frames : 0);
  if (samples < 1 || samples > kMaxCandidates || repeats < 1 || seed < 0 || max_windows < 0 || threads < 1 ||
      steps < 1 || steps > kMaxSamplerSteps || !(blend >= 0 && blend <= 2) ||
      !(guidance >= 0 && guidance <= kMaxPathGuidance) || !(drawn_every >= 0.05 && drawn_every <= 60) ||
      !(path_fit >= 0 && path_fit <= kMaxPathFitSeconds))
    return usage_error(kUsage, "bad option value");
  if (args.has("k") && !parse_ks(args.get("k"), &o.ks))
    return usage_error(kUsage, "--k takes counts like 1,3,5");
  o.samples = static_cast<int>(samples);
  o.repeats = static_cast<int>(repeats);
  o.seed = static_cast<uint64_t>(seed);
  o.unpaired = args.has("unpaired");
  o.exact_path = args.has("exact-path");
  o.keys_as_conditions = args.has("keys-as-conditions");
  if ((args.has("drawn-every") || args.has("drawn-waypoints")) && !args.has("drawn-path"))
    return usage_error(kUsage, "--drawn-every and --drawn-waypoints go with --drawn-path");
  if (args.has("drawn-path")) o.drawn_every_s = static_cast<float>(drawn_every);
  o.drawn_waypoints = args.has("drawn-waypoints");
  o.steps = static_cast<int>(steps);
  o.sampler = args.get("sampler", "dpmpp");
  if (args.has("live")) {
    if (args.has("steps") || args.has("sampler")) return usage_error(kUsage, "--live sets --steps and --sampler");
    o.steps = kLiveSteps, o.sampler = kLiveSampler;
  }
  o.blend_seconds = static_cast<float>(blend);
  o.path_guidance = static_cast<float>(guidance);
  o.path_fit_seconds = static_cast<float>(path_fit);
  const int length = static_cast<int>(frames);
  o.seams = window_seams(length, kWindowFrames, window_stride(kWindowFrames));

  std::string error;
  std::unique_ptr<MotionGenerator> gen;
  // --lock-feet: each clip's feet locked on its contacts (the model's, or
  // the velocity rule's where `contacts` has none for it), keys pinned.
  const bool locking = args.has("lock-feet");
  auto lock = [&](const GenerateRequest& req, const std::vector<std::vector<float>>& contacts,
                  std::vector<Clip>* out, std::string* e) {
    if (!locking) return true;
    for (size_t i = 0; i < out->size(); ++i) {
      Clip locked;
      if (!lock_request_feet((*out)[i], i < contacts.size() ? contacts[i] : std::vector<float>{}, req.keyframes,
                             req.path, req.exact_path, &locked, e))
        return false;
      (*out)[i] = std::move(locked);
    }
    return true;
  };
  EvalMethod method;
  std::string method_name = "interp";
  if (!args.has("baseline")) {
    const std::string path = args.get("model", default_model_path(args.has("live")));
    gen = MotionGenerator::load(path, &error);
    if (!gen) return command_error("eval", error);
    gen->set_workers(static_cast<int>(threads));
    method_name = path;
    method = [&](const GenerateRequest& req, std::vector<Clip>* out, std::string* e) {
      std::vector<std::vector<float>> contacts;
      return gen->generate(req, nullptr, out, e, &contacts) && lock(req, contacts, out, e);
    };
  }

  const std::string encoder_path = args.get("encoder", shipped_encoder_path());
  std::unique_ptr<MotionEncoder> encoder = MotionEncoder::load(encoder_path, &error);
  if (!encoder) {
    if (args.has("encoder")) return command_error("eval", error);
    std::fprintf(stderr, "mofa eval: warning: no FID (%s)\n", error.c_str());
  }

  const CorpusOptions corpus_opts = corpus_options(args, "data");
  Corpus corpus;
  if (!load_corpus(corpus_opts, &corpus, &error, nullptr)) return command_error("eval", error);
  std::vector<size_t> picked;
  for (size_t i = 0; i < corpus.clips.size(); ++i) {
    if (split != "all" && split_name(split_of(corpus.infos[i].path)) != split) continue;
    picked.push_back(i);
  }
  std::sort(picked.begin(), picked.end(),
            [&](size_t a, size_t b) { return corpus.infos[a].path < corpus.infos[b].path; });
  // The evaluated clips: all of the split, or --max-windows of them evenly spread.
  // --match: only clips whose path holds the text (the walks, the runs:
  // averages over the corpus hide locomotion among its standing gestures).
  std::vector<size_t> matching;
  for (size_t i : picked)
    if (corpus.infos[i].path.find(args.get("match", "")) != std::string::npos) matching.push_back(i);
  std::vector<char> evaluated(corpus.clips.size(), 0);
  const size_t count = max_windows > 0 ? std::min(matching.size(), static_cast<size_t>(max_windows)) : matching.size();
  for (size_t i = 0; i < count; ++i) evaluated[matching[i * matching.size() / count]] = 1;
  const Skeleton skeleton = gen ? gen->skeleton() : corpus.clips[picked.empty() ? 0 : picked[0]].skeleton;
  // One window per evaluated clip, its middle; and FID's real side: every
  // window (stride 60) of every clip of the split, not only the evaluated
  // ones, so its covariance is well estimated.
  std::vector<Clip> windows, reference;
  int skipped = 0, too_short = 0;
  for (size_t i : picked) {
    std::string why;
    const bool usable = same_joints(corpus.clips[i].skeleton, skeleton, &why);
    const Clip clip = usable ? resample(corpus.clips[i], kModelFps) : Clip();
    if (!usable || clip.num_frames < 20) {
      skipped += evaluated[i];
      continue;
    }
    const int n = std::min(kWindowFrames, clip.num_frames);
    for (int start = 0; start + n <= clip.num_frames; start += 60)
      reference.push_back(window_clip(clip, start, n));
    if (!evaluated[i]) continue;
    if (clip.num_frames < min_frames) {
      ++too_short;
    } else {
      const int w = length == kWindowFrames ? n : length;
      windows.push_back(window_clip(clip, (clip.num_frames - w) / 2, w));
    }
  }
  corpus = Corpus();
  if (skipped > 0)
    std::fprintf(stderr, "mofa eval: %d clips skipped (under 20 frames or another skeleton)\n", skipped);
  if (too_short > 0)
    std::fprintf(stderr, "mofa eval: %d clips shorter than %ld frames skipped\n", too_short, min_frames);
  if (windows.empty()) return command_error("eval", "no clip of the split has " + std::to_string(length) + " frames");
  if (!gen) {
    method = [&](const GenerateRequest& req, std::vector<Clip>* out, std::string* e) {
      if (!validate_generate_request(req, skeleton, kMaxRequestFrames, e)) return false;
      out->assign(1, interpolate_request(skeleton, req));
      return lock(req, {}, out, e);
    };
  }
  std::printf("mofa eval: %s on %zu windows of %s (%s), K %s, %d samples, %d repeats%s\n",
              method_name.c_str(), windows.size(), corpus_opts.root.c_str(), split.c_str(),
              args.get("k", "1,3,5,7,10").c_str(), o.samples, o.repeats, o.unpaired ? ", unpaired" : "");

  const bool tty = isatty(fileno(stderr));
  const auto t0 = std::chrono::steady_clock::now();
  int last_percent = -1;
  auto progress = [&](int done, int total) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const int percent = 100 * done / total;
    if (tty || percent / 10 != last_percent / 10 || done == total) {
      const int bar = 30 * done / total;
      std::fprintf(stderr, "%seval %d/%d [%s%s] %.0f s, ETA %.0f s%s", tty ? "\r" : "", done, total,
                   std::string(bar, '#').c_str(), std::string(30 - bar, '-').c_str(), s,
                   s / done * (total - done), tty && done < total ? "" : "\n");
      last_percent = percent;
    }
    return true;
  };
  EvalResult result;
  if (!evaluate(windows, reference, method, encoder.get(), o, progress, &result, &error))
    return command_error("eval", error);
  result.method = args.has("baseline") ? "interp" : method_name;
  result.options["blend_seconds"] = o.blend_seconds;
  result.options["path_guidance"] = o.path_guidance;
  result.options["path_fit_seconds"] = o.path_fit_seconds;
  result.options["lock_feet"] = locking;
  result.options["frames"] = length;
  result.options["drawn_every_s"] = o.drawn_every_s;
  result.options["drawn_waypoints"] = o.drawn_waypoints;
  result.options["min_frames"] = min_frames;
  result.options["match"] = args.get("match", "");

  const std::string json_path = args.get("json");
  std::string stem = json_path;
  if (stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".json") == 0) stem.resize(stem.size() - 5);
  const std::vector<EvalResult> one = {result};
  if (!write_file_atomic(json_path, eval_result_json(result).dump(2) + "\n", &error) ||
      !write_file_atomic(stem + ".csv", eval_csv(one), &error) ||
      !write_file_atomic(stem + ".md", eval_markdown(one), &error) || !write_eval_plots(one, stem, &error)) {
    return command_error("eval", error);
  }
  std::printf("%s", eval_markdown(one).c_str());
  std::printf(
      "real capture: FS %.2f cm, stance %.2f, JS %.3f m/s^2, MF %.3f; FID floor %.3f (%d reference windows)\n",
      result.real["fs"], result.real["stance"], result.real["js"], result.real["mf"], result.real_fid_floor,
              result.reference_windows);
  std::printf("wrote %s, %s.csv, %s.md, %s-*.png (%.0f s)\n", json_path.c_str(), stem.c_str(), stem.c_str(),
              stem.c_str(), result.seconds);
  return kExitOk;
}

}  // namespace mofa::cli
