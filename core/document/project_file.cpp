#include "document/project_file.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bvh/bvh.h"
#include "document/edits.h"
#include "document/document_data.h"
#include "io/file_io.h"
#include "io/json_fields.h"
#include "skeleton/skeleton_json.h"

namespace mofa {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using json_field::boolean;
using json_field::fail;
using json_field::integer;
using json_field::member;
using json_field::number;

json quat_json(const Quat& q) { return json::array({q.w, q.x, q.y, q.z}); }
json vec3_json(const Vec3& v) { return json::array({v.x, v.y, v.z}); }

std::shared_ptr<const Clip> clip_from(const json& j, const std::string& field) {
  auto c = std::make_shared<Clip>();
  std::string e;
  if (!skeleton_from_json(member(j, "skeleton", field), &c->skeleton, &e)) fail(field + ".skeleton", e);
  c->fps = number(member(j, "fps", field), field + ".fps");
  const json& root = member(j, "root", field);
  const json& rot = member(j, "rotations", field);
  if (!root.is_array() || !rot.is_array()) fail(field, "root and rotations must be arrays");
  c->num_frames = static_cast<int>(root.size());
  if (rot.size() != root.size() * static_cast<size_t>(c->num_joints()))
    fail(field + ".rotations", std::to_string(rot.size()) + " rotations for " + std::to_string(root.size()) +
                                  " frames of " + std::to_string(c->num_joints()) + " joints");
  for (size_t i = 0; i < root.size(); ++i)
    c->root_positions.push_back(json_field::vec3(root[i], field + ".root[" + std::to_string(i) + "]"));
  for (size_t i = 0; i < rot.size(); ++i)
    c->rotations.push_back(json_field::quat(rot[i], field + ".rotations[" + std::to_string(i) + "]"));
  if (!c->valid(&e)) fail(field, e);
  return c;
}

void read_settings(const json& s, const std::string& field, DocumentSettings* out) {
  if (!s.is_object()) fail(field, "expected an object");
  for (auto it = s.begin(); it != s.end(); ++it) {
    const std::string k = it.key(), f = field.empty() ? k : field + "." + k;
    const json& v = it.value();
    if (k == "frames")
      out->frames = integer(v, f);
    else if (k == "fps")
      out->fps = number(v, f);
    else if (k == "seed")
      out->seed = json_field::unsigned_integer(v, f);
    else if (k == "sampler")
      out->sampler = json_field::string(v, f, "a sampler name");
    else if (k == "steps")
      out->steps = integer(v, f);
    else if (k == "candidates")
      out->candidates = integer(v, f);
    else if (k == "exact_path")
      out->exact_path = boolean(v, f);
    else if (k == "path_mode")
      out->path_mode = json_field::string(v, f, "\"spline\" or \"waypoints\"");
    else if (k == "stand_at_end")
      out->stand_at_end = boolean(v, f);
    else if (k == "lock_feet")
      out->lock_feet = boolean(v, f);
    else if (k == "exact_keyframes")
      out->exact_keyframes = boolean(v, f);
    else if (!field.empty())
      fail(f, "unknown field");
  }
}

}  // namespace

json clip_to_json(const Clip& c) {
  json rot = json::array(), root = json::array();
  for (const Quat& q : c.rotations) rot.push_back(quat_json(q));
  for (const Vec3& p : c.root_positions) root.push_back(vec3_json(p));
  return {{"fps", c.fps}, {"skeleton", skeleton_to_json(c.skeleton)}, {"root", root}, {"rotations", rot}};
}

bool clip_from_json(const json& j, const std::string& field, std::shared_ptr<const Clip>* out,
                    std::string* error) {
  try {
    *out = clip_from(j, field);
    return true;
  } catch (const json_field::Error& f) {
    *error = f.message;
  } catch (const std::exception& x) {
    *error = field + ": " + x.what();
  }
  return false;
}

