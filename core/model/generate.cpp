// MotionGenerator: a request -> conditions (generate_conditions.h) -> the
// sampler over MofaModel's m2, window by window in each window's own frame
// (long_denoiser.h) -> denormalised feature rows -> clips.
//
// Candidates are the batch dimension of one sampler call with one seed:
// the batch's noise is one draw, so candidate i differs from candidate j and
// the whole set is a function of (request, seed).
#include "model/generate.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include "clip/heading.h"
#include "clip/representation.h"
#include "diffusion/sampler.h"
#include "diffusion/schedule.h"
#include "model/generate_conditions.h"
#include "model/long_denoiser.h"
#include "model/path_fit.h"
#include "model/stand.h"
#include "model/trained_model.h"

namespace mofa {
namespace {

bool fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

// (rows...) float32 tensor copied from a host vector.
torch::Tensor tensor_of(const std::vector<float>& v, torch::IntArrayRef shape) {
  return torch::from_blob(const_cast<float*>(v.data()), shape, torch::kFloat32).clone();
}

// Lets the motion arrive at imputed values without a jolt, as
// inertialization does. The model's prediction at a known frame g is no
// guide: a key is a condition at its own frame only, so the network's
// output there copies the key while its neighbours lead elsewhere. What
// each side of g was doing is: its extrapolation to g from the two unknown
// frames next to it. That side is moved by the gap between the known value
// and the extrapolation, in a share w(n) = (1 + cos(pi n / (r + 1))) / 2 at
// n frames from g, flat at g (so the side keeps its own velocity there) and
// 0 from r + 1 on, where r is `radius` or, when the next known frame on
// that side is nearer, one less than the distance to it: an offset must be
// gone, value and slope, by the time the motion reaches the next known
// value, or it jumps there. The heading turns by a share of its gap angle
// (blending cos and sin can pass through 0 and spin the body); every other
// channel moves by a share of its difference. rows, predicted (T x C raw),
// mask (T x C).
class KnownBlend {
 public:
  KnownBlend(const float* predicted, const float* mask, int T, int joints, int radius, float* rows)
      : p_(predicted),
        mask_(mask),
        T_(T),
        C_(motion_feature_size(joints)),
        J_(joints),
        radius_(radius),
        rows_(rows) {}

  void run() {
    std::vector<float> out(rows_, rows_ + static_cast<size_t>(T_) * C_);
    // Scalars: each rot6 number (decoding re-orthonormalises; measured a
    // little better than turning each joint by a share of its gap rotation:
    // FID 6.26 against 6.89 at K = 10, section 8 of docs/results.md), the
    // root's position and the heading rate.
    const int t = trajectory_offset(J_);
    std::vector<int> scalars;
    for (int c = 0; c < t; ++c) scalars.push_back(c);
    for (int k : {kTrajRootX, kTrajRootY, kTrajRootZ, kTrajHeadingRate}) scalars.push_back(t + k);
    for (int c0 : scalars) {
      blend(c0, &out, [&](int f, int c, float wl, int gl, float wr, int gr) {
        float v = at(p_, f, c);
        if (gl >= 0) v += wl * (at(rows_, gl, c) - reach(gl, +1, c));
        if (gr >= 0) v += wr * (at(rows_, gr, c) - reach(gr, -1, c));
        out[static_cast<size_t>(f) * C_ + c] = v;
      });
    }
    blend(t + kTrajHeadingCos, &out, [&](int f, int c, float wl, int gl, float wr, int gr) {
      auto angle = [&](const float* x, int g) { return std::atan2(at(x, g, c + 1), at(x, g, c)); };
      auto gap = [&](int g, int s) {
        const float a = angle(p_, g + s);
        const float ahead = known(g + 2 * s, c) ? a : a + wrap_angle(a - angle(p_, g + 2 * s));
        return wrap_angle(angle(rows_, g) - ahead);
      };
      float turn = 0.0f;
      if (gl >= 0) turn += wl * gap(gl, +1);
      if (gr >= 0) turn += wr * gap(gr, -1);
      const float cs = std::cos(turn), sn = std::sin(turn), x = at(p_, f, c), y = at(p_, f, c + 1);
      out[static_cast<size_t>(f) * C_ + c] = cs * x - sn * y;  // (cos h, sin h) turned by `turn`
      out[static_cast<size_t>(f) * C_ + c + 1] = sn * x + cs * y;
    });
    std::copy(out.begin(), out.end(), rows_);
  }

