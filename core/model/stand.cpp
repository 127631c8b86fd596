#include "model/stand.h"

#include <algorithm>
#include <cmath>

#include "clip/representation.h"
#include "model/path_rests.h"
#include "retarget/body_groups.h"

namespace mofa {

std::vector<FrameSpan> stand_spans(const std::vector<PathPoint>& path, const std::vector<int>& leg_keys) {
  std::vector<PathPoint> p = path;
  std::sort(p.begin(), p.end(), [](const PathPoint& a, const PathPoint& b) { return a.frame < b.frame; });
  if (p.empty()) return {};
  // How far the path gets from (x, z) on frames [a, b], or where none is
  // given there (waypoints), at the given frame nearest to them on that side.
  auto travel = [&](float x, float z, int a, int b, bool before) {
    float d = -1.0f;
    for (const PathPoint& q : p)
      if (q.frame >= a && q.frame <= b) d = std::max(d, std::hypot(q.x - x, q.z - z));
    if (d >= 0.0f) return d;
    const PathPoint* nearest = nullptr;
    for (const PathPoint& q : p)
      if (before ? q.frame < a : q.frame > b && !nearest) nearest = &q;
    return nearest ? std::hypot(nearest->x - x, nearest->z - z) : 0.0f;
  };
  std::vector<FrameSpan> out;
  for (const FrameSpan& r : path_rests(p)) {
    const PathPoint& at = *std::find_if(p.begin(), p.end(), [&](const PathPoint& q) { return q.frame == r.first; });
    const bool starts = r.first == p.front().frame, ends = r.last == p.back().frame;
    if (travel(at.x, at.z, r.first - kSettleFrames, r.first - 1, true) < kStandTravelCm &&
        travel(at.x, at.z, r.last + 1, r.last + kSettleFrames, false) < kStandTravelCm)
      continue;
    std::vector<FrameSpan> pieces{{starts ? r.first : r.first + kSettleFrames, ends ? r.last : r.last - kSetOffFrames}};
    for (int k : leg_keys) {
      std::vector<FrameSpan> cut;
      for (const FrameSpan& s : pieces) {
        if (k + kSettleFrames < s.first || k - kSettleFrames > s.last) {
          cut.push_back(s);
          continue;
        }
        if (k - kSettleFrames > s.first) cut.push_back({s.first, k - kSettleFrames - 1});
        if (k + kSettleFrames < s.last) cut.push_back({k + kSettleFrames + 1, s.last});
      }
      pieces = cut;
    }
    for (const FrameSpan& s : pieces)
      if (s.first <= s.last) out.push_back(s);
  }
  return out;
}

std::vector<int> leg_key_frames(const std::vector<Keyframe>& keys, const Skeleton& skeleton) {
  const std::vector<int> legs = body_group_joints(skeleton, BodyGroup::kLegs);
  std::vector<int> out;
  for (const Keyframe& k : keys) {
    const bool poses_a_leg = k.joints.empty() || std::any_of(k.joints.begin(), k.joints.end(), [&](int j) {
                               return std::find(legs.begin(), legs.end(), j) != legs.end();
                             });
    if (poses_a_leg) out.push_back(k.frame);
  }
  return out;
}

std::vector<int> stand_channels(const Skeleton& skeleton, int* rate_channel) {
  const int J = skeleton.num_joints(), t = trajectory_offset(J);
  std::vector<int> joints = body_group_joints(skeleton, BodyGroup::kLegs);
  joints.insert(joints.begin(), 0);  // the root's block: the pelvis' tilt, which the legs hang from
  std::vector<int> out;
  for (int j : joints)
    for (int c = 0; c < kRot6Size; ++c) out.push_back(j * kRot6Size + c);
  for (int k : {kTrajRootX, kTrajRootY, kTrajRootZ, kTrajHeadingCos, kTrajHeadingSin}) out.push_back(t + k);
  *rate_channel = t + kTrajHeadingRate;
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void hold_stand(float* rows, int frames, int channels, const std::vector<FrameSpan>& spans,
                const std::vector<int>& held, int rate_channel, const float* known_raw, const float* known_mask) {
  const int cos_channel = rate_channel - kTrajHeadingRate + kTrajHeadingCos;
  auto at = [&](int f, int c) -> size_t { return static_cast<size_t>(f) * channels + c; };
  for (const FrameSpan& s : spans) {
    const int first = std::max(0, s.first), last = std::min(frames - 1, s.last);
    if (first > last) continue;
    std::vector<float> value(held.size());
    for (size_t i = 0; i < held.size(); ++i) {
      double all = 0.0, given = 0.0;
      int n_given = 0;
      for (int f = first; f <= last; ++f) {
        all += rows[at(f, held[i])];
        if (known_mask && known_mask[at(f, held[i])] != 0.0f) given += known_raw[at(f, held[i])], ++n_given;
      }
      value[i] = static_cast<float>(n_given > 0 ? given / n_given : all / (last - first + 1));
    }
    // The heading's cos and sin are adjacent channels; their mean is turned back into a unit vector.
    const auto c = std::find(held.begin(), held.end(), cos_channel);
    if (c != held.end() && c + 1 != held.end() && *(c + 1) == cos_channel + 1) {
      const size_t i = static_cast<size_t>(c - held.begin());
      const float n = std::hypot(value[i], value[i + 1]);
      if (n > 1e-6f) value[i] /= n, value[i + 1] /= n;
    }
    for (int f = first; f <= last; ++f) {
      for (size_t i = 0; i < held.size(); ++i) rows[at(f, held[i])] = value[i];
      rows[at(f, rate_channel)] = 0.0f;
    }
  }
}

}  // namespace mofa
