#include "model/long_denoiser.h"

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>

#include "clip/representation.h"
#include "model/long_windows.h"

namespace mofa {
namespace {

// raw (N,W,*) with the trajectory at channel `off`; (px, pz, h) (N): into
// the frame whose origin is (px, pz) and that faces h, or (back) out of it.
// Positions turn as quat_from_yaw turns them (x' = x cos a + z sin a,
// z' = z cos a - x sin a); (cos, sin) of the heading turn by the same a.
torch::Tensor move(const torch::Tensor& raw, int off, const torch::Tensor& px, const torch::Tensor& pz,
                   const torch::Tensor& h, bool back) {
  torch::Tensor out = raw.clone();
  const torch::Tensor a = (back ? h : -h).view({-1, 1});  // (N,1)
  const torch::Tensor ca = torch::cos(a), sa = torch::sin(a);
  torch::Tensor x = raw.select(2, off + kTrajRootX), z = raw.select(2, off + kTrajRootZ);  // (N,W)
  if (!back) x = x - px.view({-1, 1}), z = z - pz.view({-1, 1});
  torch::Tensor x2 = ca * x + sa * z, z2 = ca * z - sa * x;
  if (back) x2 = x2 + px.view({-1, 1}), z2 = z2 + pz.view({-1, 1});
  out.select(2, off + kTrajRootX).copy_(x2);
  out.select(2, off + kTrajRootZ).copy_(z2);
  const torch::Tensor c = raw.select(2, off + kTrajHeadingCos), s = raw.select(2, off + kTrajHeadingSin);
  out.select(2, off + kTrajHeadingCos).copy_(c * ca - s * sa);
  out.select(2, off + kTrajHeadingSin).copy_(s * ca + c * sa);
  return out;
}

}  // namespace

LongDenoiser::LongDenoiser(MofaModel model, const Schedule& schedule, torch::Tensor mean, torch::Tensor std,
                           int window, LongConditions conditions, int workers, float path_guidance)
    : model_(std::move(model)),
      schedule_(schedule),
      mean_(std::move(mean)),
      std_(std::move(std)),
      window_(std::min<int>(window, static_cast<int>(conditions.known.size(1)))),
      offset_(static_cast<int>(mean_.size(0)) - kTrajectorySize),
      workers_(std::max(1, workers)),
      c_(std::move(conditions)) {
  guidance_ = c_.traj_mask.any().item<bool>() ? path_guidance : 1.0f;
  const int T = static_cast<int>(c_.known.size(1));
  starts_ = window_starts(T, window_, window_stride(window));
  std::vector<float> w(window_);
  for (int i = 0; i < window_; ++i) w[i] = window_weight(i, window_);
  weight_ = torch::tensor(w).view({1, window_, 1});
}

void LongDenoiser::anchor(int w, torch::Tensor* px, torch::Tensor* pz, torch::Tensor* h) const {
  const int64_t s = starts_[w], off = offset_, B = estimate_.size(0);
  const torch::Tensor given = c_.traj.select(1, s).expand({B, kTrajectorySize});  // (B,6) raw
  const torch::Tensor mask = c_.traj_mask.select(1, s).expand({B, kTrajectorySize}) != 0;
  // Window 0 without a given root: the request's origin, facing +Z.
  const torch::Tensor at =
      w == 0 ? torch::zeros_like(estimate_.select(1, s)) : estimate_.select(1, s);  // (B,C)
  auto pick = [&](int k) {
    return torch::where(mask.select(1, k), given.select(1, k), at.select(1, off + k));
  };
  *px = pick(kTrajRootX);
  *pz = pick(kTrajRootZ);
  *h = torch::atan2(pick(kTrajHeadingSin), pick(kTrajHeadingCos));
}

// A step's rows go through the model in this many forwards whatever the
// worker count, so the clips do not depend on it (a matrix product's
// rounding depends on how many rows it has).
constexpr int64_t kForwardParts = 2;

ModelOutput LongDenoiser::forward(const ModelInput& in) {
  const int64_t N = in.x_t.size(0), parts = std::min<int64_t>(kForwardParts, N);
  if (parts <= 1) return model_->forward(in);
  std::vector<ModelOutput> out(parts);
  std::vector<std::thread> threads;
  std::exception_ptr failed;
  std::mutex mutex;
  auto run_part = [&](int64_t p) {
    try {
      c10::InferenceMode inference;  // thread-local, as the caller's is
      const int64_t a = N * p / parts, n = N * (p + 1) / parts - a;
      ModelInput part;
      part.x_t = in.x_t.narrow(0, a, n);
      part.t = in.t.narrow(0, a, n);
      part.keys = in.keys.narrow(0, a, n);
      part.key_mask = in.key_mask.narrow(0, a, n);
      if (in.key_joints.defined()) part.key_joints = in.key_joints.narrow(0, a, n);
      part.traj = in.traj.narrow(0, a, n);
      part.traj_mask = in.traj_mask.narrow(0, a, n);
      part.high = in.high.narrow(0, a, n);
      part.valid = in.valid.narrow(0, a, n);
      out[p] = model_->forward(part);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!failed) failed = std::current_exception();
    }
  };
  // Worker w runs parts w, w + workers, ...; the calling thread is worker 0.
  const int64_t workers = std::min<int64_t>(workers_, parts);
  auto run_share = [&](int64_t w) {
    for (int64_t p = w; p < parts; p += workers) run_part(p);
  };
  for (int64_t w = 1; w < workers; ++w) threads.emplace_back(run_share, w);
  run_share(0);
  for (std::thread& t : threads) t.join();
  if (failed) std::rethrow_exception(failed);
  ModelOutput o;
  std::vector<torch::Tensor> m2, contact;
  for (const ModelOutput& p : out) {
    m2.push_back(p.m2);
    if (p.contact.defined()) contact.push_back(p.contact);
  }
  o.m2 = torch::cat(m2);
  if (!contact.empty()) o.contact = torch::cat(contact);
  return o;
}

