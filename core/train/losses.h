// The training objective (paper eq. 12) on x0 predictions, plus an optional
// foot-contact term. Every term is a mean over the elements it covers:
// valid frames only (pairs / triples of valid frames for the differences),
// and for the starred terms high-quality samples only. A term nothing in the
// batch covers (an all-LQ batch for L_traj) is an exact 0 with no gradient,
// and low-quality samples enter the starred terms with weight 0, so their
// untrusted trajectories never reach the global branch.
//
//   L_rot    MSE(m1_hat, m1) over all samples + MSE(m2_hat[..., :6J], m1) over HQ
//   L_traj*  MSE(m2_hat[..., 6J:], t), HQ
//   L_vel*   MSE of first frame differences of m2_hat and m2, HQ
//   L_acc*   MSE of second frame differences, HQ
//   L_joint  MSE of root-relative FK joint positions (metres) of m1_hat and
//            m1: root at the origin with its heading-free rotation, so an LQ
//            sample's root does not matter
//   foot*    mean squared global speed (m/s) of foot joints from m2_hat on
//            frame pairs where the ground truth has the joint in contact
//   gpos*    MSE of global FK joint positions (cm) of m2_hat and m2: where
//            the body is, which the z-scored channels weigh by their std
//   gvel*    MSE of their first frame differences (cm/frame): a gliding foot
//            or a root drifting a centimetre a frame shows here
//   contact* BCE of the contact logits against the capture's contacts
//            (clip/contacts.h) on valid frames, per foot joint
#pragma once

#include <torch/torch.h>

#include "model/mofa_model.h"
#include "skeleton/skeleton.h"
#include "train/batch.h"
#include "train/train_config.h"

namespace mofa {

struct LossContext {
  Skeleton skeleton;          // FK reference
  std::vector<int64_t> feet;  // the contact head's joints (find_foot_joints, left then right)
  torch::Tensor mean;         // (C) normalisation, to get back to rot6 and cm
  torch::Tensor std;          // (C)
  float fps = 20.0f;
  LossWeights weights;
};

// Scalar tensors; total = the weighted sum of the terms with weight > 0.
// L_joint and the foot term cost forward kinematics and are computed only
// when weighted (else 0); the others are always computed, so they are logged
// even at weight 0, but stay out of the graph then.
struct LossTerms {
  torch::Tensor rot, traj, vel, acc, joint, foot, gpos, gvel, contact, total;
};

// Every term in one order (logs, checkpoints, the all-reduce): kLossTermNames.
constexpr int kLossTerms = 10;
extern const char* const kLossTermNames[kLossTerms];

// The element counts the terms divide by (valid frames, their HQ part, HQ
// frame pairs, triples, held foot joints, HQ foot-joint frames), (6)
// float64 on the CPU. A
// data-parallel worker passes the global batch's counts (the sum over the
// workers' shards), so its terms are its share of the global batch's terms
// and the shares sum to what one process computes; undefined: this batch's.
constexpr int kLossCounts = 6;  // loss_counts' length
torch::Tensor loss_counts(const Batch& batch, const LossContext& ctx);
LossTerms compute_losses(const ModelOutput& out, const Batch& batch, const LossContext& ctx,
                         const torch::Tensor& counts = {});

// The same numbers as doubles, for logging and averaging.
struct LossValues {
  double rot = 0, traj = 0, vel = 0, acc = 0, joint = 0, foot = 0, gpos = 0, gvel = 0, contact = 0, total = 0;
  // Term i in kLossTermNames order.
  double& at(int i);
  double at(int i) const { return const_cast<LossValues*>(this)->at(i); }
  LossValues& operator+=(const LossValues& o);
  LossValues operator/(double n) const;
};
// (kLossTerms) float64 on the CPU, detached, and back.
torch::Tensor loss_tensor(const LossTerms& terms);
LossValues loss_values(const torch::Tensor& values);
LossValues loss_values(const LossTerms& terms);

// Denormalised joint positions by FK from feature rows (helpers the losses
// and tests share). m1 (B,T,6J) normalised -> (B,T,J,3) metres, root at the
// origin with the heading-free root rotation.
torch::Tensor local_joint_positions(const torch::Tensor& m1, const LossContext& ctx);
// m2 (B,T,C) normalised -> (B,T,J,3) metres in the window's world frame:
// root from the trajectory channels, heading from atan2(sin, cos).
torch::Tensor global_joint_positions(const torch::Tensor& m2, const LossContext& ctx);

}  // namespace mofa
