#include "skeleton/skeleton_json.h"

#include <cmath>

namespace mofa {
namespace {

bool fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

nlohmann::json vec3_json(const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

// Three finite numbers.
bool read_vec3(const nlohmann::json& j, const std::string& field, Vec3* out, std::string* error) {
  if (!j.is_array() || j.size() != 3) return fail(error, field + ": expected 3 numbers");
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_number()) return fail(error, field + ": expected 3 numbers");
    const double v = j[k].get<double>();
    if (!std::isfinite(v) || std::fabs(v) > 1e30)
      return fail(error, field + ": " + j[k].dump() + " is not finite");
    (*out)[k] = static_cast<float>(v);
  }
  return true;
}

}  // namespace

nlohmann::json skeleton_to_json(const Skeleton& s) {
  nlohmann::json joints = nlohmann::json::array();
  for (int j = 0; j < s.num_joints(); ++j) {
    nlohmann::json joint = {
        {"name", s.names[j]}, {"parent", s.parents[j]}, {"offset", vec3_json(s.offsets[j])}};
    if (s.has_end_site[j]) joint["end_site"] = vec3_json(s.end_sites[j]);
    joints.push_back(std::move(joint));
  }
  return nlohmann::json{{"joints", std::move(joints)}};
}

bool skeleton_from_json(const nlohmann::json& j, Skeleton* out, std::string* error) {
  if (!j.is_object()) return fail(error, "skeleton: expected a JSON object");
  for (const auto& item : j.items()) {
    if (item.key() != "joints") return fail(error, "skeleton." + item.key() + ": unknown field");
  }
  const auto joints = j.find("joints");
  if (joints == j.end()) return fail(error, "skeleton.joints: missing");
  if (!joints->is_array() || joints->empty())
    return fail(error, "skeleton.joints: expected a non-empty array");

  Skeleton s;
  for (size_t i = 0; i < joints->size(); ++i) {
    const nlohmann::json& joint = (*joints)[i];
    const std::string field = "skeleton.joints[" + std::to_string(i) + "]";
    if (!joint.is_object()) return fail(error, field + ": expected an object");
    for (const auto& item : joint.items()) {
      const std::string& k = item.key();
      if (k != "name" && k != "parent" && k != "offset" && k != "end_site") {
        return fail(error, field + "." + k + ": unknown field");
      }
    }
    const auto name = joint.find("name");
    if (name == joint.end() || !name->is_string() || name->get<std::string>().empty()) {
      return fail(error, field + ".name: expected a non-empty string");
    }
    const auto parent = joint.find("parent");
    if (parent == joint.end() || !parent->is_number_integer())
      return fail(error, field + ".parent: expected an integer");
    // The root has no parent; every other joint's parent comes before it.
    const int64_t p =
        parent->is_number_unsigned() && parent->get<uint64_t>() > i ? int64_t{-2} : parent->get<int64_t>();
    if (i == 0 ? p != -1 : (p < 0 || p >= static_cast<int64_t>(i))) {
      return fail(error, field + ".parent: " + parent->dump() +
                             (i == 0 ? " (the first joint is the root: -1)" : " is not an earlier joint"));
    }
    const auto offset = joint.find("offset");
    if (offset == joint.end()) return fail(error, field + ".offset: missing");
    Vec3 o(0.0f), e(0.0f);
    if (!read_vec3(*offset, field + ".offset", &o, error)) return false;
    const auto end_site = joint.find("end_site");
    if (end_site != joint.end() && !read_vec3(*end_site, field + ".end_site", &e, error)) return false;
    s.names.push_back(name->get<std::string>());
    s.parents.push_back(static_cast<int>(p));
    s.offsets.push_back(o);
    s.end_sites.push_back(e);
    s.has_end_site.push_back(end_site != joint.end() ? 1 : 0);
  }
  std::string why;
  if (!s.valid(&why)) return fail(error, "skeleton: " + why);
  *out = std::move(s);
  return true;
}

}  // namespace mofa
