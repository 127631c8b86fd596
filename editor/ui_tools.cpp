// Authoring tools: keys from the pose at the playhead, the path tool in the
// viewport (click the ground to add a point at the playhead, drag points,
// right-click to delete), the rotate rings of the selected joint; each edit
// one undo step (a drag coalesces).
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app.h"
#include "clip/clip_ops.h"
#include "document/edits.h"
#include "document/merge_keys.h"
#include "retarget/body_groups.h"

namespace mofa {
namespace {

constexpr float kPointPickPx = 10.0f;  // screen radius that grabs a path point
constexpr int kPathStep = 10;          // frames the playhead advances after adding a point
// A drag from empty ground sketches the path: a point every kSketchStepCm,
// timed at a walking pace.
constexpr float kSketchStepCm = 40.0f, kSketchSpeedCmPerS = 130.0f;

// Where the path reaches, it places the body: a key there keeps only its
// pose, since a pose taken from a clip that stood elsewhere would pull the
// root off the path (a jump at the key).
// Frames a walk from `from` to (x, z) takes at `fps`, at least 1.
int walk_frames(const PathPoint& from, float x, float z, float fps) {
  const float dist = std::hypot(x - from.x, z - from.z);
  return std::max(1, static_cast<int>(std::lround(dist / kSketchSpeedCmPerS * fps)));
}

bool on_path(const DocumentData& d, int frame) {
  for (const PathPoint& p : model_path(d))
    if (p.frame == frame) return true;
  return false;
}

}  // namespace

void App::edit(const std::string& label, DocumentData next, uint64_t merge_key) {
  std::string error;
  if (!doc_.apply(label, std::move(next), merge_key, &error)) set_status(error, true);
}

void App::add_key_at_playhead() {
  const Skeleton& sk = shown_skeleton();
  if (sk.num_joints() != doc_.data().rig->num_joints())
    return set_status("The clip's skeleton is not the rig's; its poses cannot become keys", true);
  Keyframe k;
  k.frame = static_cast<int>(std::lround(playhead_));
  ShownPose pose = shown_pose();
  k.local_rotations = std::move(pose.local), k.root_position = pose.root;
  k.has_root = !on_path(doc_.data(), k.frame);
  if (timeline_.key_group >= 0) {
    // A partial key holds one body part; the root and the rest stay the model's.
    const BodyGroup group = static_cast<BodyGroup>(timeline_.key_group);
    k.joints = body_group_joints(*doc_.data().rig, group);
    if (k.joints.empty())
      return set_status(std::string("The rig has no ") + body_group_name(group) + " to key", true);
    k.has_root = false;
  }
  DocumentData next = doc_.data();
  if (!set_key(&next, std::move(k))) return set_status("No key at this frame: it is outside the clip", true);
  edit(timeline_.key_group >= 0 ? std::string("Add key (") + body_group_name(static_cast<BodyGroup>(timeline_.key_group)) + ")"
                       : std::string("Add key"),
       std::move(next));
}

void App::delete_key_at_playhead() {
  DocumentData next = doc_.data();
  if (delete_key(&next, static_cast<int>(std::lround(playhead_)))) edit("Delete key", std::move(next));
}

void App::mirror_key_at_playhead() {
  const Keyframe* key = doc_.data().key_at(static_cast<int>(std::lround(playhead_)));
  if (!key) return set_status("No key at the playhead to mirror", true);
  Clip one;
  one.skeleton = *doc_.data().rig;
  one.num_frames = 1;
  one.rotations = key->local_rotations;
  one.root_positions = {key->root_position};
  std::string error;
  if (!mirror(&one, &error)) return set_status("Cannot mirror: " + error, true);
  Keyframe k = *key;
  k.local_rotations = one.rotations;
  k.root_position = one.root_positions[0];
  DocumentData next = doc_.data();
  if (set_key(&next, std::move(k))) edit("Mirror key", std::move(next));
}

void App::copy_pose() {
  const ShownPose pose = shown_pose();
  clipboard_.pose = pose.local, clipboard_.root = pose.root;
  set_status("Pose copied");
}

void App::paste_pose() {
  if (clipboard_.pose.empty()) return set_status("Nothing copied yet (Ctrl+C copies the pose at the playhead)", true);
  Keyframe k;
  k.frame = static_cast<int>(std::lround(playhead_));
  k.local_rotations = clipboard_.pose;
  k.root_position = clipboard_.root;
  k.has_root = !on_path(doc_.data(), k.frame);
  DocumentData next = doc_.data();
  if (!set_key(&next, std::move(k))) return set_status("The copied pose does not fit the rig", true);
  edit("Paste key", std::move(next));
}

void App::path_tool(const ImVec2& origin, const ImVec2& size, bool hovered) {
  const ImGuiIO& io = ImGui::GetIO();
  auto say_grew = [&] {
    const DocumentSettings& s = doc_.data().settings;
    char msg[96];
    std::snprintf(msg, sizeof msg, "The clip grew to %d frames (%.1f s) to reach the new point", s.frames,
                  s.frames / s.fps);
    set_status(msg);
  };
  const ImVec2 mouse(io.MousePos.x - origin.x, io.MousePos.y - origin.y);
  const std::vector<PathPoint>& path = doc_.data().path;
  auto point_under_mouse = [&]() {
    int best = -1;
    float best_d = kPointPickPx;
    for (const PathPoint& p : path) {
      glm::vec2 s;
      if (!view_.camera.to_screen(glm::vec3(p.x, 0.5f, p.z), size.x, size.y, &s)) continue;
      const float d = std::hypot(s.x - mouse.x, s.y - mouse.y);
      if (d < best_d) best_d = d, best = p.frame;
    }
    return best;
  };
  glm::vec3 ground;
  const bool on_ground = ray_ground(view_.camera.ray(mouse.x, mouse.y, size.x, size.y), &ground);
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    path_tool_.dragged_point = point_under_mouse();
    if (path_tool_.dragged_point >= 0) path_tool_.selected_point = path_tool_.dragged_point;
    gesture_ = merge_key(MergeKind::kPathDrag, ImGui::GetFrameCount());
    if (path_tool_.dragged_point < 0 && on_ground) {
      PathPoint p;
      p.frame = static_cast<int>(std::lround(playhead_));
      p.x = ground.x;
      p.z = ground.z;
      // After the last point: as long after it as walking there takes.
      const bool paced = prefs_.pace_clicked_points && !path.empty() && p.frame > path.back().frame - kPathStep;
      if (paced) p.frame = path.back().frame + walk_frames(path.back(), p.x, p.z, doc_.data().settings.fps);
      DocumentData next = doc_.data();
      if (!grow_to_fit(&next, p.frame)) {
        set_status("The path would reach frame " + std::to_string(p.frame) + ", past the longest clip (" +
                       std::to_string(kMaxRequestFrames) + " frames, 2 minutes)",
                   true);
      } else if (set_path_point(&next, p)) {
        const int grew = next.settings.frames - doc_.data().settings.frames;
        edit("Add path point", std::move(next), gesture_);
        if (grew > 0) say_grew();
        path_tool_.selected_point = p.frame;
        path_tool_.sketching = true;
        playhead_ = std::min<float>(static_cast<float>(last_frame()), p.frame + kPathStep);
      }
    }
  }
  // Sketching: the stroke's points join the first one's undo step.
  if (path_tool_.sketching && ImGui::IsMouseDown(ImGuiMouseButton_Left) && on_ground) {
    const auto last = std::find_if(path.begin(), path.end(), [&](const PathPoint& p) { return p.frame == path_tool_.selected_point; });
    const float dist = last == path.end() ? 0.0f : std::hypot(ground.x - last->x, ground.z - last->z);
    if (dist >= kSketchStepCm) {
      PathPoint p;
      p.frame = last->frame + walk_frames(*last, ground.x, ground.z, doc_.data().settings.fps);
      p.x = ground.x;
      p.z = ground.z;
      DocumentData next = doc_.data();
      if (grow_to_fit(&next, p.frame) && set_path_point(&next, p)) {
        const int grew = next.settings.frames - doc_.data().settings.frames;
        edit("Draw path", std::move(next), gesture_);
        if (grew > 0) say_grew();
        path_tool_.selected_point = p.frame;
        playhead_ = std::min<float>(static_cast<float>(last_frame()), p.frame + kPathStep);
      }
    }
  }
  if (path_tool_.dragged_point >= 0 && ImGui::IsMouseDown(ImGuiMouseButton_Left) && on_ground &&
      (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
    drag_path_point(path_tool_.dragged_point, ground.x, ground.z, false);
  }
  if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
    path_tool_.dragged_point = -1;
    path_tool_.sketching = false;
    doc_.seal();
  }
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
    const int f = point_under_mouse();
    DocumentData next = doc_.data();
    if (f >= 0 && delete_path_point(&next, f)) edit("Delete path point", std::move(next));
  }
}

