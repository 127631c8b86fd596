// A character: a skeleton and a mesh skinned to it in a bind pose (linear
// blend skinning, up to 4 joints a vertex). The mannequin the editor draws
// when the user brings none, and what importing a rigged model yields. No
// GL, no LibTorch; centimetres, y up, as the rest of core.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "skeleton/skeleton.h"

namespace mofa {

struct SkinnedMesh {
  std::vector<Vec3> positions, normals;  // in the bind pose
  std::vector<uint32_t> indices;         // triangles, counter-clockwise from outside
  std::vector<std::array<uint16_t, 4>> joints;
  std::vector<std::array<float, 4>> weights;  // per vertex, summing to 1
  size_t num_vertices() const { return positions.size(); }
};

struct Character {
  std::string name;
  Skeleton skeleton;
  // The pose the mesh was made in: each joint's global position and
  // rotation (global_rotations of forward_kinematics for the bind pose).
  std::vector<Vec3> bind_positions;
  std::vector<Quat> bind_rotations;
  // Each joint's own axes in the bind pose, for writing motion back in the
  // rig's frames (an imported rig's bone rolls; empty: the skeleton's own
  // frames are the rig's, as for BVH rigs and the mannequin).
  std::vector<Quat> joint_frames;
  SkinnedMesh mesh;

  // True when the arrays agree with the skeleton and the mesh's indices
  // and weights are in range; *why names the first problem.
  bool valid(std::string* why) const;
};

// Per joint: the matrix taking a bind-pose vertex to where the pose puts it,
// T(p) R(g) R(bind)^-1 T(-bind position), for a pose given as
// forward_kinematics' global positions and rotations.
void skinning_matrices(const Character& c, const Vec3* global_positions, const Quat* global_rotations,
                       std::vector<glm::mat4>* out);

// The mesh's vertices in that pose (what the vertex shader computes; for
// tests and tools).
std::vector<Vec3> skin_positions(const Character& c, const std::vector<glm::mat4>& matrices);

}  // namespace mofa
