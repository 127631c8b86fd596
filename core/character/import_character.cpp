#include "character/import_character.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <map>
#include <set>

#include "bvh/bvh.h"
#include "character/mannequin.h"
#include "io/file_io.h"
#include "retarget/joint_map.h"

namespace mofa {
namespace {

glm::mat4 to_glm(const aiMatrix4x4& a) {
  glm::mat4 g;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) g[c][r] = a[r][c];
  return g;
}

glm::mat4 global_of(const aiNode* n) {
  glm::mat4 m(1.0f);
  for (; n; n = n->mParent) m = to_glm(n->mTransformation) * m;
  return m;
}

// The rotation of an affine matrix with its scale taken out.
Quat rotation_of(const glm::mat4& m) {
  Mat3 r(m);
  for (int c = 0; c < 3; ++c) r[c] = glm::normalize(r[c]);
  // Orthonormalise (a sheared or mirrored matrix has no rotation to keep).
  r[2] = glm::normalize(glm::cross(r[0], r[1]));
  r[1] = glm::cross(r[2], r[0]);
  return quat_from_mat3(r);
}

bool is_ancestor(const aiNode* a, const aiNode* n) {
  for (const aiNode* k = n->mParent; k; k = k->mParent)
    if (k == a) return true;
  return false;
}

bool load_bvh_character(const std::string& path, Character* out, std::string* error) {
  Clip rig;
  if (!load_bvh_clip(path, &rig, error)) return false;
  if (!make_mannequin(rig.skeleton, out, error)) return *error = path + ": " + *error, false;
  out->name = std::filesystem::path(path).stem().string();
  return true;
}

// A key track's value at time t: held before the first key and after the
// last, `mix`ed between the two around t.
template <typename Key, typename Mix>
auto sample(const Key* keys, unsigned n, double t, Mix mix) -> decltype(keys[0].mValue) {
  unsigned k = 0;
  while (k < n && keys[k].mTime <= t) ++k;
  if (k == 0) return keys[0].mValue;
  if (k == n) return keys[n - 1].mValue;
  const double span = keys[k].mTime - keys[k - 1].mTime;
  return mix(keys[k - 1].mValue, keys[k].mValue, span > 0 ? static_cast<float>((t - keys[k - 1].mTime) / span) : 0.0f);
}

aiVector3D lerp(const aiVector3D& a, const aiVector3D& b, float u) { return a + (b - a) * u; }

aiQuaternion slerp(const aiQuaternion& a, const aiQuaternion& b, float u) {
  aiQuaternion q;
  aiQuaternion::Interpolate(q, a, b, u);
  return q.Normalize();
}

// The scene's first animation as a clip on c's skeleton (the joints'
// nodes, in order), sampled at the rate of its keys (30 fps when it has one
// key): each frame's file-global transforms through `fix`, then core's
// rotations G = O F^-1 of the rig's own axes F.
bool sample_animation(const aiScene* scene, const std::vector<const aiNode*>& nodes, const glm::mat4& fix,
                      const Character& c, Clip* out, std::string* why) {
  if (scene->mNumAnimations == 0) return *why = "no animation", false;
  const aiAnimation* a = scene->mAnimations[0];
  const double tps = a->mTicksPerSecond > 0 ? a->mTicksPerSecond : 25.0;
  const int J = static_cast<int>(nodes.size());
  std::vector<const aiNodeAnim*> channel(J, nullptr);
  for (unsigned i = 0; i < a->mNumChannels; ++i)
    for (int j = 0; j < J; ++j)
      if (nodes[j]->mName == a->mChannels[i]->mNodeName) channel[j] = a->mChannels[i];
  double fps = 30.0;
  for (const aiNodeAnim* ch : channel) {
    if (!ch || ch->mNumRotationKeys < 2) continue;
    const double dt = (ch->mRotationKeys[1].mTime - ch->mRotationKeys[0].mTime) / tps;
    if (dt > 0) fps = std::clamp(std::round(1.0 / dt), 1.0, 240.0);
    break;
  }
  const double seconds = std::max(0.0, a->mDuration / tps);
  // 100,000 frames (55 min at 30 fps): a broken duration must not ask for gigabytes.
  if (!(seconds * fps < 1e5)) return *why = "the animation is longer than 100,000 frames", false;
  const int F = static_cast<int>(std::floor(seconds * fps + 1e-6)) + 1;
  const glm::mat4 above = nodes[0]->mParent ? global_of(nodes[0]->mParent) : glm::mat4(1.0f);
  Clip clip;
  clip.skeleton = c.skeleton;
  clip.fps = static_cast<float>(fps);
  clip.num_frames = F;
  clip.rotations.resize(static_cast<size_t>(F) * J);
  clip.root_positions.resize(F);
  std::vector<glm::mat4> global(J);
  std::vector<Quat> g(J);
  for (int f = 0; f < F; ++f) {
    const double t = f / fps * tps;
    Quat* local = clip.frame_rotations(f);
    for (int j = 0; j < J; ++j) {
      aiVector3D scale, position;
      aiQuaternion rotation;
      nodes[j]->mTransformation.Decompose(scale, rotation, position);
      if (const aiNodeAnim* ch = channel[j]) {
        if (ch->mNumPositionKeys) position = sample(ch->mPositionKeys, ch->mNumPositionKeys, t, lerp);
        if (ch->mNumRotationKeys) rotation = sample(ch->mRotationKeys, ch->mNumRotationKeys, t, slerp);
        if (ch->mNumScalingKeys) scale = sample(ch->mScalingKeys, ch->mNumScalingKeys, t, lerp);
      }
      const glm::mat4 m = glm::translate(glm::mat4(1.0f), Vec3(position.x, position.y, position.z)) *
                          glm::mat4_cast(glm::normalize(Quat(rotation.w, rotation.x, rotation.y, rotation.z))) *
                          glm::scale(glm::mat4(1.0f), Vec3(scale.x, scale.y, scale.z));
      const int parent = c.skeleton.parents[j];
      global[j] = (parent >= 0 ? global[parent] : above) * m;
      const glm::mat4 world = fix * global[j];
      g[j] = glm::normalize(rotation_of(world) * glm::inverse(c.joint_frames[j]));
      local[j] = parent >= 0 ? glm::normalize(glm::inverse(g[parent]) * g[j]) : g[j];
      if (j == 0) clip.root_positions[f] = Vec3(world[3]);
    }
  }
  if (!clip.valid(why)) return false;
  *out = std::move(clip);
  return true;
}

const aiScene* read_scene(Assimp::Importer* importer, const std::string& path) {
  importer->SetPropertyInteger(AI_CONFIG_PP_LBW_MAX_WEIGHTS, 4);
  return importer->ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                      aiProcess_LimitBoneWeights | aiProcess_GenSmoothNormals |
                                      aiProcess_SortByPType | aiProcess_ValidateDataStructure);
}

