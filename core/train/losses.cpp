#include "train/losses.h"

#include <cassert>

#include "clip/representation.h"
#include "skeleton/fk_torch.h"

namespace mofa {
namespace {

// sum(w * (a - b)^2) / (count * channels), w broadcast over the last dim.
// a, b (B,T',K); w (B,T') of 0/1 weights; count = sum(w) over the global
// batch. Exactly 0 with no graph when the global batch covers nothing, so an
// uncovered term cannot put NaN into the gradient.
torch::Tensor masked_mse(const torch::Tensor& a, const torch::Tensor& b, const torch::Tensor& w,
                         double count) {
  if (count <= 0.0) return torch::zeros({}, a.options());
  const torch::Tensor sq = (a - b).pow(2).sum(-1);                    // (B,T')
  return (sq * w).sum() / (count * static_cast<double>(a.size(-1)));  // ()
}

// x (B,T,K) -> first differences (B,T-1,K).
torch::Tensor diff1(const torch::Tensor& x) {
  const int64_t T = x.size(1);
  return x.narrow(1, 1, T - 1) - x.narrow(1, 0, T - 1);  // (B,T-1,K)
}

torch::Tensor denormalise(const torch::Tensor& x, const torch::Tensor& mean, const torch::Tensor& std) {
  return x * std + mean;  // (B,T,K) * (K) + (K)
}

// What each term covers, as 0/1 weights.
struct Masks {
  torch::Tensor valid;     // (B,T) valid frames
  torch::Tensor valid_hq;  // (B,T) valid frames of high-quality samples
  torch::Tensor pair;      // (B,T-1) valid HQ frame pairs; undefined when T < 2
  torch::Tensor triple;    // (B,T-2) valid HQ frame triples; undefined when T < 3
  torch::Tensor
      held;  // (B,T-1,J) HQ foot joints in contact on both frames; undefined unless the foot term is on
  torch::Tensor
      feet;  // (B,T,F) valid HQ frames of each contact-head joint; undefined unless the contact term is on
};

Masks loss_masks(const Batch& batch, const LossContext& ctx) {
  const int64_t B = batch.x0.size(0), T = batch.x0.size(1);
  Masks m;
  m.valid = batch.valid;                                                                // (B,T)
  const torch::Tensor hq = batch.high.view({B, 1});                                     // (B,1)
  m.valid_hq = m.valid * hq;                                                            // (B,T)
  if (T >= 2) m.pair = m.valid.narrow(1, 1, T - 1) * m.valid.narrow(1, 0, T - 1) * hq;  // (B,T-1)
  if (T >= 3) m.triple = m.pair.narrow(1, 1, T - 2) * m.valid.narrow(1, 0, T - 2);      // (B,T-2)
  if (ctx.weights.foot > 0 && batch.foot_contact.defined() && T >= 2) {
    const torch::Tensor& contact = batch.foot_contact;                                          // (B,T,J)
    m.held = contact.narrow(1, 1, T - 1) * contact.narrow(1, 0, T - 1) * m.pair.unsqueeze(-1);  // (B,T-1,J)
  }
  if (ctx.weights.contact > 0 && batch.foot_contact.defined() && !ctx.feet.empty()) {
    const int64_t F = static_cast<int64_t>(ctx.feet.size());
    m.feet = m.valid_hq.unsqueeze(-1).expand({B, T, F});  // (B,T,F)
  }
  return m;
}

torch::Tensor mask_count(const torch::Tensor& m, const torch::Tensor& like) {
  return m.defined() ? m.sum() : torch::zeros({}, like.options());
}

// (kLossCounts) float64 on the CPU: the element count of each mask.
torch::Tensor counts_of(const Masks& m) {
  const torch::Tensor& v = m.valid;
  return torch::stack({mask_count(v, v), mask_count(m.valid_hq, v), mask_count(m.pair, v),
                       mask_count(m.triple, v), mask_count(m.held, v), mask_count(m.feet, v)})
      .to(torch::kCPU, torch::kFloat64);  // (kLossCounts)
}

}  // namespace

const char* const kLossTermNames[kLossTerms] = {"rot",  "traj", "vel",  "acc",     "joint",
                                                "foot", "gpos", "gvel", "contact", "total"};

torch::Tensor loss_counts(const Batch& batch, const LossContext& ctx) {
  return counts_of(loss_masks(batch, ctx));
}

torch::Tensor local_joint_positions(const torch::Tensor& m1, const LossContext& ctx) {
  const int64_t B = m1.size(0), T = m1.size(1);
  const int64_t J = ctx.skeleton.num_joints();
  const int64_t local = local_feature_size(static_cast<int>(J));
  const torch::Tensor r6 = denormalise(m1, ctx.mean.narrow(0, 0, local), ctx.std.narrow(0, 0, local))
                               .view({B, T, J, kRot6Size});          // (B,T,J,6)
  const torch::Tensor rot = rotmat_from_rot6(r6);                    // (B,T,J,3,3)
  const torch::Tensor root = torch::zeros({B, T, 3}, m1.options());  // (B,T,3)
  return forward_kinematics_torch(ctx.skeleton, rot, root) / 100.0;  // (B,T,J,3) m
}

torch::Tensor global_joint_positions(const torch::Tensor& m2, const LossContext& ctx) {
  const int64_t B = m2.size(0), T = m2.size(1);
  const int64_t J = ctx.skeleton.num_joints();
  const int64_t local = local_feature_size(static_cast<int>(J));
  const torch::Tensor x = denormalise(m2, ctx.mean, ctx.std);                            // (B,T,C)
  const torch::Tensor rot = rotmat_from_rot6(x.narrow(2, 0, local).view({B, T, J, 6}));  // (B,T,J,3,3)
  const torch::Tensor traj = x.narrow(2, local, kTrajectorySize);                        // (B,T,6)
  const torch::Tensor root_pos = traj.narrow(2, kTrajRootX, 3);                          // (B,T,3) cm
  // Unit (cos h, sin h) without atan2: the same angle, and a smooth gradient.
  const torch::Tensor cs = traj.narrow(2, kTrajHeadingCos, 2);                 // (B,T,2)
  const torch::Tensor unit = cs / cs.norm(2, -1, true).clamp_min(1e-6);        // (B,T,2)
  const torch::Tensor c = unit.select(2, 0), s = unit.select(2, 1);            // (B,T)
  const torch::Tensor zero = torch::zeros_like(c), one = torch::ones_like(c);  // (B,T)
  // quat_from_yaw(h) as a matrix: turns +Z towards +X for h > 0.
  const torch::Tensor yaw = torch::stack({torch::stack({c, zero, s}, -1),            // row 0
                                          torch::stack({zero, one, zero}, -1),       // row 1
                                          torch::stack({-s, zero, c}, -1)},          // row 2
                                         -2);                                        // (B,T,3,3)
  const torch::Tensor root_rot = torch::matmul(yaw, rot.select(2, 0)).unsqueeze(2);  // (B,T,1,3,3)
  const torch::Tensor rots = torch::cat({root_rot, rot.narrow(2, 1, J - 1)}, 2);     // (B,T,J,3,3)
  return forward_kinematics_torch(ctx.skeleton, rots, root_pos) / 100.0;             // (B,T,J,3) m
}

LossTerms compute_losses(const ModelOutput& out, const Batch& batch, const LossContext& ctx,
                         const torch::Tensor& counts) {
  const int64_t J = ctx.skeleton.num_joints();
  const int64_t local = local_feature_size(static_cast<int>(J));
  const int64_t B = batch.x0.size(0), T = batch.x0.size(1);
  assert(out.m1.size(-1) == local && out.m2.size(-1) == local + kTrajectorySize);
  const Masks m = loss_masks(batch, ctx);
  const torch::Tensor n_tensor = counts.defined() ? counts : counts_of(m);  // (kLossCounts)
  const auto n = n_tensor.accessor<double, 1>();
  const double n_valid = n[0], n_hq = n[1], n_pair = n[2], n_triple = n[3], n_held = n[4], n_feet = n[5];
  const torch::Tensor m1 = batch.x0.narrow(2, 0, local);                  // (B,T,6J) target
  const torch::Tensor traj = batch.x0.narrow(2, local, kTrajectorySize);  // (B,T,6) target
  const torch::Tensor zero = torch::zeros({}, out.m2.options());          // ()

  LossTerms L;
  L.rot = masked_mse(out.m1, m1, m.valid, n_valid) +
          masked_mse(out.m2.narrow(2, 0, local), m1, m.valid_hq, n_hq);                          // ()
  L.traj = masked_mse(out.m2.narrow(2, local, kTrajectorySize), traj, m.valid_hq, n_hq);         // ()
  L.vel = T >= 2 ? masked_mse(diff1(out.m2), diff1(batch.x0), m.pair, n_pair) : zero;            // ()
  L.acc = T >= 3 ? masked_mse(diff1(diff1(out.m2)), diff1(diff1(batch.x0)), m.triple, n_triple)  // ()
                 : zero;

  const LossWeights& w = ctx.weights;
  if (w.joint > 0) {
    torch::Tensor target;
    {
      torch::NoGradGuard no_grad;
      target = local_joint_positions(m1, ctx).view({B, T, J * 3});  // (B,T,3J)
    }
    const torch::Tensor pred = local_joint_positions(out.m1, ctx).view({B, T, J * 3});  // (B,T,3J)
    L.joint = masked_mse(pred, target, m.valid, n_valid);                               // ()
  } else {
    L.joint = zero;
  }

  // Global FK of m2_hat, shared by the foot, gpos and gvel terms.
  const bool fk = m.held.defined() || w.gpos > 0 || w.gvel > 0;
  const torch::Tensor p = fk ? global_joint_positions(out.m2, ctx) : torch::Tensor();  // (B,T,J,3) m
  if (m.held.defined()) {
    const torch::Tensor v = diff1(p.view({B, T, J * 3})).view({B, T - 1, J, 3}) * ctx.fps;  // (B,T-1,J,3) m/s
    // A mean over (frame pair, joint) elements: masked_mse over the 3 axes.
    L.foot = masked_mse(v.reshape({B, (T - 1) * J, 3}), torch::zeros_like(v).reshape({B, (T - 1) * J, 3}),
                        m.held.reshape({B, (T - 1) * J}), n_held) *
             3.0;  // () squared speed
  } else {
    L.foot = zero;
  }
  L.gpos = L.gvel = zero;
  if (w.gpos > 0 || w.gvel > 0) {
    torch::Tensor target;
    {
      torch::NoGradGuard no_grad;
      target = global_joint_positions(batch.x0, ctx).view({B, T, J * 3}) * 100.0;  // (B,T,3J) cm
    }
    const torch::Tensor pred = p.view({B, T, J * 3}) * 100.0;  // (B,T,3J) cm
    if (w.gpos > 0) L.gpos = masked_mse(pred, target, m.valid_hq, n_hq);
    if (w.gvel > 0 && T >= 2) L.gvel = masked_mse(diff1(pred), diff1(target), m.pair, n_pair);
  }
  if (m.feet.defined()) {
    assert(out.contact.defined() && out.contact.size(-1) == static_cast<int64_t>(ctx.feet.size()));
    const torch::Tensor index =
        torch::tensor(ctx.feet, torch::kInt64).to(batch.foot_contact.device());  // (F)
    const torch::Tensor label = batch.foot_contact.index_select(2, index);       // (B,T,F)
    const torch::Tensor bce =
        torch::binary_cross_entropy_with_logits(out.contact, label, {}, {}, at::Reduction::None);  // (B,T,F)
    L.contact = n_feet > 0 ? (bce * m.feet).sum() / n_feet : zero;                                 // ()
  } else {
    L.contact = zero;
  }

  L.total = torch::zeros({}, out.m1.options());
  const std::pair<float, const torch::Tensor*> terms[] = {
      {w.rot, &L.rot},   {w.traj, &L.traj}, {w.vel, &L.vel},   {w.acc, &L.acc},        {w.joint, &L.joint},
      {w.foot, &L.foot}, {w.gpos, &L.gpos}, {w.gvel, &L.gvel}, {w.contact, &L.contact}};
  for (const auto& [weight, term] : terms) {
    if (weight > 0) L.total = L.total + weight * *term;
  }
  return L;
}

double& LossValues::at(int i) {
  double* p[kLossTerms] = {&rot, &traj, &vel, &acc, &joint, &foot, &gpos, &gvel, &contact, &total};
  return *p[i];
}

LossValues& LossValues::operator+=(const LossValues& o) {
  for (int i = 0; i < kLossTerms; ++i) at(i) += o.at(i);
  return *this;
}

LossValues LossValues::operator/(double n) const {
  LossValues r = *this;
  for (int i = 0; i < kLossTerms; ++i) r.at(i) /= n;
  return r;
}

torch::Tensor loss_tensor(const LossTerms& t) {
  return torch::stack({t.rot, t.traj, t.vel, t.acc, t.joint, t.foot, t.gpos, t.gvel, t.contact, t.total})
      .detach()
      .to(torch::kCPU, torch::kFloat64);  // (kLossTerms)
}

LossValues loss_values(const torch::Tensor& values) {
  const torch::Tensor v = values.to(torch::kCPU, torch::kFloat64).contiguous();  // (kLossTerms)
  LossValues r;
  for (int i = 0; i < kLossTerms; ++i) r.at(i) = v[i].item<double>();
  return r;
}

LossValues loss_values(const LossTerms& t) { return loss_values(loss_tensor(t)); }

}  // namespace mofa
