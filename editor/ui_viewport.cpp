// The 3D viewport panel: the scene image, camera controls, joint picking,
// the world-axes gizmo; and the Scene built from the document.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>  // key codes only: ImGui's key indices are GLFW's (both platforms map them so)
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/gtc/matrix_transform.hpp>

#include "app.h"
#include "character/mannequin.h"
#include "clip/clip_ops.h"
#include "document/edits.h"

namespace mofa {
namespace {

constexpr float kPickRadius = 5.0f;  // cm around a joint that counts as hitting it

glm::vec4 rgba(float r, float g, float b, float a = 1.0f) { return {r, g, b, a}; }

// The rotate rings into the overlay: X red, Y green, Z blue as the axes
// gizmo has them; `active` (hovered or dragged, -1 none) yellow and three
// lines wide; the half behind the joint faint, so the rings read as round.
void add_rings(const RotateGizmo& g, int active, Scene* scene) {
  const glm::vec4 colors[3] = {rgba(0.9f, 0.31f, 0.31f), rgba(0.43f, 0.78f, 0.35f),
                               rgba(0.35f, 0.55f, 0.94f)};
  for (int axis = 0; axis < 3; ++axis) {
    const glm::vec4 c = axis == active ? rgba(1.0f, 0.85f, 0.2f) : colors[axis];
    for (int k = 0; k < (axis == active ? 3 : 1); ++k) {
      RotateGizmo sized = g;
      sized.radius *= 1.0f + 0.015f * (k == 2 ? -1 : k);  // 1, then a pixel outside and inside
      const std::vector<Vec3> ring = gizmo_ring(sized, axis);
      for (size_t i = 0; i < ring.size(); ++i) {
        const Vec3 a = ring[i], b = ring[(i + 1) % ring.size()];
        const glm::vec4 ci = in_front(g, 0.5f * (a + b)) ? c : glm::vec4(glm::vec3(c), 0.3f);
        scene->overlay.push_back({a, ci});
        scene->overlay.push_back({b, ci});
      }
    }
  }
}

}  // namespace

std::shared_ptr<const Character> App::body_for(const Skeleton& sk) {
  const bool same = view_.body_skeleton.names == sk.names && view_.body_skeleton.parents == sk.parents &&
                    view_.body_skeleton.offsets == sk.offsets;
  if (same) return view_.body;
  view_.body_skeleton = sk;
  view_.body.reset();
  auto c = std::make_shared<Character>();
  std::string error;
  if (make_mannequin(sk, c.get(), &error))
    view_.body = std::move(c);
  else
    set_status("Bones only: " + error);
  return view_.body;
}

void App::build_scene(Scene* scene, float aspect) {
  scene->view = view_.camera.view();
  scene->projection = view_.camera.projection(aspect);
  scene->camera_position = view_.camera.position();
  if (view_.show_grid) add_ground_grid({view_.camera.target.x, view_.camera.target.z}, 1000.0f, 50.0f, 2, scene);

  const Skeleton& sk = shown_skeleton();
  const ShownPose pose = shown_pose();
  const std::vector<Vec3>& p = pose.positions;
  const std::vector<Quat>& r = pose.global;
  std::vector<glm::vec4> colors(sk.num_joints(), rgba(0.92f, 0.62f, 0.25f));
  // Foot joints: green while in contact, red while in the air.
  if (const FootContacts* fc = overlays_.contacts(doc_.data())) {
    const Clip* c = doc_.data().display_clip();
    const int f = std::clamp(static_cast<int>(std::lround(playhead_ / doc_.data().settings.fps * c->fps)), 0,
                             c->num_frames - 1);
    for (const auto* side : {&fc->left_joints, &fc->right_joints})
      for (int j : *side)
        colors[j] = fc->joint_contact[static_cast<size_t>(f) * sk.num_joints() + j] ? rgba(0.3f, 0.9f, 0.35f)
                                                                                    : rgba(0.9f, 0.3f, 0.3f);
  }
  if (view_.hovered_joint >= 0 && view_.hovered_joint < sk.num_joints())
    colors[view_.hovered_joint] = rgba(1.0f, 0.85f, 0.5f);
  if (selected_joint_ >= 0 && selected_joint_ < sk.num_joints())
    colors[selected_joint_] = rgba(0.3f, 0.85f, 1.0f);
  // The body: the user's character posed through its joint map, else the
  // mannequin on the shown skeleton; with a body the joints are dots in front.
  std::shared_ptr<const Character> body;
  std::vector<Vec3> bp = p;
  std::vector<Quat> br = r;
  if (view_.show_body) {
    const std::shared_ptr<const Character>& own = doc_.data().character;
    body = own && character_pose(sk, pose, &bp, &br) ? own : body_for(sk);
  }
  if (body) {
    Body b{body, {}, rgba(0.78f, 0.74f, 0.66f)};
    skinning_matrices(*body, bp.data(), br.data(), &b.joints);
    scene->bodies.push_back(std::move(b));
    add_skeleton(sk, p.data(), r.data(), colors, 1.0f, nullptr, &scene->front_spheres);
  } else {
    add_skeleton(sk, p.data(), r.data(), colors, 1.0f, &scene->bones, &scene->spheres);
  }

  // Candidates not chosen: ghosts at the same frame.
  for (const auto& c : job_.candidates) {
    if (c == doc_.data().generated || c->num_frames == 0) continue;
    std::vector<Quat> gl_rot(c->num_joints());
    Vec3 groot;
    sample_pose(*c, playhead_ / doc_.data().settings.fps * c->fps, gl_rot.data(), &groot);
    std::vector<Vec3> gp(c->num_joints());
    std::vector<Quat> gr(c->num_joints());
    forward_kinematics(c->skeleton, gl_rot.data(), groot, gp.data(), gr.data());
    add_skeleton(c->skeleton, gp.data(), gr.data(),
                 std::vector<glm::vec4>(c->num_joints(), rgba(0.6f, 0.7f, 0.9f)), 0.3f, &scene->bones,
                 &scene->spheres);
  }
  // The path the model gets, at every frame it spans: key ghosts stand on
  // it and it is drawn below.
  const std::vector<PathPoint>& path = doc_.data().path;
  const std::vector<PathPoint> dense = model_path(doc_.data());
  // Onion skin: every other key's pose where it stands at its frame (its own
  // root, else on the path), so the poses can be read along the path.
  if (view_.show_key_ghosts) {
    const DocumentData& d = doc_.data();
    const int now = static_cast<int>(std::lround(playhead_));
    for (const Keyframe& k : d.keys) {
      if (k.frame == now || !d.rig || k.local_rotations.size() != static_cast<size_t>(d.rig->num_joints()))
        continue;
      const Vec3 at = k.has_root ? k.root_position : standing_at(*rest_, dense, k.frame);
      std::vector<Vec3> gp(d.rig->num_joints());
      std::vector<Quat> gr(d.rig->num_joints());
      forward_kinematics(*d.rig, k.local_rotations.data(), at, gp.data(), gr.data());
      add_skeleton(*d.rig, gp.data(), gr.data(), std::vector<glm::vec4>(gp.size(), rgba(0.95f, 0.8f, 0.35f)),
                   0.25f, &scene->bones, &scene->spheres);
    }
  }
  // The authored path: control points (the selected one white, heading
  // overrides orange), the spline the model gets through them with a tick
  // across it every 5 frames (its timing) and an arrow every 10 frames
  // for the way the body faces; in waypoint mode only the points, joined
  // by faint straight lines for their order.
  const glm::vec4 path_c = rgba(0.35f, 0.75f, 0.95f), turned_c = rgba(1.0f, 0.6f, 0.2f);
  for (const PathPoint& p : path) {
    const glm::vec3 at(p.x, 0.5f, p.z);
    const glm::vec4 c = p.frame == path_tool_.selected_point ? rgba(1, 1, 1) : p.has_heading ? turned_c : path_c;
    scene->spheres.push_back(
        {glm::scale(glm::translate(glm::mat4(1.0f), at), glm::vec3(p.frame == path_tool_.selected_point ? 4.0f : 3.0f)),
         c});
  }
  const bool waypoints = doc_.data().settings.path_mode == "waypoints";
  auto segment = [&](const glm::vec3& a, const glm::vec3& b, const glm::vec4& c) {
    scene->lines.push_back({a, c});
    scene->lines.push_back({b, c});
  };
  for (const PathPoint& p : dense) {
    if (!p.has_heading || (!waypoints && p.frame % 10 != 0)) continue;
    const glm::vec3 at(p.x, 0.6f, p.z), fwd(std::sin(p.heading), 0.0f, std::cos(p.heading)),
        side(fwd.z, 0.0f, -fwd.x);
    const glm::vec3 tip = at + fwd * 14.0f;
    segment(at, tip, turned_c);
    segment(tip, tip - fwd * 5.0f + side * 4.0f, turned_c);
    segment(tip, tip - fwd * 5.0f - side * 4.0f, turned_c);
  }
  for (size_t i = 1; waypoints && i < path.size(); ++i)
    segment({path[i - 1].x, 0.5f, path[i - 1].z}, {path[i].x, 0.5f, path[i].z},
            rgba(0.35f, 0.75f, 0.95f, 0.35f));
  // Segments faster than a sprint in red (the status line says so too).
  const std::vector<float> speeds = segment_speeds(path, doc_.data().settings.fps);
  size_t seg = 0;
  for (size_t i = 1; !waypoints && i < dense.size(); ++i) {
    const glm::vec3 a(dense[i - 1].x, 0.5f, dense[i - 1].z), b(dense[i].x, 0.5f, dense[i].z);
    while (seg + 1 < path.size() && path[seg + 1].frame < dense[i].frame) ++seg;
    const bool too_fast = seg < speeds.size() && speeds[seg] > kSprintMetresPerSecond;
    segment(a, b, too_fast ? rgba(1.0f, 0.25f, 0.2f) : path_c);
    if (dense[i].frame % 5 == 0 && glm::length(b - a) > 1e-3f) {
      const glm::vec3 across = glm::normalize(glm::cross(b - a, glm::vec3(0, 1, 0))) * 4.0f;
      segment(b - across, b + across, path_c);
    }
  }
  // The root's path over the display clip, on the ground.
  if (const Clip* c = doc_.data().display_clip(); c && c->num_frames > 1) {
    for (int f = 1; f < c->num_frames; ++f) {
      const Vec3 a = c->root_positions[f - 1], b = c->root_positions[f];
      scene->lines.push_back({{a.x, 0.3f, a.z}, rgba(0.95f, 0.8f, 0.3f, 0.8f)});
      scene->lines.push_back({{b.x, 0.3f, b.z}, rgba(0.95f, 0.8f, 0.3f, 0.8f)});
    }
  }
  const ImVec2 fb = ImGui::GetIO().DisplayFramebufferScale;
  if (RotateGizmo g; selection_gizmo({view_.w / fb.x, view_.h / fb.y}, &g))
    add_rings(g, rings_.dragged >= 0 ? rings_.dragged : rings_.hovered, scene);
}

void App::draw_viewport(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  // No background: the scene is resolved into the framebuffer under this panel.
  ImGui::Begin("Viewport", nullptr,
               ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                   ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoScrollbar |
                   ImGuiWindowFlags_NoScrollWithMouse | ImGuiWindowFlags_NoBringToFrontOnFocus);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 size = ImGui::GetContentRegionAvail();
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 scale = io.DisplayFramebufferScale;
  view_.w = std::max(1, static_cast<int>(size.x * scale.x));
  view_.h = std::max(1, static_cast<int>(size.y * scale.y));
  view_.x = static_cast<int>(origin.x * scale.x);
  view_.y = static_cast<int>((io.DisplaySize.y - origin.y - size.y) * scale.y);  // GL: from the bottom
  ImDrawList* dl = ImGui::GetWindowDrawList();
  ImGui::InvisibleButton("##view", ImVec2(std::max(size.x, 1.0f), std::max(size.y, 1.0f)),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  const bool hovered = ImGui::IsItemHovered();
  const bool active = ImGui::IsItemActive();

  // Hover picking: the nearest joint sphere the mouse ray hits.
  view_.hovered_joint = -1;
  if (hovered) {
    const Ray ray = view_.camera.ray(io.MousePos.x - origin.x, io.MousePos.y - origin.y, size.x, size.y);
    const std::vector<Vec3> p = shown_pose().positions;
    float best = 1e30f;
    for (int j = 0; j < static_cast<int>(p.size()); ++j) {
      const float t = ray_sphere(ray, p[j], kPickRadius);
      if (t >= 0.0f && t < best) best = t, view_.hovered_joint = j;
    }
  }

  if (path_tool_.on) path_tool(origin, size, hovered);
  const bool rotating = rotate_tool(origin, size, hovered);
  // Camera: left drag orbits (shift: pans; in path mode or on a ring the
  // left button edits), middle or right drag pans, wheel zooms.
  if (active && !((path_tool_.on || rotating) && ImGui::IsMouseDown(ImGuiMouseButton_Left))) {
    const ImVec2 d = io.MouseDelta;
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 2.0f) && !io.KeyShift) {
      const float k = glm::radians(prefs_.orbit_degrees_per_pixel);
      view_.camera.orbit(-d.x * k, d.y * k);
    } else if (ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 1.0f) ||
               ImGui::IsMouseDragging(ImGuiMouseButton_Right, 1.0f) ||
               (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 2.0f) && io.KeyShift)) {
      view_.camera.pan(d.x, d.y, size.y);
    }
  }
  if (hovered && io.MouseWheel != 0.0f) view_.camera.zoom(io.MouseWheel);
  // A click (released without a drag) selects the joint under the mouse, or clears.
  if (!path_tool_.on && !rotating && hovered && ImGui::IsMouseReleased(ImGuiMouseButton_Left) &&
      ImGui::GetMouseDragDelta(ImGuiMouseButton_Left, 2.0f).x == 0.0f &&
      ImGui::GetMouseDragDelta(ImGuiMouseButton_Left, 2.0f).y == 0.0f) {
    selected_joint_ = view_.hovered_joint;
  }

  // World-axes gizmo, bottom left: the world axes turned by the view.
  const glm::mat3 rot(view_.camera.view());
  const ImVec2 c(origin.x + 42.0f, origin.y + size.y - 42.0f);
  const struct {
    glm::vec3 axis;
    ImU32 color;
    const char* label;
  } axes[3] = {{{1, 0, 0}, IM_COL32(230, 80, 80, 255), "X"},
               {{0, 1, 0}, IM_COL32(110, 200, 90, 255), "Y"},
               {{0, 0, 1}, IM_COL32(90, 140, 240, 255), "Z"}};
  dl->AddCircleFilled(c, 34.0f, IM_COL32(30, 30, 34, 160));
  for (const auto& a : axes) {
    const glm::vec3 v = rot * a.axis;
    const ImVec2 tip(c.x + v.x * 26.0f, c.y - v.y * 26.0f);
    dl->AddLine(c, tip, a.color, 2.0f);
    dl->AddText(ImVec2(tip.x - 3.0f, tip.y - 7.0f), a.color, a.label);
  }
  // Scale note, tool state and hovered joint name.
  dl->AddText(ImVec2(origin.x + 8.0f, origin.y + 6.0f), IM_COL32(200, 200, 200, 200),
              "grid: 50 cm, bright lines 1 m");
  ImGui::SetCursorScreenPos(ImVec2(origin.x + size.x - 300.0f, origin.y + 4.0f));
  if (bool f = view_.follow; ImGui::Checkbox("Follow", &f)) set_follow(f);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The camera moves with the character (F frames it, Shift+F the clip)");
  ImGui::SameLine();
  ImGui::Checkbox("Body", &view_.show_body);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("A skinned body on the skeleton (B); off: bones");
  ImGui::SameLine();
  ImGui::Checkbox("Path tool (P)", &path_tool_.on);
  if (path_tool_.on) {
    dl->AddText(ImVec2(origin.x + 8.0f, origin.y + 22.0f), IM_COL32(120, 200, 240, 255),
                "path: click the ground to add a point, drag to sketch; drag points, right-click deletes");
  }
  if (rings_.dragged >= 0) {
    char angle[32];
    std::snprintf(angle, sizeof angle, "%c %.1f deg", "XYZ"[rings_.dragged], glm::degrees(rings_.angle));
    dl->AddText(ImVec2(io.MousePos.x + 14.0f, io.MousePos.y + 4.0f), IM_COL32(255, 230, 120, 255), angle);
  } else if (view_.hovered_joint >= 0) {
    dl->AddText(ImVec2(io.MousePos.x + 14.0f, io.MousePos.y + 4.0f), IM_COL32(255, 230, 160, 255),
                shown_skeleton().names[view_.hovered_joint].c_str());
  }
  ImGui::End();
  ImGui::PopStyleVar();
}

}  // namespace mofa
