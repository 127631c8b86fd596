#include "io/json_fields.h"

#include <algorithm>
#include <cmath>

#include "skeleton/skeleton.h"

namespace mofa::json_field {

void fail(const std::string& field, const std::string& what) { throw Error{field + ": " + what}; }

std::string sub(const std::string& field, const std::string& key) {
  return field.empty() ? key : field + "." + key;
}

std::string at(const std::string& field, size_t index) { return field + "[" + std::to_string(index) + "]"; }

void only(const json& j, const std::string& field, std::initializer_list<const char*> known) {
  if (!j.is_object()) fail(field.empty() ? "(top level)" : field, "expected a JSON object");
  for (const auto& item : j.items()) {
    if (std::none_of(known.begin(), known.end(), [&](const char* k) { return item.key() == k; }))
      fail(sub(field, item.key()), "unknown field");
  }
}

const json* find(const json& j, const char* key) {
  if (!j.is_object()) return nullptr;
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

const json& member(const json& j, const char* key, const std::string& field) {
  if (!j.is_object()) fail(field.empty() ? "(top level)" : field, "expected a JSON object");
  const json* v = find(j, key);
  if (!v) fail(sub(field, key), "missing");
  return *v;
}

float number(const json& j, const std::string& field) {
  if (!j.is_number()) fail(field, "expected a number, got " + j.dump());
  const double v = j.get<double>();
  if (!std::isfinite(v) || std::fabs(v) > 1e30) fail(field, j.dump() + " is not a finite number");
  return static_cast<float>(v);
}

int integer(const json& j, const std::string& field) {
  if (!j.is_number_integer()) fail(field, "expected an integer, got " + j.dump());
  if (j.is_number_unsigned() ? j.get<uint64_t>() > 1000000000ull
                             : (j.get<int64_t>() < -1000000000 || j.get<int64_t>() > 1000000000))
    fail(field, j.dump() + " out of range");
  return static_cast<int>(j.get<int64_t>());
}

uint64_t unsigned_integer(const json& j, const std::string& field) {
  if (!j.is_number_integer() || (!j.is_number_unsigned() && j.get<int64_t>() < 0))
    fail(field, "expected a non-negative integer, got " + j.dump());
  return j.get<uint64_t>();
}

bool boolean(const json& j, const std::string& field) {
  if (!j.is_boolean()) fail(field, "expected true or false, got " + j.dump());
  return j.get<bool>();
}

std::string string(const json& j, const std::string& field, const char* expected) {
  if (!j.is_string()) fail(field, std::string("expected ") + expected + ", got " + j.dump());
  return j.get<std::string>();
}

Vec3 vec3(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 3) fail(field, "expected [x, y, z]");
  return Vec3(number(j[0], at(field, 0)), number(j[1], at(field, 1)), number(j[2], at(field, 2)));
}

Quat quat(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 4) fail(field, "expected [w, x, y, z]");
  const Quat q(number(j[0], field), number(j[1], field), number(j[2], field), number(j[3], field));
  const float n = glm::length(q);
  if (!(n > 1e-6f) || !std::isfinite(n)) fail(field, "not a rotation (zero or non-finite length)");
  return q / n;
}

std::vector<int> joint_names(const json& j, const std::string& field, const Skeleton& skeleton) {
  if (!j.is_array() || j.empty()) fail(field, "expected joint names [\"UpperArm_R\", ...]");
  std::vector<int> joints;
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string name = string(j[i], at(field, i), "a joint name");
    const int index = skeleton.find(name);
    if (index < 0) fail(at(field, i), j[i].dump() + ": the skeleton has no such joint");
    joints.push_back(index);
  }
  std::sort(joints.begin(), joints.end());
  joints.erase(std::unique(joints.begin(), joints.end()), joints.end());
  return joints;
}

}  // namespace mofa::json_field
