// Typed fields of a JSON file, each error naming the field's path
// ("keys[2].rotations[5]: expected [w, x, y, z]"). The readers throw
// json_field::Error; a file's reader catches it once and puts the file's
// name in front. Project files and request files read through these.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "math/rotation.h"

namespace mofa {
struct Skeleton;

namespace json_field {

using nlohmann::json;

struct Error {
  std::string message;  // "field: what is wrong"
};
[[noreturn]] void fail(const std::string& field, const std::string& what);

std::string sub(const std::string& field, const std::string& key);  // "a" + "b": "a.b"; "" + "b": "b"
std::string at(const std::string& field, size_t index);             // "a[3]"

// `j` is an object whose keys are all in `known`.
void only(const json& j, const std::string& field, std::initializer_list<const char*> known);
const json* find(const json& j, const char* key);                      // null when absent
const json& member(const json& j, const char* key, const std::string& field);  // "field.key: missing"

float number(const json& j, const std::string& field);  // finite, |v| <= 1e30
int integer(const json& j, const std::string& field);    // |v| <= 1e9
uint64_t unsigned_integer(const json& j, const std::string& field);
bool boolean(const json& j, const std::string& field);
std::string string(const json& j, const std::string& field, const char* expected);
Vec3 vec3(const json& j, const std::string& field);  // [x, y, z]
Quat quat(const json& j, const std::string& field);  // [w, x, y, z], normalised; zero rejected
// Joint names of `skeleton` as sorted, unique indices (a partial key's joints).
std::vector<int> joint_names(const json& j, const std::string& field, const Skeleton& skeleton);

}  // namespace json_field
}  // namespace mofa