torch::Tensor LongDenoiser::blended(const torch::Tensor& fallback) const {
  const torch::Tensor mix = torch::where(wsum_ > 0, sum_ / wsum_.clamp_min(1e-12), fallback);
  return torch::where(c_.known_mask != 0, c_.known, mix);
}

void LongDenoiser::run(const std::vector<int>& which, const torch::Tensor& x_t, const torch::Tensor& t,
                       double sqrt_ab) {
  const int64_t B = x_t.size(0), W = window_, off = offset_;
  const torch::Tensor traj_mean = mean_.narrow(0, off, kTrajectorySize);
  const torch::Tensor traj_std = std_.narrow(0, off, kTrajectorySize);
  std::vector<torch::Tensor> xs, keys, key_masks, key_joints, trajs, traj_masks, pxs, pzs, hs;
  for (int w : which) {
    const int64_t s = starts_[w];
    torch::Tensor px, pz, h;  // (B) where window w starts and faces
    anchor(w, &px, &pz, &h);
    const torch::Tensor guess = estimate_.narrow(1, s, W);  // (B,W,C) raw
    xs.push_back(x_t.narrow(1, s, W) + sqrt_ab * (move(guess, off, px, pz, h, false) - guess) / std_);
    keys.push_back(c_.keys.narrow(1, s, W).expand({B, W, c_.keys.size(2)}));
    key_masks.push_back(c_.key_mask.narrow(1, s, W).expand({B, W}));
    if (c_.key_joints.defined())
      key_joints.push_back(c_.key_joints.narrow(1, s, W).expand({B, W, c_.key_joints.size(2)}));
    const torch::Tensor tm = c_.traj_mask.narrow(1, s, W).expand({B, W, kTrajectorySize});
    const torch::Tensor tr =
        move(c_.traj.narrow(1, s, W).expand({B, W, kTrajectorySize}), 0, px, pz, h, false);
    trajs.push_back((tr - traj_mean) / traj_std * tm);
    traj_masks.push_back(tm);
    pxs.push_back(px), pzs.push_back(pz), hs.push_back(h);
  }
  const int64_t N = static_cast<int64_t>(which.size()) * B;
  ModelInput in;
  in.x_t = torch::cat(xs);
  in.t = t.repeat({static_cast<int64_t>(which.size())});
  in.keys = torch::cat(keys);
  in.key_mask = torch::cat(key_masks);
  if (!key_joints.empty()) in.key_joints = torch::cat(key_joints);
  in.traj = torch::cat(trajs);
  in.traj_mask = torch::cat(traj_masks);
  in.high = torch::ones({N});
  in.valid = torch::ones({N, W});
  ModelOutput o;
  if (guidance_ == 1.0f) {
    o = forward(in);
  } else {
    // The same rows without trajectory (rows N..2N), in the same forwards.
    ModelInput both;
    both.x_t = in.x_t.repeat({2, 1, 1});
    both.t = in.t.repeat({2});
    both.keys = in.keys.repeat({2, 1, 1});
    both.key_mask = in.key_mask.repeat({2, 1});
    if (in.key_joints.defined()) both.key_joints = in.key_joints.repeat({2, 1, 1});
    both.traj = torch::cat({in.traj, torch::zeros_like(in.traj)});
    both.traj_mask = torch::cat({in.traj_mask, torch::zeros_like(in.traj_mask)});
    both.high = in.high.repeat({2});
    both.valid = in.valid.repeat({2, 1});
    const ModelOutput ou = forward(both);
    auto guide = [&](const torch::Tensor& y) {
      const torch::Tensor c = y.narrow(0, 0, N), u = y.narrow(0, N, N);
      return u + guidance_ * (c - u);
    };
    o.m2 = guide(ou.m2);
    if (ou.contact.defined()) o.contact = guide(ou.contact);
  }
  const torch::Tensor back =
      move(o.m2 * std_ + mean_, off, torch::cat(pxs), torch::cat(pzs), torch::cat(hs), true);  // (N,W,C) raw
  if (o.contact.defined() && !contact_sum_.defined())
    contact_sum_ = torch::zeros({B, sum_.size(1), o.contact.size(2)});
  for (size_t i = 0; i < which.size(); ++i) {
    const int64_t s = starts_[which[i]];
    sum_.narrow(1, s, W).add_(weight_ * back.narrow(0, i * B, B));
    wsum_.narrow(1, s, W).add_(weight_);
    if (o.contact.defined()) contact_sum_.narrow(1, s, W).add_(weight_ * o.contact.narrow(0, i * B, B));
  }
}

