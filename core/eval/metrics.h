// The paper's motion metrics on clips (docs/metrics.md has the formulas,
// units and thresholds). No LibTorch: `mofa eval` and the editor's overlays
// both call these on the same clips they show. FID, which needs the motion
// encoder, is eval/frechet.h + eval/motion_encoder.h.
#pragma once

#include <vector>

#include "clip/clip.h"
#include "model/generate_request.h"

namespace mofa {

// A clip's global joint positions once, for the metrics that read them.
struct Positions {
  int frames = 0, joints = 0;
  float fps = 20.0f;
  std::vector<Vec3> p;          // [frame * joints + joint], cm
  std::vector<int> feet;        // foot joints (clip/contacts.h's by-name rule), left then right; empty if none
  int left_feet = 0;            // feet[0, left_feet) are the left side's
  std::vector<float> floor_cm;  // [joint]: contacts.h's floor of each foot joint

  explicit Positions(const Clip& clip);
  const Vec3& at(int frame, int joint) const { return p[static_cast<size_t>(frame) * joints + joint]; }
};

// Mean joint position error (cm) over every frame and joint; a and b must
// have the same frames and joints.
double mpjpe_cm(const Positions& a, const Positions& b);

// The same on `frames` only (K-MPJPE). With `align` each frame's poses are
// first compared in their own root frame (root at the origin, heading
// removed), for keyframes that fix the pose but not where it stands.
// 0 for no frames.
double kmpjpe_cm(const Clip& a, const Clip& b, const std::vector<int>& frames, bool align);
// The per-frame term of K-MPJPE: mean joint distance between two poses
// (local rotations and root) of one skeleton, aligned as above when asked.
double pose_error_cm(const Skeleton& skeleton, const Quat* a, const Vec3& a_root, const Quat* b,
                     const Vec3& b_root, bool align);

// Mean root position distance (cm) between a and the reference trajectory,
// over every frame; on the ground (x, z only, height left out) with `ground`.
double trajectory_error_cm(const Clip& a, const Clip& reference, bool ground = false);

// Mean ground distance (cm, x and z) of a's root from the points of the
// path it was sent, over the points inside the clip; 0 for none.
double path_error_cm(const Clip& a, const std::vector<PathPoint>& path);

// Diversity (cm): mean joint distance between every pair of samples drawn for
// the same conditions, over frames and joints. 0 for fewer than two.
double diversity_cm(const std::vector<Positions>& samples);

// Joint Smoothness (m/s^2): RMS over frames and joints of the joint
// acceleration by second differences. 0 below three frames.
double joint_smoothness(const Positions& a);

// Foot Sliding (cm per frame): for each foot joint, the horizontal distance
// it moves between consecutive frames where it is below `height_cm` above its
// floor (the lowest the joint or its partner gets in the clip, as
// clip/contacts.h measures) on both, summed and divided by frames - 1 and
// the number of foot joints.
constexpr float kFootSlideHeightCm = 5.0f;
double foot_sliding_cm(const Positions& a, float height_cm = kFootSlideHeightCm);
// Its per-frame terms: [f] = the slide into frame f averaged over the foot
// joints ([0] = 0); foot_sliding_cm is their sum over frames - 1.
std::vector<double> foot_slide_per_frame(const Positions& a, float height_cm = kFootSlideHeightCm);
// Joint Smoothness' per-frame terms: [f] = RMS over joints of the
// acceleration at f (m/s^2; 0 at both ends).
std::vector<double> acceleration_per_frame(const Positions& a);
// Joint Smoothness on the frames within `radius` of a keyframe only: where
// a key pasted into motion that does not meet it jolts. Keys fall on random
// frames, so the capture's own value is its JS.
double key_smoothness(const Positions& a, const std::vector<int>& key_frames, int radius = 2);
// Frames of [0, frames) within `radius` of any of `centres` (1) or not (0).
std::vector<char> frames_near(int frames, const std::vector<int>& centres, int radius);
// Joint Smoothness and Foot Sliding over the frames where `on` is `value`
// only (an acceleration at f, a slide into f), as the RMS and the mean per
// frame of those frames: where long clips' windows meet against the rest.
double joint_smoothness_on(const Positions& a, const std::vector<char>& on, char value = 1);
double foot_sliding_on(const Positions& a, const std::vector<char>& on, char value = 1);

// Stance: the share of frames in which a foot stands: one of a side's foot
// joints is within `height_cm` of its floor on this frame and the one
// before and moved less than `speed_cm_s` (1 cm a frame at 20 fps) between
// them. Captured walks stand 83-100% of the time, runs 20-45%; a stance
// foot that creeps 1-2 cm a frame (which FS barely sees) scores 0.
// stance_per_frame: [f] 1 when a foot stands at f ([0] = [1]).
constexpr float kStanceSpeedCmS = 20.0f;
std::vector<char> stance_per_frame(const Positions& a, float height_cm = kFootSlideHeightCm,
                                   float speed_cm_s = kStanceSpeedCmS);
double stance_share(const Positions& a, float height_cm = kFootSlideHeightCm, float speed_cm_s = kStanceSpeedCmS);
// Frames at the clip's end in which both feet stand still (each side's
// joints all move less than speed_cm_s): how quickly it comes to rest.
int still_frames_at_end(const Positions& a, float speed_cm_s = kStanceSpeedCmS);

// Motion Fluency: lag-5 Pearson autocorrelation of every joint coordinate's
// signal over time, averaged over the coordinates that move (variance above
// 1e-6 cm^2). 0 when the clip is shorter than lag + 2 frames or nothing moves.
constexpr int kFluencyLag = 5;
double motion_fluency(const Positions& a, int lag = kFluencyLag);

}  // namespace mofa
