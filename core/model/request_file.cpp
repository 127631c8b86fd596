#include "model/request_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bvh/bvh.h"
#include "clip/heading.h"
#include "retarget/body_groups.h"
#include "io/file_io.h"
#include "io/json_fields.h"

namespace mofa {
namespace {

using nlohmann::json;

using json_field::fail;
using json_field::find;
using json_field::integer;
using json_field::number;
using json_field::only;
using json_field::sub;
// BVH files a request refers to, each read once, relative to the request.
class BvhCache {
 public:
  BvhCache(std::string dir, const Skeleton& skeleton) : dir_(std::move(dir)), skeleton_(skeleton) {}

  const Clip& get(const std::string& name, const std::string& field) {
    const auto it = clips_.find(name);
    if (it != clips_.end()) return it->second;
    const std::filesystem::path p(name);
    const std::string path = p.is_absolute() ? name : (std::filesystem::path(dir_) / p).string();
    Clip clip;
    std::string error;
    if (!load_bvh_clip(path, &clip, &error)) fail(field, error);
    if (clip.num_joints() != skeleton_.num_joints()) {
      fail(field, path + " has " + std::to_string(clip.num_joints()) + " joints, the model's skeleton " +
                     std::to_string(skeleton_.num_joints()));
    }
    for (int j = 0; j < clip.num_joints(); ++j) {
      if (clip.skeleton.names[j] != skeleton_.names[j]) {
        fail(field, path + ": joint " + std::to_string(j) + " is '" + clip.skeleton.names[j] +
                       "', the model's skeleton has '" + skeleton_.names[j] + "' there");
      }
    }
    return clips_.emplace(name, std::move(clip)).first->second;
  }

