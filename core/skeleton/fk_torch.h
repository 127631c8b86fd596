// Batched, differentiable forward kinematics for training. Same conventions
// as math/rotation.h and skeleton.h: matrices act on column vectors, tensor
// index [..., row, col]; 6D is the first two columns, (c0.xyz, c1.xyz).
// Works on any floating dtype and device; offsets are cast to the rotations'.
#pragma once

#include <torch/torch.h>

#include "skeleton/skeleton.h"

namespace mofa {

// (..., 6) -> (..., 3, 3) by Gram-Schmidt, matching mat3_from_rot6.
torch::Tensor rotmat_from_rot6(const torch::Tensor& r6);
// (..., 3, 3) -> (..., 6): the first two columns.
torch::Tensor rot6_from_rotmat(const torch::Tensor& rotmats);

// local_rotmats (..., J, 3, 3), root_positions (..., 3) -> global joint
// positions (..., J, 3), cm. Same recursion as forward_kinematics.
torch::Tensor forward_kinematics_torch(const Skeleton& skeleton, const torch::Tensor& local_rotmats,
                                       const torch::Tensor& root_positions);

}  // namespace mofa
