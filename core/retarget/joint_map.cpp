#include "retarget/joint_map.h"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>

#include "io/file_io.h"
#include "retarget/topology.h"

namespace mofa {
namespace {

constexpr int kParts = static_cast<int>(BodyPart::kToesR) + 1;
const char* const kPartNames[kParts] = {
    "none",        "hips",       "spine",        "chest",     "neck",      "head",    "shoulder.L", "upper_arm.L",
    "lower_arm.L", "hand.L",     "upper_leg.L",  "lower_leg.L", "foot.L",  "toes.L",  "shoulder.R", "upper_arm.R",
    "lower_arm.R", "hand.R",     "upper_leg.R",  "lower_leg.R", "foot.R",  "toes.R"};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() > tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// A joint name without its tool's decoration: the side (L, R or 0) and the
// base, lower case, letters only ("mixamorig:LeftForeArm" -> L "forearm",
// "upper_arm.L" -> L "upperarm", "LHipJoint" -> L "hipjoint", "Spine1" ->
// "spine").
struct Name {
  char side = 0;
  std::string base;
};

Name parse_name(const std::string& raw) {
  std::string s = raw.substr(raw.find_last_of(':') == std::string::npos ? 0 : raw.find_last_of(':') + 1);
  for (const char* tool : {"DEF-", "ORG-", "MCH-", "joint_", "Bip01 ", "Bip01_"})
    if (s.rfind(tool, 0) == 0) s = s.substr(std::string(tool).size());
  Name n;
  // CMU's "LHipJoint", "RThumb": one capital side letter before a capital.
  if (s.size() > 2 && (s[0] == 'L' || s[0] == 'R') && std::isupper(static_cast<unsigned char>(s[1])) &&
      std::islower(static_cast<unsigned char>(s[2]))) {
    n.side = s[0];
    s = s.substr(1);
  }
  std::string l = lower(s);
  for (const auto& [tail, side] : std::initializer_list<std::pair<const char*, char>>{
           {".left", 'L'}, {"_left", 'L'}, {".right", 'R'}, {"_right", 'R'}, {".l", 'L'}, {"_l", 'L'}, {" l", 'L'},
           {"-l", 'L'}, {".r", 'R'}, {"_r", 'R'}, {" r", 'R'}, {"-r", 'R'}}) {
    if (!n.side && ends_with(l, tail)) n.side = side, l.resize(l.size() - std::string(tail).size());
  }
  for (const auto& [head, side] : std::initializer_list<std::pair<const char*, char>>{
           {"left", 'L'}, {"right", 'R'}, {"l_", 'L'}, {"r_", 'R'}, {"l.", 'L'}, {"r.", 'R'}}) {
    if (!n.side && l.rfind(head, 0) == 0 && l.size() > std::string(head).size())
      n.side = side, l = l.substr(std::string(head).size());
  }
  for (char c : l)
    if (std::isalpha(static_cast<unsigned char>(c))) n.base += c;
  return n;
}

BodyPart sided(char side, BodyPart left) {
  if (side == 0) return BodyPart::kNone;
  return side == 'L' ? left : static_cast<BodyPart>(static_cast<int>(left) + 8);  // R parts follow L's in order
}

// The part a name says, spine and chest aside (the chain decides those).
BodyPart part_from_name(const Name& n) {
  auto is = [&](std::initializer_list<const char*> bases) {
    return std::any_of(bases.begin(), bases.end(), [&](const char* b) { return n.base == b; });
  };
  if (!n.side) {
    if (is({"hips", "hip", "pelvis"})) return BodyPart::kHips;
    if (is({"neck"})) return BodyPart::kNeck;
    if (is({"head"})) return BodyPart::kHead;
    return BodyPart::kNone;
  }
  if (is({"shoulder", "clavicle", "collar", "clav"})) return sided(n.side, BodyPart::kShoulderL);
  if (is({"upperarm", "arm", "uparm"})) return sided(n.side, BodyPart::kUpperArmL);
  if (is({"forearm", "lowerarm", "elbow"})) return sided(n.side, BodyPart::kLowerArmL);
  if (is({"hand", "wrist"})) return sided(n.side, BodyPart::kHandL);
  if (is({"upleg", "upperleg", "thigh"})) return sided(n.side, BodyPart::kUpperLegL);
  if (is({"leg", "lowerleg", "shin", "calf", "knee"})) return sided(n.side, BodyPart::kLowerLegL);
  if (is({"foot", "ankle"})) return sided(n.side, BodyPart::kFootL);
  if (is({"toebase", "toe", "toes", "ball"})) return sided(n.side, BodyPart::kToesL);
  return BodyPart::kNone;
}

}  // namespace

const char* body_part_name(BodyPart p) { return kPartNames[static_cast<int>(p)]; }

std::vector<Vec3> rest_positions(const Skeleton& sk) {
  const std::vector<Quat> identity(sk.num_joints(), Quat(1, 0, 0, 0));
  std::vector<Vec3> p(sk.num_joints());
  forward_kinematics(sk, identity.data(), sk.num_joints() > 0 ? sk.offsets[0] : Vec3(0.0f), p.data(), nullptr);
  return p;
}

std::vector<BodyPart> body_parts(const Skeleton& sk, std::vector<std::string>* warnings,
                                 const std::vector<Vec3>* pose, bool* sides_known) {
  const int n = sk.num_joints();
  std::vector<BodyPart> parts(n, BodyPart::kNone);
  auto holder = [&](BodyPart p) {
    const auto it = std::find(parts.begin(), parts.end(), p);
    return it == parts.end() ? -1 : static_cast<int>(it - parts.begin());
  };
  auto claim = [&](int j, BodyPart p) {
    if (p == BodyPart::kNone) return;
    if (const int h = holder(p); h >= 0) {
      if (warnings)
        warnings->push_back("joints '" + sk.names[h] + "' and '" + sk.names[j] + "' both look like the " +
                            body_part_name(p) + "; '" + sk.names[h] + "' is used");
      return;
    }
    parts[j] = p;
  };
  for (int j = 0; j < n; ++j) claim(j, part_from_name(parse_name(sk.names[j])));
  // What the names left, from the shape: by the rest pose's sides, or the
  // standing pose's where the rest pose cannot tell them.
  const std::vector<BodyPart> named = parts;
  std::vector<std::string> notes;
  bool sides = !sk.valid() || parts_from_topology(sk, rest_positions(sk), &parts, &notes);
  if (!sides && pose && static_cast<int>(pose->size()) == n) {
    parts = named, notes.clear();
    sides = parts_from_topology(sk, *pose, &parts, &notes);
  }
  if (warnings) warnings->insert(warnings->end(), notes.begin(), notes.end());
  if (sides_known) *sides_known = sides;
  // Spine and chest from the chain hips .. neck: every tool numbers its
  // spine joints differently (CMU LowerBack/Spine/Spine1, Mixamo
  // Spine/Spine1/Spine2, ours Spine/Chest).
  const int hips = holder(BodyPart::kHips), neck = holder(BodyPart::kNeck);
  std::vector<int> chain;  // from the neck's parent down to the hips' child
  for (int j = neck >= 0 ? sk.parents[neck] : -1; j >= 0 && j != hips; j = sk.parents[j]) chain.push_back(j);
  if (hips >= 0 && neck >= 0 && !chain.empty() && sk.parents[chain.back()] == hips) {
    claim(chain.front(), BodyPart::kChest);
    if (chain.size() > 1) claim(chain.back(), BodyPart::kSpine);
  }
  return parts;
}

bool auto_joint_map(const Skeleton& source, const Skeleton& target, JointMap* map,
                    std::vector<std::string>* warnings, std::string* error, const std::vector<Vec3>* source_pose,
                    const std::vector<Vec3>* target_pose) {
  bool source_sides = true, target_sides = true;
  const std::vector<BodyPart> src = body_parts(source, warnings, source_pose, &source_sides),
                              dst = body_parts(target, warnings, target_pose, &target_sides);
  // A target without hips, spine and legs would be left frozen: refused.
  std::string lacking;
  auto lack = [&](const char* what) { lacking += (lacking.empty() ? "" : ", ") + std::string(what); };
  for (BodyPart p : {BodyPart::kHips, BodyPart::kUpperLegL, BodyPart::kLowerLegL, BodyPart::kFootL,
                     BodyPart::kUpperLegR, BodyPart::kLowerLegR, BodyPart::kFootR})
    if (std::find(dst.begin(), dst.end(), p) == dst.end()) lack(body_part_name(p));
  if (std::find(dst.begin(), dst.end(), BodyPart::kSpine) == dst.end() &&
      std::find(dst.begin(), dst.end(), BodyPart::kChest) == dst.end())
    lack("spine");
  if (!lacking.empty()) {
    *error = "found no " + lacking +
             " in the target skeleton, by name or by its shape (hips where two legs and a spine meet); write the "
             "map by hand (mofa retarget --map M.json, docs/file-formats.md)";
    return false;
  }
  if (!source_sides || !target_sides) {
    *error = std::string("cannot tell the ") + (source_sides ? "target" : "source") +
             " skeleton's left from its right (its names follow no known scheme and its pose does not show "
             "them); write the map by hand (mofa retarget --map M.json)";
    return false;
  }
  std::vector<int> source_of_part(kParts, -1);
  for (int j = 0; j < source.num_joints(); ++j)
    if (src[j] != BodyPart::kNone) source_of_part[static_cast<int>(src[j])] = j;
  JointMap m;
  m.source_of.assign(target.num_joints(), -1);
  std::string missing;
  for (int t = 0; t < target.num_joints(); ++t) {
    if (dst[t] == BodyPart::kNone) continue;
    m.source_of[t] = source_of_part[static_cast<int>(dst[t])];
    if (m.source_of[t] >= 0) continue;
    const BodyPart p = dst[t];
    const bool needed = p == BodyPart::kHips || (p >= BodyPart::kUpperArmL && p <= BodyPart::kFootL) ||
                        (p >= BodyPart::kUpperArmR && p <= BodyPart::kFootR);
    if (needed) {
      missing += (missing.empty() ? "" : ", ") + std::string(body_part_name(p)) + " (for " + target.names[t] + ")";
    } else if (warnings) {
      warnings->push_back(target.names[t] + ": no " + body_part_name(p) +
                          " in the source; not driven (it spans the driven joints around it, else keeps its rest pose)");
    }
  }
  if (!missing.empty()) {
    *error = "the source skeleton has no joint, by name or by its shape, for the " + missing +
             "; write the map by hand (mofa retarget --map M.json, docs/file-formats.md)";
    return false;
  }
  *map = std::move(m);
  return true;
}

int driven_joints(const JointMap& map) {
  return static_cast<int>(std::count_if(map.source_of.begin(), map.source_of.end(), [](int s) { return s >= 0; }));
}

std::string joint_map_json(const Skeleton& source, const Skeleton& target, const JointMap& map) {
  nlohmann::ordered_json m = nlohmann::ordered_json::object();
  for (int t = 0; t < target.num_joints(); ++t)
    m[target.names[t]] = map.source_of[t] >= 0 ? nlohmann::ordered_json(source.names[map.source_of[t]]) : nullptr;
  return nlohmann::ordered_json{{"map", m}}.dump(1) + "\n";
}

bool parse_joint_map(const std::string& text, const Skeleton& source, const Skeleton& target, JointMap* map,
                     std::string* error) {
  JointMap m;
  m.source_of.assign(target.num_joints(), -1);
  std::vector<bool> seen(target.num_joints(), false);
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (!j.is_object() || !j.contains("map") || !j["map"].is_object())
      return *error = "expected {\"map\": {\"TargetJoint\": \"SourceJoint\" or null, ...}}", false;
    for (const auto& [name, value] : j["map"].items()) {
      const int t = target.find(name);
      if (t < 0) return *error = "map: '" + name + "' is not a joint of the target skeleton", false;
      seen[t] = true;
      if (value.is_null()) continue;
      if (!value.is_string()) return *error = "map." + name + ": a source joint's name or null", false;
      m.source_of[t] = source.find(value.get<std::string>());
      if (m.source_of[t] < 0)
        return *error = "map." + name + ": '" + value.get<std::string>() + "' is not a joint of the source skeleton",
               false;
    }
  } catch (const nlohmann::json::exception& e) {
    return *error = std::string("not valid JSON: ") + e.what(), false;
  }
  for (int t = 0; t < target.num_joints(); ++t)
    if (!seen[t]) return *error = "map: no entry for the target joint '" + target.names[t] + "'", false;
  *map = std::move(m);
  return true;
}

bool read_joint_map(const std::string& path, const Skeleton& source, const Skeleton& target, JointMap* map,
                    std::string* error) {
  std::string text;
  if (!read_file(path, &text, error)) return false;
  if (!parse_joint_map(text, source, target, map, error)) return *error = path + ": " + *error, false;
  return true;
}

}  // namespace mofa