 private:
  std::string dir_;
  const Skeleton& skeleton_;
  std::map<std::string, Clip> clips_;
};

Keyframe parse_keyframe(const json& j, const std::string& field, const Skeleton& skeleton, BvhCache& bvhs) {
  only(j, field, {"frame", "rotations", "pose", "root", "heading", "joints"});
  Keyframe k;
  const json* frame = find(j, "frame");
  if (!frame) fail(sub(field, "frame"), "missing");
  k.frame = integer(*frame, sub(field, "frame"));
  const json* rotations = find(j, "rotations");
  const json* pose = find(j, "pose");
  if ((rotations != nullptr) == (pose != nullptr))
    fail(field, "give exactly one of \"rotations\" and \"pose\"");
  const size_t J = static_cast<size_t>(skeleton.num_joints());
  if (rotations) {
    const std::string f = sub(field, "rotations");
    if (!rotations->is_array() || rotations->size() != J) {
      fail(f, "expected " + std::to_string(J) +
                 " quaternions [w, x, y, z], one per joint of the model's skeleton");
    }
    for (size_t i = 0; i < J; ++i) {
      const json& q = (*rotations)[i];
      const std::string fq = f + "[" + std::to_string(i) + "]";
      if (!q.is_array() || q.size() != 4) fail(fq, "expected [w, x, y, z] (" + skeleton.names[i] + ")");
      const Quat r(number(q[0], fq), number(q[1], fq), number(q[2], fq), number(q[3], fq));
      if (!(glm::length(r) > 1e-6f)) fail(fq, "a zero quaternion (" + skeleton.names[i] + ")");
      k.local_rotations.push_back(glm::normalize(r));
    }
  } else {
    const std::string f = sub(field, "pose");
    only(*pose, f, {"bvh", "frame"});
    const json* file = find(*pose, "bvh");
    const json* src = find(*pose, "frame");
    if (!file || !file->is_string()) fail(sub(f, "bvh"), "expected a file name");
    if (!src) fail(sub(f, "frame"), "missing");
    const Clip& clip = bvhs.get(file->get<std::string>(), sub(f, "bvh"));
    const int n = integer(*src, sub(f, "frame"));
    if (n < 0 || n >= clip.num_frames) {
      fail(sub(f, "frame"), std::to_string(n) + " out of range [0, " + std::to_string(clip.num_frames) +
                               ") of " + file->get<std::string>());
    }
    k.local_rotations.assign(clip.frame_rotations(n), clip.frame_rotations(n) + clip.num_joints());
  }
  if (const json* heading = find(j, "heading")) {
    // Turn the whole pose about the vertical so it faces `heading`.
    const float want = number(*heading, sub(field, "heading"));
    const float have = heading_of(skeleton, heading_axis(skeleton), k.local_rotations.data());
    k.local_rotations[0] = glm::normalize(quat_from_yaw(wrap_angle(want - have)) * k.local_rotations[0]);
  }
  const json* root = find(j, "root");
  k.has_root = root != nullptr;
  if (root) k.root_position = json_field::vec3(*root, sub(field, "root"));
  if (const json* joints = find(j, "joints")) {
    const std::string f = sub(field, "joints");
    if (joints->is_string()) {
      BodyGroup g;
      if (!parse_body_group(joints->get<std::string>(), &g))
        fail(f, joints->dump() + " is not a body part (left_arm, right_arm, arms, upper_body, legs)");
      k.joints = body_group_joints(skeleton, g);
      if (k.joints.empty()) fail(f, "the model's skeleton has no " + joints->get<std::string>());
    } else if (joints->is_array()) {
      k.joints = json_field::joint_names(*joints, f, skeleton);
    } else {
      fail(f, "expected joint names [\"UpperArm_R\", ...] or a body part (\"right_arm\")");
    }
    if (root) fail(sub(field, "root"), "a partial key (joints) leaves the root free; give no root");
    if (static_cast<int>(k.joints.size()) == skeleton.num_joints()) k.joints.clear();  // every joint: a whole key
  }
  return k;
}

PathPoint parse_path_point(const json& j, const std::string& field) {
  only(j, field, {"frame", "x", "z", "y", "heading"});
  PathPoint p;
  for (const char* key : {"frame", "x", "z"}) {
    if (!find(j, key)) fail(sub(field, key), "missing");
  }
  p.frame = integer(j["frame"], sub(field, "frame"));
  p.x = number(j["x"], sub(field, "x"));
  p.z = number(j["z"], sub(field, "z"));
  if (const json* y = find(j, "y")) p.has_height = true, p.y = number(*y, sub(field, "y"));
  if (const json* h = find(j, "heading"))
    p.has_heading = true, p.heading = number(*h, sub(field, "heading"));
  return p;
}

GenerateRequest parse_request(const json& j, const std::string& dir, const Skeleton& skeleton) {
  only(j, "",
              {"frames", "sampler", "steps", "seed", "exact_keyframes", "exact_path", "blend_seconds",
               "path_guidance", "path_fit_seconds", "candidates", "path", "keyframes"});
  GenerateRequest r;
  if (const json* v = find(j, "frames")) r.frames = integer(*v, "frames");
  if (const json* v = find(j, "steps")) r.steps = integer(*v, "steps");
  if (const json* v = find(j, "candidates")) r.candidates = integer(*v, "candidates");
  if (const json* v = find(j, "sampler")) {
    if (!v->is_string()) fail("sampler", "expected a string (dpmpp, ddim, ddpm)");
    r.sampler = v->get<std::string>();
  }
  if (const json* v = find(j, "seed")) r.seed = json_field::unsigned_integer(*v, "seed");
  if (const json* v = find(j, "exact_path")) r.exact_path = json_field::boolean(*v, "exact_path");
  if (const json* v = find(j, "blend_seconds")) r.blend_seconds = number(*v, "blend_seconds");
  if (const json* v = find(j, "path_guidance")) r.path_guidance = number(*v, "path_guidance");
  if (const json* v = find(j, "path_fit_seconds")) r.path_fit_seconds = number(*v, "path_fit_seconds");
  if (const json* v = find(j, "exact_keyframes")) r.exact_keyframes = json_field::boolean(*v, "exact_keyframes");
  if (const json* v = find(j, "path")) {
    if (!v->is_array()) fail("path", "expected an array of points");
    for (size_t i = 0; i < v->size(); ++i)
      r.path.push_back(parse_path_point((*v)[i], "path[" + std::to_string(i) + "]"));
  }
  if (const json* v = find(j, "keyframes")) {
    if (!v->is_array()) fail("keyframes", "expected an array of keyframes");
    BvhCache bvhs(dir, skeleton);
    for (size_t i = 0; i < v->size(); ++i) {
      r.keyframes.push_back(parse_keyframe((*v)[i], "keyframes[" + std::to_string(i) + "]", skeleton, bvhs));
    }
  }
  return r;
}

}  // namespace

bool read_request_file(const std::string& path, const Skeleton& skeleton, GenerateRequest* out,
                       std::string* error) {
  std::string text, e;
  if (!read_file(path, &text, &e)) {
    if (error) *error = e;
    return false;
  }
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    if (error) *error = path + ": not valid JSON: " + e.what();
    return false;
  }
  try {
    *out = parse_request(j, std::filesystem::path(path).parent_path().string(), skeleton);
  } catch (const json_field::Error& e) {
    if (error) *error = path + ": " + e.message;
    return false;
  }
  return true;
}

}  // namespace mofa
