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
  return m;
}

torch::Tensor mask_count(const torch::Tensor& m, const torch::Tensor& like) {
  return m.defined() ? m.sum() : torch::zeros({}, like.options());
}

// (5) float64 on the CPU: the element count of each mask.
torch::Tensor counts_of(const Masks& m) {
  const torch::Tensor& v = m.valid;
  return torch::stack({mask_count(v, v), mask_count(m.valid_hq, v), mask_count(m.pair, v),
                       mask_count(m.triple, v), mask_count(m.held, v)})
      .to(torch::kCPU, torch::kFloat64);  // (5)
}

}  // namespace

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
  const torch::Tensor n_tensor = counts.defined() ? counts : counts_of(m);  // (5)
  const auto n = n_tensor.accessor<double, 1>();
  const double n_valid = n[0], n_hq = n[1], n_pair = n[2], n_triple = n[3], n_held = n[4];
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

  if (m.held.defined()) {
    const torch::Tensor p = global_joint_positions(out.m2, ctx);                            // (B,T,J,3) m
    const torch::Tensor v = diff1(p.view({B, T, J * 3})).view({B, T - 1, J, 3}) * ctx.fps;  // (B,T-1,J,3) m/s
    // A mean over (frame pair, joint) elements: masked_mse over the 3 axes.
    L.foot = masked_mse(v.reshape({B, (T - 1) * J, 3}), torch::zeros_like(v).reshape({B, (T - 1) * J, 3}),
                        m.held.reshape({B, (T - 1) * J}), n_held) *
             3.0;  // () squared speed
  } else {
    L.foot = zero;
  }

  L.total = torch::zeros({}, out.m1.options());
  const std::pair<float, const torch::Tensor*> terms[] = {{w.rot, &L.rot},     {w.traj, &L.traj},
                                                          {w.vel, &L.vel},     {w.acc, &L.acc},
                                                          {w.joint, &L.joint}, {w.foot, &L.foot}};
  for (const auto& [weight, term] : terms) {
    if (weight > 0) L.total = L.total + weight * *term;
  }
  return L;
}

LossValues& LossValues::operator+=(const LossValues& o) {
  rot += o.rot, traj += o.traj, vel += o.vel, acc += o.acc, joint += o.joint, foot += o.foot,
      total += o.total;
  return *this;
}

LossValues LossValues::operator/(double n) const {
  LossValues r = *this;
  r.rot /= n, r.traj /= n, r.vel /= n, r.acc /= n, r.joint /= n, r.foot /= n, r.total /= n;
  return r;
}

LossValues loss_values(const LossTerms& t) {
  auto v = [](const torch::Tensor& x) { return x.defined() ? x.item<double>() : 0.0; };
  return {v(t.rot), v(t.traj), v(t.vel), v(t.acc), v(t.joint), v(t.foot), v(t.total)};
}

}  // namespace mofa