torch::Tensor LongDenoiser::operator()(const torch::Tensor& x_t, const torch::Tensor& t) {
  const int64_t B = x_t.size(0), T = x_t.size(1), C = x_t.size(2);
  const double sqrt_ab = schedule_.sqrt_alpha_bar(static_cast<int>(t[0].item<int64_t>()));
  sum_ = torch::zeros({B, T, C});
  wsum_ = torch::zeros({1, T, 1});
  contact_sum_ = torch::Tensor();
  if (!estimate_.defined()) {
    // The first step: no estimate yet (zeros: the origin, facing +Z, where
    // nothing is known), so each window is anchored on the ones before it.
    estimate_ = blended(torch::zeros({B, T, C}));
    for (size_t w = 0; w < starts_.size(); ++w) {
      run({static_cast<int>(w)}, x_t, t, sqrt_ab);
      estimate_ = blended(estimate_);
    }
  } else {
    std::vector<int> all(starts_.size());
    for (size_t w = 0; w < all.size(); ++w) all[w] = static_cast<int>(w);
    run(all, x_t, t, sqrt_ab);
  }
  last_raw_ = sum_ / wsum_;  // every frame is in some window
  if (contact_sum_.defined()) last_contact_ = contact_sum_ / wsum_;
  estimate_ = blended(last_raw_);
  return (last_raw_ - mean_) / std_;
}

}  // namespace mofa