 private:
  float at(const float* x, int f, int c) const { return x[static_cast<size_t>(f) * C_ + c]; }
  bool known(int f, int c) const {
    return f < 0 || f >= T_ || mask_[static_cast<size_t>(f) * C_ + c] != 0.0f;
  }
  float w(int n, int r) const { return n > r ? 0.0f : 0.5f * (1.0f + std::cos(3.14159265f * n / (r + 1))); }
  // Side s's value at known frame g, linearly extrapolated from its two
  // frames next to g (one when the second is known too).
  float reach(int g, int s, int c) const {
    return known(g + 2 * s, c) ? at(p_, g + s, c) : 2.0f * at(p_, g + s, c) - at(p_, g + 2 * s, c);
  }
  // For every unknown frame of channel c: apply(frame, c, left share, left
  // known frame or -1, right share, right known frame or -1).
  template <class Apply>
  void blend(int c, std::vector<float>* out, const Apply& apply) {
    // Distances to the nearest known frames (or past the ends), in two
    // passes: a long clip with one key would be quadratic searched per frame.
    std::vector<int> left(T_), right(T_);
    for (int f = 0, last = -1; f < T_; ++f) {
      left[f] = f - last;
      if (known(f, c)) last = f;
    }
    for (int f = T_ - 1, next = T_; f >= 0; --f) {
      right[f] = next - f;
      if (known(f, c)) next = f;
    }
    for (int f = 0; f < T_; ++f) {
      if (known(f, c)) continue;
      const bool has_left = f - left[f] >= 0, has_right = f + right[f] < T_;
      if (!has_left && !has_right) continue;
      const int between = left[f] + right[f];  // from one known frame to the next
      const float wl = has_left ? w(left[f], has_right ? std::min(radius_, between - 1) : radius_) : 0.0f;
      const float wr = has_right ? w(right[f], has_left ? std::min(radius_, between - 1) : radius_) : 0.0f;
      if (wl == 0.0f && wr == 0.0f) continue;
      apply(f, c, wl, has_left && wl > 0.0f ? f - left[f] : -1, wr, has_right && wr > 0.0f ? f + right[f] : -1);
    }
  }

