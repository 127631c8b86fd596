// Clip -> BVH text. The hierarchy is written depth-first with an explicit
// stack (a deep chain must not recurse) and frame columns follow the order
// joints are written in, which for a valid skeleton is index order.
//
// Numbers use std::to_chars' shortest form, which parses back to the same
// float: read -> write -> read loses only the Euler conversion's rounding.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bvh/bvh.h"
#include "io/file_io.h"

namespace mofa {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

template <typename T>
void append_number(std::string* s, T v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s->append(buf, r.ptr);
}

void append_vec3(std::string* s, const Vec3& v) {
  for (int i = 0; i < 3; ++i) {
    s->push_back(' ');
    append_number(s, v[i]);
  }
}

// The shortest decimal Frame Time that reads back as exactly this fps, so a
// file that said 0.0333333 still says so after a round trip through the float
// Clip::fps (1 / 30.0000305f printed in full would be 0.033333299...).
std::string frame_time_text(float fps) {
  const double exact = 1.0 / static_cast<double>(fps);
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, exact);
    if (static_cast<float>(1.0 / std::strtod(buf, nullptr)) == fps) return buf;
  }
  return buf;
}

void indent(std::string* s, size_t depth) { s->append(depth, '\t'); }

std::string rotation_channels(const EulerOrder& order) {
  std::string s;
  for (int axis : order.axes) s += std::string(1, static_cast<char>('X' + axis)) + "rotation ";
  s.pop_back();
  return s;
}

// Pre-order traversal from joint 0, children in index order. Writes the
// hierarchy into *s and returns the joints in the order their columns appear.
std::vector<int> write_hierarchy(const Skeleton& sk, const EulerOrder& order, std::string* s) {
  const int num_joints = sk.num_joints();
  std::vector<std::vector<int>> children(num_joints);
  for (int j = 1; j < num_joints; ++j) {
    if (sk.parents[j] >= 0 && sk.parents[j] < j) children[sk.parents[j]].push_back(j);
  }
  const std::string rotations = rotation_channels(order);
  std::vector<int> written;
  auto open = [&](int j, size_t depth) {
    indent(s, depth);
    // An empty name would not parse back.
    *s += (depth == 0 ? "ROOT " : "JOINT ") + (sk.names[j].empty() ? "joint" + std::to_string(j) : sk.names[j]) + "\n";
    indent(s, depth);
    *s += "{\n";
    indent(s, depth + 1);
    *s += "OFFSET";
    append_vec3(s, sk.offsets[j]);
    *s += "\n";
    indent(s, depth + 1);
    *s += (depth == 0 ? "CHANNELS 6 Xposition Yposition Zposition " : "CHANNELS 3 ") + rotations + "\n";
    written.push_back(j);
  };

  struct Open {
    int joint;
    size_t next_child;
  };
  std::vector<Open> stack;
  *s += "HIERARCHY\n";
  open(0, 0);
  stack.push_back({0, 0});
  while (!stack.empty()) {
    const size_t depth = stack.size() - 1;
    Open& top = stack.back();
    const std::vector<int>& kids = children[top.joint];
    if (top.next_child < kids.size()) {
      const int child = kids[top.next_child++];
      open(child, depth + 1);
      stack.push_back({child, 0});  // `top` is not used past this point
      continue;
    }
    if (sk.has_end_site[top.joint]) {
      indent(s, depth + 1);
      *s += "End Site\n";
      indent(s, depth + 1);
      *s += "{\n";
      indent(s, depth + 2);
      *s += "OFFSET";
      append_vec3(s, sk.end_sites[top.joint]);
      *s += "\n";
      indent(s, depth + 1);
      *s += "}\n";
    }
    indent(s, depth);
    *s += "}\n";
    stack.pop_back();
  }
  return written;
}

}  // namespace

std::string bvh_text(const Clip& clip, const EulerOrder& order) {
  std::string s;
  if (clip.num_joints() == 0) return s;
  const std::vector<int> joints = write_hierarchy(clip.skeleton, order, &s);
  s += "MOTION\nFrames: " + std::to_string(clip.num_frames) + "\nFrame Time: ";
  s += frame_time_text(clip.fps) + "\n";
  // About 10 bytes per value; reserving avoids repeated regrowth on long clips.
  s.reserve(s.size() + static_cast<size_t>(clip.num_frames) * (3 + 3 * joints.size()) * 11);
  for (int f = 0; f < clip.num_frames; ++f) {
    const Vec3& p = clip.root_positions[f];
    for (int i = 0; i < 3; ++i) {
      append_number(&s, p[i]);
      s.push_back(' ');
    }
    const Quat* q = clip.frame_rotations(f);
    for (int j : joints) {
      const Vec3 e = euler_from_quat(q[j], order);
      for (int i = 0; i < 3; ++i) {
        append_number(&s, static_cast<float>(e[i] * kRadToDeg));
        s.push_back(' ');
      }
    }
    s.back() = '\n';
  }
  return s;
}

bool write_bvh_file(const std::string& path, const Clip& clip, std::string* error, const EulerOrder& order) {
  auto fail = [&](const std::string& message) {
    if (error) *error = path + ":0: " + message;
    return false;
  };
  std::string why;
  if (!clip.valid(&why)) return fail("cannot write an invalid clip: " + why);
  if (clip.num_joints() == 0) return fail("cannot write a clip without joints");
  // Through a temporary file and a rename: a full disk leaves the old file whole.
  std::string why_not;
  if (write_file_atomic(path, bvh_text(clip, order), &why_not)) return true;
  const std::string prefix = path + ": ";  // FILE:0: as every BVH message
  return fail(why_not.compare(0, prefix.size(), prefix) == 0 ? why_not.substr(prefix.size()) : why_not);
}

}  // namespace mofa