json project_to_json(const DocumentData& d, const std::string& project_dir) {
  const DocumentSettings& s = d.settings;
  json path = json::array(), keys = json::array();
  for (const PathPoint& p : d.path) {
    json jp = {{"frame", p.frame}, {"x", p.x}, {"z", p.z}};
    if (p.has_height) jp["y"] = p.y;
    if (p.has_heading) jp["heading"] = p.heading;
    path.push_back(jp);
  }
  for (const Keyframe& k : d.keys) {
    json rot = json::array();
    for (const Quat& q : k.local_rotations) rot.push_back(quat_json(q));
    json jk = {{"frame", k.frame}, {"rotations", rot}};
    if (k.has_root) jk["root"] = vec3_json(k.root_position);
    if (!k.joints.empty() && d.rig) {  // a partial key, by joint name
      json names = json::array();
      for (int j : k.joints) names.push_back(d.rig->names[j]);
      jk["joints"] = names;
    }
    keys.push_back(jk);
  }
  json j = {{"mofa_project", kProjectVersion},
            {"settings",
             {{"frames", s.frames},
              {"fps", s.fps},
              {"seed", s.seed},
              {"sampler", s.sampler},
              {"steps", s.steps},
              {"candidates", s.candidates},
              {"exact_keyframes", s.exact_keyframes},
              {"exact_path", s.exact_path},
              {"path_mode", s.path_mode},
              {"stand_at_end", s.stand_at_end},
              {"lock_feet", s.lock_feet}}},
            {"rig", d.rig ? skeleton_to_json(*d.rig) : json()},
            {"path", path},
            {"keys", keys}};
  // Files beside or below the project are saved relative to it, so a moved
  // folder still opens.
  auto portable = [&](const std::string& path) {
    if (project_dir.empty()) return path;
    std::error_code ec;
    const fs::path rel = fs::path(path).lexically_relative(fs::absolute(project_dir, ec));
    return fs::path(path).is_absolute() && !rel.empty() && *rel.begin() != ".." ? rel.string() : path;
  };
  if (!d.reference_path.empty()) j["reference"] = portable(d.reference_path);
  if (!d.character_path.empty() && d.character) {
    j["character"] = portable(d.character_path);
    j["character_map"] = json::parse(joint_map_json(*d.rig, d.character->skeleton, d.character_map))["map"];
  }
  if (d.generated) j["generated"] = clip_to_json(*d.generated);
  if (!d.generated_contacts.empty()) j["generated_contacts"] = d.generated_contacts;
  return j;
}