bool App::selection_gizmo(const glm::vec2& viewport_px, RotateGizmo* g) const {
  const Skeleton& sk = shown_skeleton();
  const int j = selected_joint_;
  if (path_tool_.on || j < 0 || j >= sk.num_joints() || sk.num_joints() != doc_.data().rig->num_joints())
    return false;
  const ShownPose pose = shown_pose();
  *g = make_rotate_gizmo(view_.camera, viewport_px, pose.positions[j], sk.parents[j] >= 0 ? pose.global[sk.parents[j]] : Quat(1, 0, 0, 0));
  return true;
}

bool App::rotate_tool(const ImVec2& origin, const ImVec2& size, bool hovered) {
  const ImGuiIO& io = ImGui::GetIO();
  const glm::vec2 mouse(io.MousePos.x - origin.x, io.MousePos.y - origin.y);
  RotateGizmo g;
  if (!selection_gizmo({size.x, size.y}, &g)) {
    if (rings_.dragged >= 0) doc_.seal();
    rings_.hovered = rings_.dragged = -1;
    return false;
  }
  if (rings_.dragged < 0) rings_.hovered = hovered ? pick_ring(g, mouse) : -1;
  if (rings_.hovered >= 0 && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    playing_ = false;  // before shown_pose: the drag turns the pose of this frame
    const std::vector<Quat> local = shown_pose().local;
    rings_.dragged = rings_.hovered;
    rings_.angle = 0.0f;
    rings_.mouse = mouse;
    rings_.start = local[selected_joint_];
    gesture_ = merge_key(MergeKind::kRingDrag, ImGui::GetFrameCount());
  }
  if (rings_.dragged < 0) return false;
  if (mouse != rings_.mouse) {
    rings_.angle += drag_angle(g, rings_.dragged, rings_.mouse, mouse);
    rings_.mouse = mouse;
    pose_joint(selected_joint_, turn_local(rings_.start, rings_.dragged, rings_.angle), gesture_);
  }
  if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
    rings_.dragged = -1;
    doc_.seal();
  }
  return true;
}

void App::pose_joint(int j, const Quat& local, uint64_t merge_key) {
  const int frame = static_cast<int>(std::lround(playhead_));
  Keyframe k;
  if (const Keyframe* key = doc_.data().key_at(frame)) {
    k = *key;
  } else {
    k.frame = frame;
    ShownPose pose = shown_pose();
  k.local_rotations = std::move(pose.local), k.root_position = pose.root;
    k.has_root = !on_path(doc_.data(), frame);
  }
  k.local_rotations[j] = local;
  playing_ = false;  // the viewport shows the key only while paused
  DocumentData next = doc_.data();
  if (!set_key(&next, std::move(k))) return set_status("No key at this frame: it is outside the clip", true);
  edit("Rotate " + doc_.data().rig->names[j], std::move(next), merge_key);
}

}  // namespace mofa
