// What a glTF viewer shows: a model's skinned mesh at one animation key,
// evaluated from the file's own data (nodes' TRS with the animated channels
// sampled at the key, globals down the node tree, joint matrices global *
// inverse bind, POSITION skinned by JOINTS_0 and WEIGHTS_0). Metres.
#pragma once

#include <tiny_gltf.h>

#include <cstring>
#include <glm/gtc/matrix_transform.hpp>
#include <vector>

#include "math/rotation.h"

namespace mofa::test {

template <typename T>
std::vector<T> accessor_data(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[accessor];
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  std::vector<T> out(a.count * tinygltf::GetNumComponentsInType(a.type));
  std::memcpy(out.data(), m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset, out.size() * sizeof(T));
  return out;
}

inline std::vector<Vec3> viewer_positions(const tinygltf::Model& m, int key) {
  const int N = static_cast<int>(m.nodes.size());
  std::vector<glm::vec3> t(N, glm::vec3(0.0f));
  std::vector<Quat> r(N, Quat(1, 0, 0, 0));
  for (int n = 0; n < N; ++n) {
    const tinygltf::Node& node = m.nodes[n];
    if (node.translation.size() == 3) t[n] = glm::vec3(node.translation[0], node.translation[1], node.translation[2]);
    if (node.rotation.size() == 4) r[n] = Quat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
  }
  for (const tinygltf::AnimationChannel& c : m.animations.at(0).channels) {
    const std::vector<float> out = accessor_data<float>(m, m.animations[0].samplers[c.sampler].output);
    if (c.target_path == "translation")
      t[c.target_node] = glm::vec3(out[3 * key], out[3 * key + 1], out[3 * key + 2]);
    else
      r[c.target_node] = Quat(out[4 * key + 3], out[4 * key], out[4 * key + 1], out[4 * key + 2]);
  }
  std::vector<int> parent(N, -1);
  for (int n = 0; n < N; ++n)
    for (int c : m.nodes[n].children) parent[c] = n;
  std::vector<glm::mat4> g(N);
  std::vector<bool> done(N, false);
  for (int pass = 0; pass < N; ++pass)
    for (int n = 0; n < N; ++n) {
      if (done[n] || (parent[n] >= 0 && !done[parent[n]])) continue;
      const glm::mat4 local = glm::translate(glm::mat4(1.0f), t[n]) * glm::mat4_cast(r[n]);
      g[n] = parent[n] >= 0 ? g[parent[n]] * local : local;
      done[n] = true;
    }
  const tinygltf::Skin& skin = m.skins.at(0);
  const std::vector<float> ibm = accessor_data<float>(m, skin.inverseBindMatrices);
  std::vector<glm::mat4> joint(skin.joints.size());
  for (size_t k = 0; k < joint.size(); ++k) {
    glm::mat4 inv;
    std::memcpy(&inv[0][0], &ibm[16 * k], 16 * sizeof(float));
    joint[k] = g[skin.joints[k]] * inv;
  }
  const tinygltf::Primitive& p = m.meshes.at(0).primitives.at(0);
  const std::vector<float> pos = accessor_data<float>(m, p.attributes.at("POSITION"));
  const std::vector<uint16_t> ji = accessor_data<uint16_t>(m, p.attributes.at("JOINTS_0"));
  const std::vector<float> w = accessor_data<float>(m, p.attributes.at("WEIGHTS_0"));
  std::vector<Vec3> out(pos.size() / 3);
  for (size_t v = 0; v < out.size(); ++v) {
    glm::vec4 sum(0.0f);
    for (int k = 0; k < 4; ++k)
      sum += w[4 * v + k] * (joint[ji[4 * v + k]] * glm::vec4(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2], 1.0f));
    out[v] = Vec3(sum);
  }
  return out;
}

}  // namespace mofa::test
