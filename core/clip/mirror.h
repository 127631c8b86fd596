// Left/right mirroring for joints whose local frames need not line up with
// the world or with each other (Bandai-Namco's right limbs have their frames
// turned half-way round against the left ones, as Maya's "behaviour" mirror
// makes them).
//
// Mirrored globals are G'_j = M G_{s(j)} A_j and p'_j = M p_{s(j)}, with
// M = diag(-1, 1, 1) (world x -> -x), s the left/right swap and A_j a
// reflection (orthogonal, det -1) in joint j's frame. Offsets stay those of
// the skeleton, which holds exactly when A_j maps every child's offset onto
// its partner's offset: A_j o_c = o_{s(c)} (end sites likewise). Then
//   root:      R'_0 = M R_0 A_0,  x -> -x
//   others:    L'_j = A_parent(j)^T L_{s(j)} A_j
// and choosing A_{s(j)} = A_j^T makes mirroring twice the identity.
//
// Where the offsets leave A_j open (a joint whose only child lies on an
// axis, a leaf) the choice changes no position, only how the mirrored local
// rotations are split along a chain; the order of preference below keeps
// chains consistent, which keeps mirrored rotations in the range of real
// ones (so mirrored clips are fair training data):
//   1. the parent's A (world-aligned rigs: x-flip everywhere),
//   2. for a left/right joint, -I (behaviour-mirrored limbs: L'_j = L_{s(j)}),
//   3. the axis flips x, y, z;
// the best-fitting of these wins, preference only breaking ties. If none
// fits, a centre joint takes the plane reflection through its children's
// left-right differences and a side joint the parent's A turned onto its
// child, so rigs posed at any angle still mirror. "Fits" means every offset
// lands within 0.1 cm + 2% of its length.
#pragma once

#include <string>
#include <vector>

#include "clip/clip.h"

namespace mofa {

struct MirrorMap {
  std::vector<int> partner;      // [joint] s(j); j for centre joints
  std::vector<Mat3> reflection;  // [joint] A_j
};

// False with *error when the skeleton has no left/right pairs by name, or
// some joint's offsets are not mirror images within the tolerance.
bool build_mirror_map(const Skeleton& skeleton, MirrorMap* out, std::string* error);

// Mirrors one pose: J local rotations and the root's translation in, the
// same out. `in` and `out` must not alias. Allocates nothing.
void mirror_pose(const Skeleton& skeleton, const MirrorMap& map, const Quat* in, const Vec3& root_in,
                 Quat* out, Vec3* root_out);

}  // namespace mofa
