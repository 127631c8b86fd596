#include "skeleton/fk_torch.h"

#include <cassert>
#include <vector>

namespace mofa {
namespace {

// Clamped norm so a zero vector gives zero instead of NaN (and no NaN grads).
torch::Tensor normalize_last(const torch::Tensor& v) {
  // v (..., 3) -> (..., 3)
  return v / v.norm(2, /*dim=*/-1, /*keepdim=*/true).clamp_min(1e-12);  // (..., 3) / (..., 1)
}

}  // namespace

torch::Tensor rotmat_from_rot6(const torch::Tensor& r6) {
  assert(r6.size(-1) == 6);
  const torch::Tensor a = r6.narrow(-1, 0, 3);                       // (..., 3) first column
  const torch::Tensor b = r6.narrow(-1, 3, 3);                       // (..., 3) second column
  const torch::Tensor c0 = normalize_last(a);                        // (..., 3)
  const torch::Tensor dot = (c0 * b).sum(-1, /*keepdim=*/true);      // (..., 1)
  const torch::Tensor c1 = normalize_last(b - dot * c0);             // (..., 3)
  const torch::Tensor c2 = torch::linalg_cross(c0, c1, /*dim=*/-1);  // (..., 3)
  return torch::stack({c0, c1, c2}, /*dim=*/-1);                     // (..., 3, 3), columns
}

torch::Tensor rot6_from_rotmat(const torch::Tensor& rotmats) {
  assert(rotmats.dim() >= 2 && rotmats.size(-1) == 3 && rotmats.size(-2) == 3);
  const torch::Tensor c0 = rotmats.select(-1, 0);  // (..., 3)
  const torch::Tensor c1 = rotmats.select(-1, 1);  // (..., 3)
  return torch::cat({c0, c1}, /*dim=*/-1);         // (..., 6)
}

torch::Tensor forward_kinematics_torch(const Skeleton& skeleton, const torch::Tensor& local_rotmats,
                                       const torch::Tensor& root_positions) {
  const int64_t n = skeleton.num_joints();
  assert(n > 0);
  assert(local_rotmats.dim() >= 3 && local_rotmats.size(-3) == n);
  assert(local_rotmats.size(-2) == 3 && local_rotmats.size(-1) == 3);
  assert(root_positions.size(-1) == 3);

  std::vector<float> flat(static_cast<size_t>(n) * 3);
  for (int64_t j = 0; j < n; ++j) {
    for (int k = 0; k < 3; ++k) flat[j * 3 + k] = skeleton.offsets[j][k];
  }
  // copy=true: autograd keeps offsets for backward, past `flat`'s lifetime.
  const torch::Tensor offsets =
      torch::from_blob(flat.data(), {n, 3}, torch::kFloat32)
          .to(local_rotmats.options(), /*non_blocking=*/false, /*copy=*/true);  // (J, 3)

  // Per joint; the recursion is sequential in depth anyway and J is small.
  std::vector<torch::Tensor> rot(n);                        // each (..., 3, 3)
  std::vector<torch::Tensor> pos(n);                        // each (..., 3)
  rot[0] = local_rotmats.select(-3, 0);                     // (..., 3, 3)
  pos[0] = root_positions.to(local_rotmats.scalar_type());  // (..., 3)
  for (int64_t j = 1; j < n; ++j) {
    const int p = skeleton.parents[j];
    assert(p >= 0 && p < j);
    pos[j] = pos[p] + torch::matmul(rot[p], offsets[j]);          // (..., 3) + (..., 3, 3) @ (3,)
    rot[j] = torch::matmul(rot[p], local_rotmats.select(-3, j));  // (..., 3, 3) @ (..., 3, 3)
  }
  return torch::stack(pos, /*dim=*/-2);  // (..., J, 3)
}

}  // namespace mofa
