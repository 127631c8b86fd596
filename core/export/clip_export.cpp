#include "export/clip_export.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <sstream>

#include "bvh/bvh.h"
#include "character/mannequin.h"
#include "io/file_io.h"

namespace mofa {
namespace {

constexpr double kMetresPerCm = 0.01;

// Appends typed data to the one buffer as its own 4-byte aligned view and
// returns the accessor's index.
class BufferBuilder {
 public:
  explicit BufferBuilder(tinygltf::Model* m) : m_(m) { m_->buffers.resize(1); }

  template <typename T>
  int add(const std::vector<T>& data, int component_type, int type, int target, size_t count,
          const std::vector<double>& min = {}, const std::vector<double>& max = {}) {
    std::vector<unsigned char>& buf = m_->buffers[0].data;
    while (buf.size() % 4) buf.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buf.size();
    view.byteLength = data.size() * sizeof(T);
    if (target) view.target = target;
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
    buf.insert(buf.end(), bytes, bytes + view.byteLength);
    m_->bufferViews.push_back(view);
    tinygltf::Accessor a;
    a.bufferView = static_cast<int>(m_->bufferViews.size()) - 1;
    a.componentType = component_type;
    a.type = type;
    a.count = count;
    a.minValues = min;
    a.maxValues = max;
    m_->accessors.push_back(a);
    return static_cast<int>(m_->accessors.size()) - 1;
  }

