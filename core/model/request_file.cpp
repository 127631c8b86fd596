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

namespace mofa {
namespace {

using nlohmann::json;

// Structural problems inside the parser; read_request_file adds the path.
struct RequestError {
  std::string message;
};

[[noreturn]] void bad(const std::string& field, const std::string& message) {
  throw RequestError{field + ": " + message};
}

void only_fields(const json& j, const std::string& field, std::initializer_list<const char*> known) {
  if (!j.is_object()) bad(field.empty() ? "request" : field, "expected a JSON object");
  for (const auto& item : j.items()) {
    bool ok = false;
    for (const char* k : known) ok = ok || item.key() == k;
    if (!ok) bad((field.empty() ? "" : field + ".") + item.key(), "unknown field");
  }
}

std::string sub(const std::string& field, const std::string& key) {
  return field.empty() ? key : field + "." + key;
}

const json* find(const json& j, const char* key) {
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

int get_int(const json& j, const std::string& field) {
  if (!j.is_number_integer()) bad(field, "expected an integer, got " + j.dump());
  if (j.is_number_unsigned() ? j.get<uint64_t>() > 1000000000ull
                             : (j.get<int64_t>() < -1000000000 || j.get<int64_t>() > 1000000000)) {
    bad(field, j.dump() + " out of range");
  }
  return static_cast<int>(j.get<int64_t>());
}

float get_float(const json& j, const std::string& field) {
  if (!j.is_number()) bad(field, "expected a number, got " + j.dump());
  const double v = j.get<double>();
  if (!std::isfinite(v) || std::fabs(v) > 1e30) bad(field, j.dump() + " is not a finite number");
  return static_cast<float>(v);
}

Vec3 get_vec3(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 3) bad(field, "expected [x, y, z]");
  return Vec3(get_float(j[0], field + "[0]"), get_float(j[1], field + "[1]"), get_float(j[2], field + "[2]"));
}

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
    if (!load_bvh_clip(path, &clip, &error)) bad(field, error);
    if (clip.num_joints() != skeleton_.num_joints()) {
      bad(field, path + " has " + std::to_string(clip.num_joints()) + " joints, the model's skeleton " +
                     std::to_string(skeleton_.num_joints()));
    }
    for (int j = 0; j < clip.num_joints(); ++j) {
      if (clip.skeleton.names[j] != skeleton_.names[j]) {
        bad(field, path + ": joint " + std::to_string(j) + " is '" + clip.skeleton.names[j] +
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
  only_fields(j, field, {"frame", "rotations", "pose", "root", "heading", "joints"});
  Keyframe k;
  const json* frame = find(j, "frame");
  if (!frame) bad(sub(field, "frame"), "missing");
  k.frame = get_int(*frame, sub(field, "frame"));
  const json* rotations = find(j, "rotations");
  const json* pose = find(j, "pose");
  if ((rotations != nullptr) == (pose != nullptr))
    bad(field, "give exactly one of \"rotations\" and \"pose\"");
  const size_t J = static_cast<size_t>(skeleton.num_joints());
  if (rotations) {
    const std::string f = sub(field, "rotations");
    if (!rotations->is_array() || rotations->size() != J) {
      bad(f, "expected " + std::to_string(J) +
                 " quaternions [w, x, y, z], one per joint of the model's skeleton");
    }
    for (size_t i = 0; i < J; ++i) {
      const json& q = (*rotations)[i];
      const std::string fq = f + "[" + std::to_string(i) + "]";
      if (!q.is_array() || q.size() != 4) bad(fq, "expected [w, x, y, z] (" + skeleton.names[i] + ")");
      const Quat r(get_float(q[0], fq), get_float(q[1], fq), get_float(q[2], fq), get_float(q[3], fq));
      if (!(glm::length(r) > 1e-6f)) bad(fq, "a zero quaternion (" + skeleton.names[i] + ")");
      k.local_rotations.push_back(glm::normalize(r));
    }
  } else {
    const std::string f = sub(field, "pose");
    only_fields(*pose, f, {"bvh", "frame"});
    const json* file = find(*pose, "bvh");
    const json* src = find(*pose, "frame");
    if (!file || !file->is_string()) bad(sub(f, "bvh"), "expected a file name");
    if (!src) bad(sub(f, "frame"), "missing");
    const Clip& clip = bvhs.get(file->get<std::string>(), sub(f, "bvh"));
    const int n = get_int(*src, sub(f, "frame"));
    if (n < 0 || n >= clip.num_frames) {
      bad(sub(f, "frame"), std::to_string(n) + " out of range [0, " + std::to_string(clip.num_frames) +
                               ") of " + file->get<std::string>());
    }
    k.local_rotations.assign(clip.frame_rotations(n), clip.frame_rotations(n) + clip.num_joints());
  }
  if (const json* heading = find(j, "heading")) {
    // Turn the whole pose about the vertical so it faces `heading`.
    const float want = get_float(*heading, sub(field, "heading"));
    const float have = heading_of(skeleton, heading_axis(skeleton), k.local_rotations.data());
    k.local_rotations[0] = glm::normalize(quat_from_yaw(wrap_angle(want - have)) * k.local_rotations[0]);
  }
  const json* root = find(j, "root");
  k.has_root = root != nullptr;
  if (root) k.root_position = get_vec3(*root, sub(field, "root"));
  if (const json* joints = find(j, "joints")) {
    const std::string f = sub(field, "joints");
    if (joints->is_string()) {
      BodyGroup g;
      if (!parse_body_group(joints->get<std::string>(), &g))
        bad(f, joints->dump() + " is not a body part (left_arm, right_arm, arms, upper_body, legs)");
      k.joints = body_group_joints(skeleton, g);
      if (k.joints.empty()) bad(f, "the model's skeleton has no " + joints->get<std::string>());
    } else if (joints->is_array() && !joints->empty()) {
      for (size_t i = 0; i < joints->size(); ++i) {
        const json& n = (*joints)[i];
        const std::string fi = f + "[" + std::to_string(i) + "]";
        if (!n.is_string()) bad(fi, "expected a joint name");
        const int index = skeleton.find(n.get<std::string>());
        if (index < 0) bad(fi, n.dump() + ": the model's skeleton has no such joint");
        k.joints.push_back(index);
      }
      std::sort(k.joints.begin(), k.joints.end());
      k.joints.erase(std::unique(k.joints.begin(), k.joints.end()), k.joints.end());
    } else {
      bad(f, "expected joint names [\"UpperArm_R\", ...] or a body part (\"right_arm\")");
    }
    if (root) bad(sub(field, "root"), "a partial key (joints) leaves the root free; give no root");
    if (static_cast<int>(k.joints.size()) == skeleton.num_joints()) k.joints.clear();  // every joint: a whole key
  }
  return k;
}

PathPoint parse_path_point(const json& j, const std::string& field) {
  only_fields(j, field, {"frame", "x", "z", "y", "heading"});
  PathPoint p;
  for (const char* key : {"frame", "x", "z"}) {
    if (!find(j, key)) bad(sub(field, key), "missing");
  }
  p.frame = get_int(j["frame"], sub(field, "frame"));
  p.x = get_float(j["x"], sub(field, "x"));
  p.z = get_float(j["z"], sub(field, "z"));
  if (const json* y = find(j, "y")) p.has_height = true, p.y = get_float(*y, sub(field, "y"));
  if (const json* h = find(j, "heading"))
    p.has_heading = true, p.heading = get_float(*h, sub(field, "heading"));
  return p;
}

GenerateRequest parse_request(const json& j, const std::string& dir, const Skeleton& skeleton) {
  only_fields(j, "",
              {"frames", "sampler", "steps", "seed", "exact_keyframes", "exact_path", "blend_seconds",
               "path_guidance", "path_fit_seconds", "candidates", "path", "keyframes"});
  GenerateRequest r;
  if (const json* v = find(j, "frames")) r.frames = get_int(*v, "frames");
  if (const json* v = find(j, "steps")) r.steps = get_int(*v, "steps");
  if (const json* v = find(j, "candidates")) r.candidates = get_int(*v, "candidates");
  if (const json* v = find(j, "sampler")) {
    if (!v->is_string()) bad("sampler", "expected a string (dpmpp, ddim, ddpm)");
    r.sampler = v->get<std::string>();
  }
  if (const json* v = find(j, "seed")) {
    if (!v->is_number_integer() || (!v->is_number_unsigned() && v->get<int64_t>() < 0)) {
      bad("seed", "expected a non-negative integer, got " + v->dump());
    }
    r.seed = v->get<uint64_t>();
  }
  if (const json* v = find(j, "exact_path")) {
    if (!v->is_boolean()) bad("exact_path", "expected true or false");
    r.exact_path = v->get<bool>();
  }
  if (const json* v = find(j, "blend_seconds")) r.blend_seconds = get_float(*v, "blend_seconds");
  if (const json* v = find(j, "path_guidance")) r.path_guidance = get_float(*v, "path_guidance");
  if (const json* v = find(j, "path_fit_seconds")) r.path_fit_seconds = get_float(*v, "path_fit_seconds");
  if (const json* v = find(j, "exact_keyframes")) {
    if (!v->is_boolean()) bad("exact_keyframes", "expected true or false");
    r.exact_keyframes = v->get<bool>();
  }
  if (const json* v = find(j, "path")) {
    if (!v->is_array()) bad("path", "expected an array of points");
    for (size_t i = 0; i < v->size(); ++i)
      r.path.push_back(parse_path_point((*v)[i], "path[" + std::to_string(i) + "]"));
  }
  if (const json* v = find(j, "keyframes")) {
    if (!v->is_array()) bad("keyframes", "expected an array of keyframes");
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
  } catch (const RequestError& e) {
    if (error) *error = path + ": " + e.message;
    return false;
  }
  return true;
}

}  // namespace mofa
