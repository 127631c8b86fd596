#include "export/clip_export.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <sstream>

#include "bvh/bvh.h"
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

struct BodyMesh {
  std::vector<float> positions, normals, weights;
  std::vector<uint16_t> joints;
  std::vector<uint32_t> indices;

  // A box from a to b (bind pose, metres), every vertex bound to `joint`.
  void add_box(const glm::vec3& a, const glm::vec3& b, float half_width, int joint) {
    const glm::vec3 d = b - a;
    const float len = glm::length(d);
    if (len < 1e-6f) return;
    const glm::vec3 y = d / len;
    const glm::vec3 helper = std::fabs(y.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 x = glm::normalize(glm::cross(helper, y)) * half_width;
    const glm::vec3 z = glm::normalize(glm::cross(x, y)) * half_width;
    // Six faces, four vertices each (flat normals).
    const glm::vec3 corners[8] = {a - x - z, a + x - z, a + x + z, a - x + z, b - x - z, b + x - z, b + x + z, b - x + z};
    const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
    for (const auto& f : faces) {
      const glm::vec3 n = glm::normalize(glm::cross(corners[f[1]] - corners[f[0]], corners[f[2]] - corners[f[0]]));
      const uint32_t base = static_cast<uint32_t>(positions.size() / 3);
      for (int k = 0; k < 4; ++k) {
        const glm::vec3& p = corners[f[k]];
        positions.insert(positions.end(), {p.x, p.y, p.z});
        normals.insert(normals.end(), {n.x, n.y, n.z});
        joints.insert(joints.end(), {static_cast<uint16_t>(joint), 0, 0, 0});
        weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
      }
      indices.insert(indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  }
};

bool build_gltf(const Clip& clip, tinygltf::Model* m, std::string* error) {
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
  m->asset.version = "2.0";
  m->asset.generator = "MoFA Studio";
  BufferBuilder bb(m);

  // Skeleton nodes and the bind pose (identity rotations: global = sum of offsets).
  std::vector<glm::vec3> rest(J);
  for (int j = 0; j < J; ++j) {
    const glm::vec3 off = sk.offsets[j] * static_cast<float>(kMetresPerCm);
    rest[j] = sk.parents[j] >= 0 ? rest[sk.parents[j]] + off : off;
    tinygltf::Node n;
    n.name = sk.names[j];
    const glm::vec3 t = j == 0 ? clip.root_positions[0] * static_cast<float>(kMetresPerCm) : off;
    n.translation = {t.x, t.y, t.z};
    m->nodes.push_back(n);
  }
  for (int j = 1; j < J; ++j) m->nodes[sk.parents[j]].children.push_back(j);

  // Skin: inverse bind matrices (column-major) undo the rest translation.
  std::vector<float> ibm;
  for (int j = 0; j < J; ++j) {
    const glm::mat4 inv = glm::translate(glm::mat4(1.0f), -rest[j]);
    const float* p = &inv[0][0];
    ibm.insert(ibm.end(), p, p + 16);
  }
  tinygltf::Skin skin;
  skin.name = "Armature";
  skin.skeleton = 0;
  for (int j = 0; j < J; ++j) skin.joints.push_back(j);
  skin.inverseBindMatrices = bb.add(ibm, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, 0, J);
  m->skins.push_back(skin);

  // Body mesh: a box per bone, bound to the bone's parent joint.
  BodyMesh body;
  for (int j = 0; j < J; ++j) {
    const int p = sk.parents[j];
    if (p >= 0) {
      const float len = glm::length(rest[j] - rest[p]);
      body.add_box(rest[p], rest[j], std::clamp(0.12f * len, 0.015f, 0.05f), p);
    }
    if (sk.has_end_site[j]) {
      const glm::vec3 tip = rest[j] + sk.end_sites[j] * static_cast<float>(kMetresPerCm);
      body.add_box(rest[j], tip, std::clamp(0.12f * glm::length(tip - rest[j]), 0.015f, 0.05f), j);
    }
  }
  if (body.positions.empty()) {
    *error = "the skeleton has no bones to build a body from";
    return false;
  }
  std::vector<double> lo, hi;
  bounds(body.positions, 3, &lo, &hi);
  const size_t verts = body.positions.size() / 3;
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] =
      bb.add(body.positions, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, verts, lo, hi);
  prim.attributes["NORMAL"] =
      bb.add(body.normals, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, verts);
  prim.attributes["JOINTS_0"] = bb.add(body.joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4,
                                       TINYGLTF_TARGET_ARRAY_BUFFER, verts);
  prim.attributes["WEIGHTS_0"] =
      bb.add(body.weights, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, verts);
  prim.indices = bb.add(body.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                        TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, body.indices.size());
  tinygltf::Material material;
  material.name = "Body";
  material.pbrMetallicRoughness.baseColorFactor = {0.78, 0.74, 0.66, 1.0};
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = 0.8;
  m->materials.push_back(material);
  prim.material = 0;
  tinygltf::Mesh mesh;
  mesh.name = "Body";
  mesh.primitives.push_back(prim);
  m->meshes.push_back(mesh);
  tinygltf::Node body_node;
  body_node.name = "Body";
  body_node.mesh = 0;
  body_node.skin = 0;
  m->nodes.push_back(body_node);

  // Animation: key times, root translation, every joint's rotation.
  const int F = clip.num_frames;
  std::vector<float> times(F), root(3 * F);
  for (int f = 0; f < F; ++f) {
    times[f] = static_cast<float>(f / static_cast<double>(clip.fps));
    const glm::vec3 r = clip.root_positions[f] * static_cast<float>(kMetresPerCm);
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
    std::vector<float> q(4 * F);
    for (int f = 0; f < F; ++f) {
      Quat r = glm::normalize(clip.frame_rotations(f)[j]);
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
  scene.nodes = {0, J};
  m->scenes.push_back(scene);
  m->defaultScene = 0;
  m->buffers[0].data.resize((m->buffers[0].data.size() + 3) / 4 * 4, 0);
  return true;
}

std::string extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

}  // namespace

bool gltf_bytes(const Clip& clip, bool binary, std::string* out, std::string* error) {
  tinygltf::Model m;
  if (!build_gltf(clip, &m, error)) return false;
  tinygltf::TinyGLTF writer;
  std::ostringstream s;
  if (!writer.WriteGltfSceneToStream(&m, s, /*prettyPrint=*/!binary, binary)) {
    *error = "tinygltf could not write the model";
    return false;
  }
  *out = s.str();
  return true;
}

bool export_clip(const Clip& clip, const std::string& path, std::string* error) {
  const std::string ext = extension(path);
  std::string bytes;
  if (ext == ".glb" || ext == ".gltf") {
    if (!gltf_bytes(clip, ext == ".glb", &bytes, error)) {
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