 private:
  tinygltf::Model* m_;
};

// Component-wise min and max of packed n-vectors.
void bounds(const std::vector<float>& v, int n, std::vector<double>* lo, std::vector<double>* hi) {
  lo->assign(n, 1e300);
  hi->assign(n, -1e300);
  for (size_t i = 0; i < v.size(); ++i) {
    (*lo)[i % n] = std::min<double>((*lo)[i % n], v[i]);
    (*hi)[i % n] = std::max<double>((*hi)[i % n], v[i]);
  }
}

Quat frame_of(const Character* c, int j);

// Node J: the character's mesh, skinned (skin 0) to nodes 0..J-1; the
// inverse bind matrices are the bind pose's (in the rig's own axes), which
// need not be the rest pose.
void add_body(const Character& c, tinygltf::Model* m, BufferBuilder* bb) {
  const int J = c.skeleton.num_joints();
  const float k = static_cast<float>(kMetresPerCm);
  std::vector<float> ibm;
  for (int j = 0; j < J; ++j) {
    const glm::mat4 bind = glm::translate(glm::mat4(1.0f), c.bind_positions[j] * k) *
                           glm::mat4_cast(c.bind_rotations[j] * frame_of(&c, j));
    const glm::mat4 inv = glm::inverse(bind);
    const float* p = &inv[0][0];
    ibm.insert(ibm.end(), p, p + 16);
  }
  tinygltf::Skin skin;
  skin.name = "Armature";
  skin.skeleton = 0;
  for (int j = 0; j < J; ++j) skin.joints.push_back(j);
  skin.inverseBindMatrices = bb->add(ibm, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, 0, J);
  m->skins.push_back(skin);

  const SkinnedMesh& mesh = c.mesh;
  const size_t V = mesh.num_vertices();
  std::vector<float> positions, normals, weights;
  std::vector<uint16_t> joints;
  for (size_t v = 0; v < V; ++v) {
    const Vec3 p = mesh.positions[v] * k, n = glm::normalize(mesh.normals[v]);
    positions.insert(positions.end(), {p.x, p.y, p.z});
    normals.insert(normals.end(), {n.x, n.y, n.z});
    joints.insert(joints.end(), mesh.joints[v].begin(), mesh.joints[v].end());
    weights.insert(weights.end(), mesh.weights[v].begin(), mesh.weights[v].end());
  }
  std::vector<double> lo, hi;
  bounds(positions, 3, &lo, &hi);
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] =
      bb->add(positions, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, V, lo, hi);
  prim.attributes["NORMAL"] =
      bb->add(normals, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, V);
  prim.attributes["JOINTS_0"] =
      bb->add(joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, V);
  prim.attributes["WEIGHTS_0"] =
      bb->add(weights, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, V);
  prim.indices = bb->add(mesh.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                         TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, mesh.indices.size());
  tinygltf::Material material;
  material.name = "Body";
  material.pbrMetallicRoughness.baseColorFactor = {0.78, 0.74, 0.66, 1.0};
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = 0.8;
  m->materials.push_back(material);
  prim.material = 0;
  tinygltf::Mesh gm;
  gm.name = c.name;
  gm.primitives.push_back(prim);
  m->meshes.push_back(gm);
  tinygltf::Node node;
  node.name = c.name;
  node.mesh = 0;
  node.skin = 0;
  m->nodes.push_back(node);
}

// Each joint's own axes (the rig's, else the skeleton's: identity).
Quat frame_of(const Character* c, int j) {
  return c && !c->joint_frames.empty() ? c->joint_frames[j] : Quat(1, 0, 0, 0);
}

bool build_gltf(const Clip& clip, const Character* character, tinygltf::Model* m, std::string* error) {
  std::string why;
  if (!clip.valid(&why) || clip.num_frames < 1) {
    *error = "the clip cannot be exported: " + (why.empty() ? std::string("it has no frames") : why);
    return false;
  }
  const Skeleton& sk = clip.skeleton;
  const int J = sk.num_joints();
  if (J > 65535) {
    *error = "the clip has more joints than glTF's 16-bit joint indices hold";
    return false;
  }
  if (character && !same_joints(character->skeleton, sk, &why)) {
    *error = "the clip is not on " + character->name + "'s skeleton: " + why;
    return false;
  }
  // The body: the character given, else the mannequin (a skeleton it
  // cannot fit exports bones and motion only).
  Character mannequin;
  const Character* body = character;
  if (!body && make_mannequin(sk, &mannequin, &why)) body = &mannequin;
  m->asset.version = "2.0";
  m->asset.generator = "MoFA Studio";
  BufferBuilder bb(m);

  // Skeleton nodes in the rig's own axes F: local translation F_parent^-1
  // offset, rest rotation F_parent^-1 F_j (identity without frames).
  const float k = static_cast<float>(kMetresPerCm);
  for (int j = 0; j < J; ++j) {
    const int parent = sk.parents[j];
    const Quat fp = parent >= 0 ? frame_of(body, parent) : Quat(1, 0, 0, 0);
    const glm::vec3 t = j == 0 ? clip.root_positions[0] * k : glm::inverse(fp) * sk.offsets[j] * k;
    const Quat r = glm::normalize(glm::inverse(fp) * frame_of(body, j));
    tinygltf::Node n;
    n.name = sk.names[j];
    n.translation = {t.x, t.y, t.z};
    if (!same_rotation(r, Quat(1, 0, 0, 0))) n.rotation = {r.x, r.y, r.z, r.w};
    m->nodes.push_back(n);
  }
  for (int j = 1; j < J; ++j) m->nodes[sk.parents[j]].children.push_back(j);
  if (body) add_body(*body, m, &bb);

  // Animation: key times, root translation, every joint's rotation, in the
  // rig's axes: F_parent^-1 q F_j.
  const int F = clip.num_frames;
  std::vector<float> times(F), root(3 * F);
  for (int f = 0; f < F; ++f) {
    times[f] = static_cast<float>(f / static_cast<double>(clip.fps));
    const glm::vec3 r = clip.root_positions[f] * k;
    root[3 * f] = r.x, root[3 * f + 1] = r.y, root[3 * f + 2] = r.z;
  }
  tinygltf::Animation anim;
  anim.name = "clip";
  const int input = bb.add(times, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, 0, F, {times.front()},
                           {times.back()});
  auto channel = [&](int node, const char* path, int output) {
    tinygltf::AnimationSampler s;
    s.input = input;
    s.output = output;
    s.interpolation = "LINEAR";
    anim.samplers.push_back(s);
    tinygltf::AnimationChannel c;
    c.sampler = static_cast<int>(anim.samplers.size()) - 1;
    c.target_node = node;
    c.target_path = path;
    anim.channels.push_back(c);
  };
  channel(0, "translation", bb.add(root, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 0, F));
  for (int j = 0; j < J; ++j) {
    const int parent = sk.parents[j];
    const Quat fp_inv = glm::inverse(parent >= 0 ? frame_of(body, parent) : Quat(1, 0, 0, 0)), fj = frame_of(body, j);
    std::vector<float> q(4 * F);
    for (int f = 0; f < F; ++f) {
      Quat r = glm::normalize(fp_inv * clip.frame_rotations(f)[j] * fj);
      // Keep consecutive keys in one hemisphere: LINEAR interpolates the
      // components, and q and -q are the same rotation.
      if (f > 0) {
        const float* prev = &q[4 * (f - 1)];
        if (prev[0] * r.x + prev[1] * r.y + prev[2] * r.z + prev[3] * r.w < 0.0f) r = -r;
      }
      q[4 * f] = r.x, q[4 * f + 1] = r.y, q[4 * f + 2] = r.z, q[4 * f + 3] = r.w;
    }
    channel(j, "rotation", bb.add(q, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, 0, F));
  }
  m->animations.push_back(anim);

  tinygltf::Scene scene;
  scene.name = "MoFA clip";
  scene.nodes = {0};
  if (body) scene.nodes.push_back(J);
  m->scenes.push_back(scene);
  m->defaultScene = 0;
  m->buffers[0].data.resize((m->buffers[0].data.size() + 3) / 4 * 4, 0);
  return true;
}

}  // namespace

bool gltf_bytes(const Clip& clip, const Character* character, bool binary, std::string* out, std::string* error) {
  tinygltf::Model m;
  if (!build_gltf(clip, character, &m, error)) return false;
  tinygltf::TinyGLTF writer;
  std::ostringstream s;
  if (!writer.WriteGltfSceneToStream(&m, s, /*prettyPrint=*/!binary, binary)) {
    *error = "tinygltf could not write the model";
    return false;
  }
  *out = s.str();
  return true;
}

bool export_clip(const Clip& clip, const std::string& path, std::string* error, const Character* character) {
  const std::string ext = lower_extension(path);
  std::string bytes;
  if (ext == ".glb" || ext == ".gltf") {
    if (!gltf_bytes(clip, character, ext == ".glb", &bytes, error)) {
      *error = path + ": " + *error;
      return false;
    }
  } else if (ext == ".bvh") {
    std::string why;
    if (!clip.valid(&why) || clip.num_frames < 1) {
      *error = path + ": the clip cannot be exported: " + (why.empty() ? std::string("it has no frames") : why);
      return false;
    }
    bytes = bvh_text(clip);
  } else {
    *error = path + ": unknown export format '" + ext + "' (use .glb, .gltf or .bvh)";
    return false;
  }
  return write_file_atomic(path, bytes, error);
}

}  // namespace mofa
