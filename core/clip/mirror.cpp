// mirror(): see mirror.h for the derivation and the choice of reflections.
#include "clip/mirror.h"

#include <cassert>
#include <cmath>
#include <sstream>

#include "clip/clip_ops.h"
#include "skeleton/symmetry.h"

namespace mofa {
namespace {

constexpr float kToleranceCm = 0.1f;
constexpr float kToleranceRelative = 0.02f;
// Errors (in units of the tolerance) closer than this are a tie, so float
// noise in the offsets does not overrule the order of preference.
constexpr float kTie = 0.05f;

struct Constraint {
  Vec3 from, to;  // A from == to
};

Mat3 diagonal(float x, float y, float z) {
  Mat3 m(1.0f);
  m[0][0] = x, m[1][1] = y, m[2][2] = z;
  return m;
}

float fit_error(const Mat3& a, const std::vector<Constraint>& cs) {
  float worst = 0.0f;
  for (const Constraint& c : cs) {
    const float scale = kToleranceCm + kToleranceRelative * std::max(glm::length(c.from), glm::length(c.to));
    worst = std::max(worst, glm::length(a * c.from - c.to) / scale);
  }
  return worst;
}

// Normal of a plane reflection I - 2nn^T; false for anything else.
bool plane_normal(const Mat3& a, Vec3* n) {
  const float trace = a[0][0] + a[1][1] + a[2][2];
  if (std::abs(trace - 1.0f) > 1e-3f) return false;
  const Mat3 nn = (Mat3(1.0f) - a) * 0.5f;  // n n^T: any nonzero column is along n
  int best = 0;
  for (int c = 1; c < 3; ++c) {
    if (glm::length(nn[c]) > glm::length(nn[best])) best = c;
  }
  if (glm::length(nn[best]) < 1e-6f) return false;
  *n = glm::normalize(nn[best]);
  return true;
}

Mat3 plane_reflection(const Vec3& unit_n) { return Mat3(1.0f) - 2.0f * glm::outerProduct(unit_n, unit_n); }

std::string describe(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

// The reflection for joint j (and, by transposition, its partner).
bool choose_reflection(const Skeleton& sk, const Symmetry& sym, const std::vector<std::vector<int>>& children,
                       const std::vector<Mat3>& chosen, int j, Mat3* out, std::string* error) {
  const int s = sym.partner[j];
  const bool centre = s == j;
  std::vector<Constraint> cs;
  for (int c : children[j]) cs.push_back({sk.offsets[c], sk.offsets[sym.partner[c]]});
  if (sk.has_end_site[j] || sk.has_end_site[s]) {
    cs.push_back({sk.has_end_site[j] ? sk.end_sites[j] : Vec3(0.0f),
                  sk.has_end_site[s] ? sk.end_sites[s] : Vec3(0.0f)});
  }
  const int parent = sk.parents[j];
  std::vector<Mat3> candidates;
  if (parent >= 0) candidates.push_back(chosen[parent]);
  if (!centre) candidates.push_back(diagonal(-1, -1, -1));
  candidates.push_back(diagonal(-1, 1, 1));
  candidates.push_back(diagonal(1, -1, 1));
  candidates.push_back(diagonal(1, 1, -1));
  int best = -1;
  float best_error = 0.0f;
  for (size_t k = 0; k < candidates.size(); ++k) {
    const float e = fit_error(candidates[k], cs);
    if (e <= 1.0f && (best < 0 || e < best_error - kTie)) best = static_cast<int>(k), best_error = e;
  }
  if (best >= 0) {
    *out = candidates[best];
    return true;
  }

  // No axis flip fits: the rig is posed at an angle to its own axes.
  const Mat3 prior = parent >= 0 ? chosen[parent] : diagonal(-1, 1, 1);
  Mat3 general;
  if (centre) {
    Vec3 n(0.0f);
    for (int c : children[j]) {
      if (sym.partner[c] <= c) continue;
      Vec3 d = sk.offsets[c] - sk.offsets[sym.partner[c]];
      if (glm::dot(n, d) < 0.0f) d = -d;
      n += d;
    }
    if (glm::length(n) > 1e-6f) {
      n = glm::normalize(n);
    } else {
      if (!plane_normal(prior, &n)) n = Vec3(1, 0, 0);
      for (const Constraint& c : cs) {
        if (glm::length(c.from) < 1e-6f) continue;
        const Vec3 u = glm::normalize(c.from);
        n -= glm::dot(n, u) * u;
      }
      if (glm::length(n) < 1e-6f) n = Vec3(1, 0, 0);
      n = glm::normalize(n);
    }
    general = plane_reflection(n);
  } else {
    const Constraint* longest = nullptr;
    for (const Constraint& c : cs) {
      if (!longest || glm::length(c.from) > glm::length(longest->from)) longest = &c;
    }
    general = prior;
    if (longest && glm::length(longest->from) > 1e-6f && glm::length(longest->to) > 1e-6f) {
      general =
          mat3_from_quat(quat_between(glm::normalize(prior * longest->from), glm::normalize(longest->to))) *
          prior;
    }
  }
  const float e = fit_error(general, cs);
  if (e <= 1.0f) {
    *out = general;
    return true;
  }
  if (error) {
    std::ostringstream m;
    m << "rest pose is not mirror-symmetric at joint " << sk.names[j];
    if (!centre) m << " / " << sk.names[s];
    for (int c : children[j]) {
      m << "; child " << sk.names[c] << " offset " << describe(sk.offsets[c]) << " vs "
        << sk.names[sym.partner[c]] << " " << describe(sk.offsets[sym.partner[c]]);
    }
    *error = m.str();
  }
  return false;
}

}  // namespace

bool build_mirror_map(const Skeleton& skeleton, MirrorMap* out, std::string* error) {
  std::string why;
  if (!skeleton.valid(&why)) {
    if (error) *error = "invalid skeleton: " + why;
    return false;
  }
  Symmetry sym;
  if (!find_symmetry(skeleton, &sym, error)) return false;
  const int n = skeleton.num_joints();
  std::vector<std::vector<int>> children(n);
  for (int j = 1; j < n; ++j) children[skeleton.parents[j]].push_back(j);
  std::vector<Mat3> chosen(n, Mat3(1.0f));
  std::vector<unsigned char> done(n, 0);
  // Depth-first order: a joint's parent (and the partner's parent) is done.
  for (int j = 0; j < n; ++j) {
    if (done[j]) continue;
    Mat3 a;
    if (!choose_reflection(skeleton, sym, children, chosen, j, &a, error)) return false;
    // A_s(j) = A_j^T makes mirroring twice the identity (for a centre joint
    // A_j is a plane reflection, its own transpose).
    chosen[sym.partner[j]] = glm::transpose(a);
    chosen[j] = a;
    done[j] = done[sym.partner[j]] = 1;
  }
  out->partner = sym.partner;
  out->reflection = std::move(chosen);
  return true;
}

void mirror_pose(const Skeleton& skeleton, const MirrorMap& map, const Quat* in, const Vec3& root_in,
                 Quat* out, Vec3* root_out) {
  const int n = skeleton.num_joints();
  assert(in != out);
  assert(static_cast<int>(map.partner.size()) == n && static_cast<int>(map.reflection.size()) == n);
  const Mat3 m = diagonal(-1, 1, 1);
  out[0] = quat_from_mat3(m * mat3_from_quat(in[0]) * map.reflection[0]);
  for (int j = 1; j < n; ++j) {
    const Mat3& a_parent = map.reflection[skeleton.parents[j]];
    out[j] =
        quat_from_mat3(glm::transpose(a_parent) * mat3_from_quat(in[map.partner[j]]) * map.reflection[j]);
  }
  *root_out = Vec3(-root_in.x, root_in.y, root_in.z);
}

bool mirror(Clip* clip, std::string* error) {
  MirrorMap map;
  if (!build_mirror_map(clip->skeleton, &map, error)) return false;
  const int n = clip->num_joints();
  std::vector<Quat> src(n);
  for (int f = 0; f < clip->num_frames; ++f) {
    Quat* frame = clip->frame_rotations(f);
    std::copy(frame, frame + n, src.begin());
    mirror_pose(clip->skeleton, map, src.data(), clip->root_positions[f], frame, &clip->root_positions[f]);
  }
  return true;
}

}  // namespace mofa