  const float* p_;
  const float* mask_;
  int T_, C_, J_, radius_;
  float* rows_;
};

}  // namespace

struct MotionGenerator::Impl {
  TrainedModel m;
  Schedule schedule;
  torch::Tensor mean, std;  // (C) feature statistics
  int workers = 1;
  Impl(TrainedModel&& model) : m(std::move(model)), schedule(m.diffusion_steps) {}
};

MotionGenerator::MotionGenerator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MotionGenerator::~MotionGenerator() = default;

std::unique_ptr<MotionGenerator> MotionGenerator::load(const std::string& path, std::string* error) {
  TrainedModel m;
  if (!load_trained_model(path, &m, error)) return nullptr;
  return create(std::move(m), error);
}

std::unique_ptr<MotionGenerator> MotionGenerator::create(TrainedModel&& model, std::string* error) {
  const size_t C = static_cast<size_t>(model.config.motion_channels());
  std::string why;
  if (!model.model) {
    why = "no network";
  } else if (model.stats.mean.size() != C || model.stats.std.size() != C) {
    why = "statistics have " + std::to_string(model.stats.mean.size()) + " channels, the model " +
          std::to_string(C);
  } else if (model.skeleton.num_joints() != model.config.joints) {
    why = "the skeleton has " + std::to_string(model.skeleton.num_joints()) + " joints, the model " +
          std::to_string(model.config.joints);
  }
  if (!why.empty()) {
    fail(error, "MotionGenerator: " + why);
    return nullptr;
  }
  auto impl = std::make_unique<Impl>(std::move(model));
  impl->m.model->eval();
  impl->mean = tensor_of(impl->m.stats.mean, {static_cast<int64_t>(C)});  // (C)
  impl->std = tensor_of(impl->m.stats.std, {static_cast<int64_t>(C)});    // (C)
  return std::unique_ptr<MotionGenerator>(new MotionGenerator(std::move(impl)));
}

const Skeleton& MotionGenerator::skeleton() const { return impl_->m.skeleton; }
const ModelConfig& MotionGenerator::config() const { return impl_->m.config; }
int MotionGenerator::max_frames() const { return kMaxRequestFrames; }
int MotionGenerator::window_frames() const { return impl_->m.config.max_frames; }
void MotionGenerator::set_workers(int workers) { impl_->workers = std::max(1, workers); }
int MotionGenerator::workers() const { return impl_->workers; }

bool MotionGenerator::validate(const GenerateRequest& request, std::string* error) const {
  if (!validate_generate_request(request, impl_->m.skeleton, max_frames(), error)) return false;
  if (impl_->m.config.key_joints) return true;
  for (size_t i = 0; i < request.keyframes.size(); ++i) {
    if (!request.keyframes[i].joints.empty()) {
      return fail(error, "keyframes[" + std::to_string(i) +
                             "].joints: this model takes whole-pose keys only (it was trained without partial "
                             "keys); key every joint or use a newer model");
    }
  }
  return true;
}

bool MotionGenerator::generate(const GenerateRequest& request, const GenerateProgress& progress,
                               std::vector<Clip>* out, std::string* error,
                               std::vector<std::vector<float>>* contacts) const {
  if (!validate(request, error)) return false;
  const Impl& im = *impl_;
  const int J = im.m.config.joints;
  const int64_t B = request.candidates, T = request.frames;
  const int64_t local = local_feature_size(J), C = motion_feature_size(J);
  const GenerateConditions g = build_generate_conditions(request, im.m.skeleton, im.m.stats);
  const std::unique_ptr<Sampler> sampler = make_sampler(request.sampler, im.schedule);
  const bool standing = !g.stand.empty();
  int rate_channel = 0;
  const std::vector<int> held = standing ? stand_channels(im.m.skeleton, &rate_channel) : std::vector<int>();

  std::vector<float> rows;       // B x T x C, denormalised
  std::vector<float> predicted;  // the same, the model's last x0 prediction before imputation
  std::vector<float> contact;    // B x T x F probabilities; empty without a contact head
  try {
    // Thread-local and stricter than NoGradGuard: no autograd bookkeeping at
    // all, which is measurably cheaper for a forward pass of small ops.
    c10::InferenceMode inference;
    const torch::Tensor keys = tensor_of(g.keys, {1, T, local});                          // (1,T,6J)
    const torch::Tensor key_mask = tensor_of(g.key_mask, {1, T});                         // (1,T)
    const torch::Tensor traj = tensor_of(g.traj, {1, T, kTrajectorySize});                // (1,T,6) raw
    const torch::Tensor traj_mask = tensor_of(g.traj_mask, {1, T, kTrajectorySize});      // (1,T,6)
    const torch::Tensor known = tensor_of(g.known, {1, T, C});                            // (1,T,C)
    const torch::Tensor known_mask = tensor_of(g.known_mask, {1, T, C});                  // (1,T,C)
    MofaModel model = im.m.model;  // a handle: shares the (read-only) weights
    LongConditions lc;
    lc.keys = keys;
    lc.key_mask = key_mask;
    if (im.m.config.key_joints) lc.key_joints = tensor_of(g.key_joints, {1, T, J});  // (1,T,J)
    lc.traj = traj;
    lc.traj_mask = traj_mask;
    lc.known = tensor_of(g.known_raw, {1, T, C});
    lc.known_mask = known_mask;
    LongDenoiser windows(model, im.schedule, im.mean, im.std, window_frames(), lc, im.workers,
                         request.path_guidance);
    const float fit_frames = request.path_fit_seconds * kModelFps;
    const bool fitting = g.fit.any();
    // The path's slow part onto the root of every x0 the sampler sees, and
    // the lower body held where the body stands.
    auto shape = [&](const torch::Tensor& raw) {  // (B,T,C) raw -> (B,T,C) raw
      torch::Tensor r = raw.contiguous().clone();
      float* p = r.data_ptr<float>();
      for (int64_t b = 0; b < r.size(0); ++b) {
        float* rows_b = p + b * T * C;
        if (fitting)
          fit_root_to_path(rows_b, static_cast<int>(T), static_cast<int>(C), static_cast<int>(local), g.fit,
                           fit_frames, kPathCorridorCm);
        if (standing)
          hold_stand(rows_b, static_cast<int>(T), static_cast<int>(C), g.stand, held, rate_channel,
                     g.known_raw.data(), g.known_mask.data());
      }
      return r;
    };
    torch::Tensor shaped;  // (B,T,C) raw: the last step's x0, shaped, when fitting or standing
    const Denoiser denoiser = [&](const torch::Tensor& x_t, const torch::Tensor& t) {
      const torch::Tensor x0 = windows(x_t, t);  // (B,T,C) normalised
      if (!fitting && !standing) return x0;
      shaped = shape(windows.last_raw());  // the raw x0 the windows blended, not x0 denormalised again
      return (shaped - im.mean) / im.std;
    };

    SampleOptions options;
    options.steps = request.steps;
    options.seed = request.seed;
    if (g.any_known) {
      options.known = &known;
      options.known_mask = &known_mask;
    }
    options.on_step = [&](int step, int steps) { return !progress || progress(step, steps); };
    torch::Tensor x0 = sampler->sample(denoiser, {B, T, C}, options);  // (B,T,C) normalised
    if (!x0.defined()) return fail(error, "cancelled");
    x0 = (x0 * im.std + im.mean).contiguous();  // (B,T,C) raw features
    rows.assign(x0.data_ptr<float>(), x0.data_ptr<float>() + x0.numel());
    if (windows.last_contact().defined()) {
      const torch::Tensor p = torch::sigmoid(windows.last_contact()).contiguous();  // (B,T,F)
      contact.assign(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
      // Where the body stands both feet are down: the head, never shown a
      // stop, goes on stepping there (the timeline's foot bars, Lock feet).
      const int64_t F = p.size(2);
      for (int64_t b = 0; b < B; ++b)
        for (const FrameSpan& s : g.stand)
          for (int64_t f = std::max(0, s.first); f <= std::min<int64_t>(T - 1, s.last); ++f)
            std::fill_n(contact.begin() + (b * T + f) * F, F, 1.0f);
    }
    if ((g.any_known || standing) && request.blend_seconds > 0.0f) {
      const torch::Tensor p = shaped.defined() ? shaped : windows.last_raw().contiguous();  // (B,T,C) raw
      predicted.assign(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
    }
  } catch (const c10::Error& e) {
    return fail(error, std::string("generate: ") + e.what_without_backtrace());
  } catch (const std::exception& e) {
    return fail(error, std::string("generate: ") + e.what());
  }

  // The known values exactly as given, not through (x - mean) / std * std + mean,
  // and the frames near them (and near where the body stands) blended towards them.
  std::vector<float> arrive = g.known_mask;  // T x C: what the blend brings the motion to
  for (const FrameSpan& s : g.stand)
    for (int f = std::max(0, s.first); f <= std::min(static_cast<int>(T) - 1, s.last); ++f)
      for (int c : held) arrive[static_cast<size_t>(f) * C + c] = 1.0f;
  const int radius = static_cast<int>(std::lround(request.blend_seconds * kModelFps));
  for (int64_t b = 0; b < B; ++b) {
    float* r = rows.data() + b * T * C;
    for (size_t i = 0; i < g.known_mask.size(); ++i) {
      if (g.known_mask[i] != 0.0f) r[i] = g.known_raw[i];
    }
    if (!predicted.empty())
      KnownBlend(predicted.data() + b * T * C, arrive.data(), static_cast<int>(T), J, radius, r).run();
  }
  std::vector<Clip> clips(B);
  for (int64_t b = 0; b < B; ++b) {
    if (!clip_from_features(im.m.skeleton, kModelFps, rows.data() + b * T * C, static_cast<int>(T),
                            &clips[b])) {
      return fail(error, "generate: candidate " + std::to_string(b) +
                             " does not decode to a clip (non-finite values or a degenerate rotation)");
    }
  }
  *out = std::move(clips);
  if (contacts) {
    contacts->assign(B, {});
    const int64_t per = contact.size() / B;  // T x F
    for (int64_t b = 0; b < B && per > 0; ++b)
      (*contacts)[b].assign(contact.begin() + b * per, contact.begin() + (b + 1) * per);
  }
  return true;
}

}  // namespace mofa