// assimp 5.2 dies on some malformed files (our fuzzer found a GLB that
// segfaults its glTF reader), which would take the editor with it: each file
// is read first in a forked child, and only one the child read to the end
// (a scene or an error) is read here. Reading is deterministic, so the
// second read ends the same way. A child that dies or runs past 30 s: false.
bool survives_assimp(const std::string& path, std::string* why) {
  const pid_t child = fork();
  if (child < 0) return true;  // no process to spare: read as before
  if (child == 0) {
    Assimp::Importer importer;
    _exit(read_scene(&importer, path) ? 0 : 2);  // no destructors or atexit of the parent's state
  }
  int status = 0;
  for (int waited_ms = 0;; waited_ms += 5) {
    const pid_t done = waitpid(child, &status, WNOHANG);
    if (done == child) break;
    if (done < 0) return true;
    if (waited_ms >= 30000) {
      kill(child, SIGKILL);
      waitpid(child, &status, 0);
      return *why = "assimp did not finish reading it in 30 s", false;
    }
    usleep(5000);
  }
  if (WIFEXITED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 2)) return true;
  *why = WIFSIGNALED(status) ? "assimp crashed reading it (signal " + std::to_string(WTERMSIG(status)) + "): the file is malformed"
                             : "assimp crashed reading it: the file is malformed";
  return false;
}