bool project_from_json(const json& j, const std::string& file, DocumentData* out, std::string* error,
                       std::vector<std::string>* warnings) {
  DocumentData d;
  try {
    if (!j.is_object()) fail("(top level)", "expected an object");
    const int version = integer(member(j, "mofa_project", "(top level)"), "mofa_project");
    if (version < 1) fail("mofa_project", "version " + std::to_string(version) + " is not a project version");
    if (version > kProjectVersion)
      fail("mofa_project", "version " + std::to_string(version) + " is newer than this editor reads (" +
                              std::to_string(kProjectVersion) + ")");
    if (version == 1) {
      read_settings(j, "", &d.settings);  // v1: settings at the top level
    } else if (j.contains("settings")) {
      read_settings(j["settings"], "settings", &d.settings);
    }
    auto rig = std::make_shared<Skeleton>();
    std::string e;
    if (!skeleton_from_json(member(j, "rig", "(top level)"), rig.get(), &e)) fail("rig", e);
    d.rig = rig;
    if (j.contains("path")) {
      const json& path = j["path"];
      if (!path.is_array()) fail("path", "expected an array");
      for (size_t i = 0; i < path.size(); ++i) {
        const std::string f = "path[" + std::to_string(i) + "]";
        PathPoint p;
        p.frame = integer(member(path[i], "frame", f), f + ".frame");
        p.x = number(member(path[i], "x", f), f + ".x");
        p.z = number(member(path[i], "z", f), f + ".z");
        if (path[i].contains("y")) {
          p.has_height = true;
          p.y = number(path[i]["y"], f + ".y");
        }
        if (path[i].contains("heading")) {
          p.has_heading = true;
          p.heading = number(path[i]["heading"], f + ".heading");
        }
        d.path.push_back(p);
      }
    }
    if (j.contains("keys")) {
      const json& keys = j["keys"];
      if (!keys.is_array()) fail("keys", "expected an array");
      for (size_t i = 0; i < keys.size(); ++i) {
        const std::string f = "keys[" + std::to_string(i) + "]";
        Keyframe k;
        k.frame = integer(member(keys[i], "frame", f), f + ".frame");
        k.has_root = keys[i].contains("root");
        if (k.has_root) k.root_position = json_field::vec3(keys[i]["root"], f + ".root");
        const json& rot = member(keys[i], "rotations", f);
        if (!rot.is_array()) fail(f + ".rotations", "expected an array");
        for (size_t r = 0; r < rot.size(); ++r)
          k.local_rotations.push_back(json_field::quat(rot[r], f + ".rotations[" + std::to_string(r) + "]"));
        if (keys[i].contains("joints")) k.joints = json_field::joint_names(keys[i]["joints"], f + ".joints", *d.rig);
        d.keys.push_back(std::move(k));
      }
    }
    if (j.contains("reference")) {
      if (!j["reference"].is_string()) fail("reference", "expected a file name");
      d.reference_path = j["reference"].get<std::string>();
      fs::path ref(d.reference_path);
      if (ref.is_relative()) ref = fs::path(file).parent_path() / ref;
      std::error_code ec;
      d.reference_path =
          fs::absolute(ref, ec).lexically_normal().string();  // a later Save As may move the project
      auto clip = std::make_shared<Clip>();
      std::string note;
      if (d.rig && load_reference_clip(ref.string(), *d.rig, clip.get(), &note, &e)) {
        d.reference = clip;
      } else if (warnings) {
        warnings->push_back(file + ": reference not loaded: " + e);
      }
    }
    if (j.contains("character")) {
      if (!j["character"].is_string()) fail("character", "expected a file name");
      fs::path path(j["character"].get<std::string>());
      if (path.is_relative()) path = fs::path(file).parent_path() / path;
      std::error_code ec;
      d.character_path = fs::absolute(path, ec).lexically_normal().string();
      auto c = std::make_shared<Character>();
      std::vector<std::string> notes;
      if (d.rig && load_document_character(path.string(), *d.rig, c.get(), &d.character_map, &notes, &e)) {
        d.character = c;
        if (j.contains("character_map") &&
            !parse_joint_map(json{{"map", j["character_map"]}}.dump(), *d.rig, c->skeleton, &d.character_map, &e))
          fail("character_map", e);
      } else if (warnings) {
        warnings->push_back(file + ": character not loaded: " + e);
      }
    }
    if (j.contains("generated")) d.generated = clip_from(j["generated"], "generated");
    if (j.contains("generated_contacts")) {
      const json& c = j["generated_contacts"];
      if (!c.is_array()) fail("generated_contacts", "expected an array");
      for (const json& v : c)
        d.generated_contacts.push_back(number(v, "generated_contacts"));
    }
  } catch (const json_field::Error& f) {
    *error = file + ": " + f.message;
    return false;
  } catch (const std::exception& x) {  // nlohmann type errors we did not foresee
    *error = file + ": " + x.what();
    return false;
  }
  std::string why;
  if (!validate_document(d, &why)) {
    *error = file + ": " + why;
    return false;
  }
  if (!relock(&d, &why) && warnings) warnings->push_back(file + ": feet not locked: " + why);
  *out = std::move(d);
  return true;
}

bool save_project(const std::string& path, const DocumentData& data, std::string* error) {
  std::string why;
  if (!validate_document(data, &why)) {
    *error = path + ": not saved: " + why;
    return false;
  }
  std::error_code ec;
  const std::string dir = fs::absolute(path, ec).parent_path().string();
  return write_file_atomic(path, project_to_json(data, dir).dump(1) + "\n", error);
}

bool load_project(const std::string& path, DocumentData* out, std::string* error,
                  std::vector<std::string>* warnings) {
  std::string text;
  if (!read_file(path, &text, error)) return false;
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse errors and number overflow (1e400)
    *error = path + ": not valid JSON: " + e.what();
    return false;
  }
  return project_from_json(j, path, out, error, warnings);
}

}  // namespace mofa
