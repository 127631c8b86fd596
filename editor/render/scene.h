// What the viewport draws this frame, as plain data (no GL): built by the
// application from the document, drawn by SceneRenderer. Units are cm,
// y up, as in core.
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "character/character.h"

namespace mofa {

struct MeshInstance {
  glm::mat4 model{1.0f};
  glm::vec4 color{1.0f};
};

struct LineVertex {
  glm::vec3 position{0.0f};
  glm::vec4 color{1.0f};
};

// A skinned character in a pose: its mesh (uploaded once per Character
// object) and one skinning matrix per joint (core's skinning_matrices).
struct Body {
  std::shared_ptr<const Character> character;
  std::vector<glm::mat4> joints;
  glm::vec4 color{1.0f};
};

struct Scene {
  glm::mat4 view{1.0f}, projection{1.0f};
  glm::vec3 camera_position{0.0f};
  glm::vec4 clear_color{0.16f, 0.17f, 0.19f, 1.0f};
  std::vector<MeshInstance> bones;    // the unit bone mesh, base at 0, tip at +y 1
  std::vector<MeshInstance> spheres;  // the unit sphere
  std::vector<Body> bodies;
  // Drawn over the bodies (depth cleared first), as Blender's bones "in
  // front": the joints of a character whose body hides them.
  std::vector<MeshInstance> front_bones, front_spheres;
  std::vector<LineVertex> lines;      // pairs, depth-tested (grid, paths)
  std::vector<LineVertex> overlay;    // pairs drawn on top (gizmos)
};

// The ground grid: lines every `step` cm out to `half_extent` around the
// ground point `around` (x, z; the camera's target, so the grid never ends
// under the character), every `major`-th one brighter; the x (red) and z
// (blue) axes through the origin.
void add_ground_grid(const glm::vec2& around, float half_extent, float step, int major, Scene* scene);

// Bones from each joint's parent to it (and its end site) into `bones`,
// unless null, and a sphere at every joint into `spheres`. joint_colors: one
// per joint, or empty for the default colour.
void add_skeleton(const Skeleton& skeleton, const Vec3* global_positions, const Quat* global_rotations,
                  const std::vector<glm::vec4>& joint_colors, float alpha, std::vector<MeshInstance>* bones,
                  std::vector<MeshInstance>* spheres);

// The model matrix that maps the unit bone (0 -> +y) onto a -> b.
glm::mat4 bone_matrix(const glm::vec3& a, const glm::vec3& b, float width);

}  // namespace mofa