// load_character, and with `animation` its first animation too.
bool import_file(const std::string& path, Character* out, Clip* animation, std::vector<std::string>* warnings,
                 std::string* error) {
  auto fail = [&](const std::string& why) {
    *error = path + ": " + why;
    return false;
  };
  std::string crashed;
  if (!survives_assimp(path, &crashed)) return fail(crashed);
  Assimp::Importer importer;
  const aiScene* scene = read_scene(&importer, path);
  if (!scene || !scene->mRootNode) {
    std::string why = importer.GetErrorString();  // assimp's may span lines: one line, as every error here
    for (char& ch : why)
      if (ch == '\n' || ch == '\r') ch = ' ';
    return fail(why.empty() ? "not a file assimp can read" : why);
  }

  // The bones every skinned mesh names, and their nodes.
  std::map<std::string, const aiNode*> bone_nodes;
  int skinned = 0, unskinned = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    if (mesh->mNumBones == 0) {
      ++unskinned;
      continue;
    }
    ++skinned;
    for (unsigned b = 0; b < mesh->mNumBones; ++b) {
      const std::string name = mesh->mBones[b]->mName.C_Str();
      const aiNode* node = scene->mRootNode->FindNode(mesh->mBones[b]->mName);
      if (!node) return fail("bone '" + name + "' has no node in the hierarchy");
      bone_nodes[name] = node;
    }
  }
  if (skinned == 0) return fail("no skinned mesh (a character needs a mesh bound to bones)");
  if (unskinned) warnings->push_back(std::to_string(unskinned) + " mesh(es) not bound to bones left out");

  // The skeleton: the nodes from the top bone (or the nearest node above
  // every top bone) down to each bone, depth first.
  std::vector<const aiNode*> tops;
  for (const auto& [name, node] : bone_nodes) {
    bool under_bone = false;
    for (const auto& [other, o] : bone_nodes) under_bone |= o != node && is_ancestor(o, node);
    if (!under_bone) tops.push_back(node);
  }
  const aiNode* root = tops.front();
  for (const aiNode* t : tops)
    while (root != t && !is_ancestor(root, t)) root = root->mParent;
  std::set<const aiNode*> wanted;
  for (const auto& [name, node] : bone_nodes)
    for (const aiNode* k = node; k; k = k->mParent) {
      wanted.insert(k);
      if (k == root) break;
    }
  Skeleton sk;
  std::vector<const aiNode*> nodes;
  std::vector<glm::mat4> rest;  // each joint's global transform, file units and axes
  std::map<const aiNode*, int> joint_of;
  std::vector<std::pair<const aiNode*, int>> stack{{root, -1}};
  while (!stack.empty()) {
    const auto [n, parent] = stack.back();
    stack.pop_back();
    const int j = sk.num_joints();
    if (j >= kMaxCharacterJoints)
      return fail("more than " + std::to_string(kMaxCharacterJoints) + " joints (the viewport skins up to that many)");
    std::string name = n->mName.C_Str();
    if (name.empty()) name = "joint" + std::to_string(j);
    sk.names.push_back(name);
    sk.parents.push_back(parent);
    nodes.push_back(n);
    rest.push_back(global_of(n));
    joint_of[n] = j;
    for (unsigned c = n->mNumChildren; c-- > 0;)
      if (wanted.count(n->mChildren[c])) stack.push_back({n->mChildren[c], j});
  }
  const int J = sk.num_joints();

  // Vertices where the rest pose puts them (G(bone) * offset, blended), so
  // whatever space a format's offsets are in, the mesh lands on its bones.
  SkinnedMesh mesh;
  std::vector<std::vector<std::pair<float, int>>> influences;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    if (am->mNumBones == 0 || !(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
    std::vector<std::vector<std::pair<float, int>>> w(am->mNumVertices);
    std::vector<glm::mat4> skin(am->mNumBones);
    for (unsigned b = 0; b < am->mNumBones; ++b) {
      const aiBone* bone = am->mBones[b];
      const int j = joint_of.at(bone_nodes.at(bone->mName.C_Str()));
      skin[b] = rest[j] * to_glm(bone->mOffsetMatrix);
      for (unsigned k = 0; k < bone->mNumWeights; ++k) {
        const aiVertexWeight& vw = bone->mWeights[k];
        if (vw.mVertexId >= am->mNumVertices || !(vw.mWeight >= 0.0f))
          return fail("mesh '" + std::string(am->mName.C_Str()) + "': a weight out of range");
        if (vw.mWeight > 0.0f) w[vw.mVertexId].push_back({vw.mWeight, static_cast<int>(b)});
      }
    }
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      glm::mat4 m4(0.0f);
      float sum = 0.0f;
      for (const auto& [weight, b] : w[v]) m4 += weight * skin[b], sum += weight;
      if (sum <= 0.0f) m4 = global_of(scene->mRootNode), sum = 1.0f;  // unweighted: stays put, bound to the root below
      m4 /= sum;
      const aiVector3D& p = am->mVertices[v];
      const aiVector3D n = am->mNormals ? am->mNormals[v] : aiVector3D(0, 1, 0);
      mesh.positions.push_back(Vec3(m4 * glm::vec4(p.x, p.y, p.z, 1.0f)));
      mesh.normals.push_back(glm::normalize(Mat3(m4) * Vec3(n.x, n.y, n.z)));
      std::vector<std::pair<float, int>> joints;
      for (const auto& [weight, b] : w[v]) joints.push_back({weight, joint_of.at(bone_nodes.at(am->mBones[b]->mName.C_Str()))});
      influences.push_back(joints);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) mesh.indices.push_back(base + face.mIndices[k]);
    }
  }

  // Core's axes and units: up from the hips to the head (snapped to the
  // nearest axis), then centimetres from the height.
  std::vector<Vec3> at(J);
  for (int j = 0; j < J; ++j) at[j] = Vec3(rest[j][3]);
  // File-space offsets for now: the body parts need the bones' lengths.
  sk.offsets.resize(J);
  for (int j = 0; j < J; ++j) sk.offsets[j] = sk.parents[j] >= 0 ? at[j] - at[sk.parents[j]] : at[j];
  sk.end_sites.assign(J, Vec3(0.0f));
  sk.has_end_site.assign(J, 0);
  std::vector<BodyPart> parts = body_parts(sk, nullptr);
  const auto hips = std::find(parts.begin(), parts.end(), BodyPart::kHips);
  auto head = std::find(parts.begin(), parts.end(), BodyPart::kHead);
  if (head == parts.end()) head = std::find(parts.begin(), parts.end(), BodyPart::kNeck);
  glm::mat4 fix(1.0f);
  if (hips != parts.end() && head != parts.end()) {
    const Vec3 up = at[head - parts.begin()] - at[hips - parts.begin()];
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (std::fabs(up[k]) > std::fabs(up[axis])) axis = k;
    Vec3 file_up(0.0f);
    file_up[axis] = up[axis] > 0 ? 1.0f : -1.0f;
    if (axis != 1 || up[axis] < 0) {
      warnings->push_back(std::string("up is the file's ") + (up[axis] < 0 ? "-" : "+") + "XYZ"[axis] + " axis");
      fix = glm::mat4_cast(shortest_arc(file_up, Vec3(0, 1, 0)));
    }
  } else {
    warnings->push_back("no hips and head among the joint names: taking the file's +Y as up");
  }
  float lo = 1e30f, hi = -1e30f;
  for (const Vec3& p : mesh.positions) {
    const float y = Vec3(fix * glm::vec4(p, 1.0f)).y;
    lo = std::min(lo, y), hi = std::max(hi, y);
  }
  const float height = hi - lo;
  if (!(height > 0.0f) || !std::isfinite(height)) return fail("the mesh has no height");
  float unit = 1.0f;
  const char* unit_name = "centimetres";
  if (height < 5.0f) unit = 100.0f, unit_name = "metres";
  else if (height > 1000.0f) unit = 0.1f, unit_name = "millimetres";
  char note[96];
  std::snprintf(note, sizeof note, "%.4g units tall: read as %s", height, unit_name);
  warnings->push_back(note);
  fix = glm::scale(glm::mat4(1.0f), Vec3(unit)) * fix;

  Character c;
  c.name = std::filesystem::path(path).stem().string();
  c.bind_positions.resize(J);
  c.bind_rotations.assign(J, Quat(1, 0, 0, 0));
  c.joint_frames.resize(J);
  for (int j = 0; j < J; ++j) {
    const glm::mat4 g = fix * rest[j];
    c.bind_positions[j] = Vec3(g[3]);
    c.joint_frames[j] = rotation_of(g);
  }
  for (int j = 0; j < J; ++j)
    sk.offsets[j] = sk.parents[j] >= 0 ? c.bind_positions[j] - c.bind_positions[sk.parents[j]] : c.bind_positions[j];
  c.skeleton = sk;
  const Mat3 fix3 = Mat3(fix);
  int unweighted = 0, unnormalised = 0;
  mesh.joints.resize(mesh.positions.size());
  mesh.weights.resize(mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    mesh.positions[v] = Vec3(fix * glm::vec4(mesh.positions[v], 1.0f));
    mesh.normals[v] = glm::normalize(fix3 * mesh.normals[v]);
    std::vector<std::pair<float, int>>& inf = influences[v];
    float given = 0.0f;  // weights that do not sum to 1 would pull the vertex toward the origin: normalised
    for (const auto& [weight, j] : inf) given += weight;
    unnormalised += given > 0.0f && std::fabs(given - 1.0f) > 1e-3f;
    std::sort(inf.begin(), inf.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    if (inf.size() > 4) inf.resize(4);
    float sum = 0.0f;
    for (const auto& [weight, j] : inf) sum += weight;
    if (sum <= 0.0f) inf = {{1.0f, 0}}, sum = 1.0f, ++unweighted;
    for (int k = 0; k < 4; ++k) {
      mesh.joints[v][k] = static_cast<uint16_t>(k < static_cast<int>(inf.size()) ? inf[k].second : 0);
      mesh.weights[v][k] = k < static_cast<int>(inf.size()) ? inf[k].first / sum : 0.0f;
    }
  }
  if (unweighted) warnings->push_back(std::to_string(unweighted) + " vertices bound to no bone follow the root");
  if (unnormalised)
    warnings->push_back(std::to_string(unnormalised) + " vertices' weights did not sum to 1: normalised");
  c.mesh = std::move(mesh);
  std::string why;
  if (!c.valid(&why)) return fail(why);
  if (animation && !sample_animation(scene, nodes, fix, c, animation, &why)) return fail(why);
  *out = std::move(c);
  return true;
}

}  // namespace

bool load_character(const std::string& path, Character* out, std::vector<std::string>* warnings,
                    std::string* error) {
  if (lower_extension(path) == ".bvh") return load_bvh_character(path, out, error);
  return import_file(path, out, nullptr, warnings, error);
}

bool load_character_clip(const std::string& path, Clip* out, std::vector<std::string>* warnings,
                         std::string* error) {
  if (lower_extension(path) == ".bvh") return load_bvh_clip(path, out, error);
  Character c;
  return import_file(path, &c, out, warnings, error);
}

}  // namespace mofa
