#include "character/character.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace mofa {

bool Character::valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!skeleton.valid(why)) return false;
  const size_t J = static_cast<size_t>(skeleton.num_joints());
  if (bind_positions.size() != J || bind_rotations.size() != J)
    return fail("the bind pose has " + std::to_string(bind_positions.size()) + " joints, the skeleton " +
                std::to_string(J));
  if (!joint_frames.empty() && joint_frames.size() != J) return fail("the joint frames do not match the skeleton");
  const size_t V = mesh.num_vertices();
  if (V == 0 || mesh.normals.size() != V || mesh.joints.size() != V || mesh.weights.size() != V)
    return fail("the mesh's vertex arrays are empty or differ in length");
  if (mesh.indices.empty() || mesh.indices.size() % 3 != 0) return fail("the mesh has no whole triangles");
  for (uint32_t i : mesh.indices)
    if (i >= V) return fail("a triangle names vertex " + std::to_string(i) + " of " + std::to_string(V));
  for (size_t v = 0; v < V; ++v) {
    float sum = 0.0f;
    for (int k = 0; k < 4; ++k) {
      if (!(mesh.weights[v][k] >= 0.0f)) return fail("vertex " + std::to_string(v) + " has a negative weight");
      if (mesh.weights[v][k] > 0.0f && mesh.joints[v][k] >= J)
        return fail("vertex " + std::to_string(v) + " is weighted to joint " + std::to_string(mesh.joints[v][k]) +
                    " of " + std::to_string(J));
      sum += mesh.weights[v][k];
    }
    if (std::fabs(sum - 1.0f) > 1e-3f) return fail("vertex " + std::to_string(v) + "'s weights do not sum to 1");
  }
  return true;
}

void skinning_matrices(const Character& c, const Vec3* p, const Quat* r, std::vector<glm::mat4>* out) {
  const int J = c.skeleton.num_joints();
  out->resize(J);
  for (int j = 0; j < J; ++j) {
    const glm::mat4 posed = glm::translate(glm::mat4(1.0f), p[j]) * glm::mat4_cast(r[j]);
    const glm::mat4 bind =
        glm::translate(glm::mat4(1.0f), c.bind_positions[j]) * glm::mat4_cast(c.bind_rotations[j]);
    (*out)[j] = posed * glm::inverse(bind);
  }
}

std::vector<Vec3> skin_positions(const Character& c, const std::vector<glm::mat4>& m) {
  std::vector<Vec3> out(c.mesh.num_vertices());
  for (size_t v = 0; v < out.size(); ++v) {
    glm::vec4 sum(0.0f);
    for (int k = 0; k < 4; ++k)
      if (c.mesh.weights[v][k] > 0.0f)
        sum += c.mesh.weights[v][k] * (m[c.mesh.joints[v][k]] * glm::vec4(c.mesh.positions[v], 1.0f));
    out[v] = Vec3(sum);
  }
  return out;
}

}  // namespace mofa
