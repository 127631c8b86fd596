// App: start-up, files, autosave, playback and the per-frame driver. The
// panels are in ui_*.cpp.
#include "app.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "app_actions.h"
#include "bvh/bvh.h"
#include "clip/clip_ops.h"
#include "clip/foot_lock.h"
#include "document/edits.h"
#include "document/project_file.h"
#include "document/recovery.h"
#include "io/png.h"
#include "io/resources.h"

namespace mofa {

App::App() = default;
App::~App() = default;

bool App::init(std::string* error) {
  if (!headless_) {
    std::string warning;
    prefs_ = load_prefs(&warning);
    if (!warning.empty()) set_status(warning, true);
  }
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  view_.software_gl = renderer && (std::strstr(renderer, "llvmpipe") || std::strstr(renderer, "softpipe") ||
                              std::strstr(renderer, "Software"));
  if (!imgui_.init(error) || !scene_renderer_.init(prefs_.resolved_msaa(view_.software_gl), error)) return false;
  const std::string rig_path = resource_path("assets/rigs/default.bvh");
  auto rest = std::make_shared<Clip>();
  if (!load_bvh_clip(rig_path, rest.get(), error)) return false;
  rest_ = rest;
  set_model_path(shipped_model_path(), live_model_path());
  new_document();
  return true;
}

void App::reset_view() {
  playhead_ = 0.0f;
  selected_joint_ = -1;
  timeline_.play_first = 0, timeline_.play_last = -1, timeline_.view_first = timeline_.view_span = 0.0f;  // a new clip's own ranges
  // The last document's job, candidates and range go with it.
  drop_job();
  job_.candidates.clear(), job_.candidate_contacts.clear();
  job_.range_first = job_.range_last = -1, job_.range_set = false;
}

void App::new_document() {
  DocumentData d;
  d.rig = std::make_shared<Skeleton>(rest_->skeleton);
  doc_ = Document(std::move(d));
  mark_inputs_seen();
  reset_view();
  view_.camera = OrbitCamera();
  view_.followed_root = shown_pose().root;
  autosave_.saved_changes = doc_.change_count();
}

bool App::open(const std::string& path, std::string* error) {
  bool cut = false;  // a BVH longer than a document may be
  const std::string ext = std::filesystem::path(path).extension().string();
  std::string note;  // a clip of another skeleton, retargeted onto the rig
  if (ext == ".bvh" || ext == ".BVH") {
    auto clip = std::make_shared<Clip>();
    if (!load_reference_clip(path, rest_->skeleton, clip.get(), &note, error)) return false;
    DocumentData d;
    d.rig = std::make_shared<Skeleton>(rest_->skeleton);
    std::error_code ec;
    d.reference_path = std::filesystem::absolute(path, ec).lexically_normal().string();
    d.reference = clip;
    // The document's length covers the clip at the model's rate, up to the
    // longest request.
    const int covers = static_cast<int>(std::floor(clip->duration_s() * d.settings.fps + 1e-3)) + 1;
    d.settings.frames = std::clamp(covers, 1, kMaxRequestFrames);
    cut = covers > kMaxRequestFrames;
    std::string why;
    if (!validate_document(d, &why)) {
      *error = path + ": " + why;
      return false;
    }
    doc_ = Document(std::move(d));
  } else if (ext != ".json" && ext != ".JSON") {
    // Not a project: say what it is and where it goes instead of a JSON parse error.
    static const char* const kCharacters[] = {".fbx", ".FBX", ".glb", ".GLB", ".gltf", ".GLTF", ".dae", ".DAE"};
    const bool character = std::find(std::begin(kCharacters), std::end(kCharacters), ext) != std::end(kCharacters);
    *error = path + (character ? ": a character file; use File > Import Character for its mesh and rig, or File > "
                                 "Import Clip for its animation"
                               : ": not a project (.json) or a clip (.bvh); File > Open reads those");
    return false;
  } else {
    DocumentData d;
    std::vector<std::string> warnings;
    if (!load_project(path, &d, error, &warnings)) return false;
    doc_ = Document(std::move(d));
    doc_.set_path(path);
    for (const std::string& w : warnings) set_status(w, true);
  }
  autosave_.saved_changes = doc_.change_count();
  mark_inputs_seen();
  reset_view();
  remember(path);
  reframe();
  if (cut)
    set_status("Opened " + path + ": the document is its first " + std::to_string(kMaxRequestFrames) +
                   " frames (2 minutes), the longest a generation can be",
               true);
  if (status_.text.empty() || !status_.error) set_status("Opened " + path + (note.empty() ? "" : ": " + note));
  return true;
}

void App::import_clip(const std::string& path) {
  auto clip = std::make_shared<Clip>();
  std::string error, note;
  if (!load_reference_clip(path, *doc_.data().rig, clip.get(), &note, &error)) return set_status(error, true);
  DocumentData d = doc_.data();
  std::error_code ec;
  d.reference_path = std::filesystem::absolute(path, ec).lexically_normal().string();
  d.reference = clip;
  if (!doc_.apply("Import Clip", std::move(d), 0, &error)) return set_status(error, true);
  reframe();
  set_status("Imported " + path + " as the reference clip" + (note.empty() ? "" : ": " + note));
}

bool App::save_to(const std::string& path) {
  std::string error;
  if (!save_project(path, doc_.data(), &error)) {
    set_status(error, true);  // the document keeps its changes and stays dirty
    return false;
  }
  doc_.set_path(path);
  doc_.mark_saved();
  if (autosave_.recovery_on) discard_recovery();
  autosave_.saved_changes = doc_.change_count();
  remember(path);
  set_status("Saved " + path);
  return true;
}

void App::save(bool save_as) {
  if (save_as || doc_.path().empty()) {
    return open_file_dialog(kDialogSaveAs,
                            doc_.path().empty() ? prefs_.new_document_path(std::getenv("HOME")) : doc_.path());
  }
  save_to(doc_.path());
}

void App::remember(const std::string& path) {
  if (headless_) return;
  std::error_code ec;
  prefs_.add_recent(std::filesystem::absolute(path, ec).lexically_normal().string());
  std::string error;
  save_prefs(prefs_, &error);  // recent files are a convenience; a failure is not worth a dialog
}

void App::autosave(float dt) {
  if (!autosave_.recovery_on || prefs_.autosave_seconds <= 0) return;
  autosave_.clock += dt;
  if (autosave_.clock < prefs_.autosave_seconds) return;
  autosave_.clock = 0.0f;
  if (!doc_.dirty() || doc_.change_count() == autosave_.saved_changes) return;
  std::string error;
  if (write_recovery(doc_.data(), {job_.candidates, job_.candidate_contacts}, doc_.path(), &error)) {
    autosave_.saved_changes = doc_.change_count();
  } else {
    set_status("Autosave failed: " + error, true);
  }
}

void App::check_recovery() {
  Recovery r;
  std::string error;
  if (read_recovery(&r, &error)) {
    dialogs_.offer_recovery = true;
    dialogs_.recovery_when = r.written_at;
    dialogs_.recovery_original = r.original_path;
  } else if (!error.empty()) {
    set_status("Recovery file not readable, left in place: " + error, true);
  }
}

bool App::restore_recovery(std::string* error) {
  Recovery r;
  if (!read_recovery(&r, error)) return false;
  doc_ = Document(std::move(r.data));
  doc_.set_path(r.original_path);
  job_.candidates = std::move(r.candidates.clips);
  job_.candidate_contacts = std::move(r.candidates.contacts);
  // Restored work is unsaved until the user saves it; keep the recovery file until then.
  DocumentData same = doc_.data();
  doc_.apply("Restore", std::move(same));
  mark_inputs_seen();
  reframe();
  return true;
}

void App::shutdown() {
  if (autosave_.recovery_on && !doc_.dirty()) discard_recovery();
}

void App::request(int action) {
  if (doc_.dirty() && action != kActionNone) {
    dialogs_.pending_action = action;
    return;
  }
  run_action(action);
}

void App::request_quit() { request(kActionQuit); }

void App::run_action(int action) {
  switch (action) {
    case kActionNew:
      new_document();
      set_status("New document");
      break;
    case kActionOpen:
      open_file_dialog(kDialogOpen, doc_.path());
      break;
    case kActionOpenPath: {
      std::string error;
      if (!open(dialogs_.pending_path, &error)) set_status(error, true);
      break;
    }
    case kActionQuit:
      if (autosave_.recovery_on && !doc_.dirty()) discard_recovery();
      quit_ = true;
      break;
    default:
      break;
  }
}

int App::last_frame() const { return std::max(0, doc_.data().settings.frames - 1); }

int App::play_start() const { return std::clamp(timeline_.play_first, 0, last_frame()); }

int App::play_end() const {
  return timeline_.play_last < 0 ? last_frame() : std::clamp(timeline_.play_last, play_start(), last_frame());
}

void App::frame_all() {
  const Clip* c = doc_.data().display_clip();
  if (!c || c->num_frames == 0) {
    view_.camera = OrbitCamera();
    return;
  }
  const std::vector<Vec3> p = clip_joint_positions(*c);
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const Vec3& v : p) lo = glm::min(lo, v), hi = glm::max(hi, v);
  view_.camera.frame(lo, hi, view_aspect());
}

void App::frame_character() {
  const ShownPose pose = shown_pose();
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const Vec3& v : pose.positions) lo = glm::min(lo, v), hi = glm::max(hi, v);
  lo.y = std::min(lo.y, 0.0f);  // the ground under the feet stays in view
  // A tenth more than the body: it fills about half the view's height, as
  // an animator frames one, with room for a stride.
  const glm::vec3 mid = 0.5f * (lo + hi), half = 0.55f * (hi - lo);
  view_.camera.frame(mid - half, mid + half, view_aspect());
  view_.followed_root = pose.root;
}

void App::reframe() { view_.follow ? frame_character() : frame_all(); }

void App::frame_selected() {
  const Skeleton& sk = shown_skeleton();
  if (selected_joint_ < 0 || selected_joint_ >= sk.num_joints()) return frame_character();
  const glm::vec3 at = shown_pose().positions[selected_joint_];
  view_.camera.frame(at - glm::vec3(30.0f), at + glm::vec3(30.0f),
                view_aspect());
}

void App::set_follow(bool f) {
  view_.follow = f;
  if (f) frame_character();
}

void App::set_status(const std::string& s, bool error) {
  status_.text = s;
  status_.error = error;
}

std::vector<uint8_t> App::read_pixels_rgb(int x, int y, int w, int h) {
  glFinish();
  std::vector<uint8_t> rgba(static_cast<size_t>(w) * h * 4), rgb(static_cast<size_t>(w) * h * 3);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(x, y, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  for (int row = 0; row < h; ++row) {  // GL rows are bottom-up
    const uint8_t* src = rgba.data() + static_cast<size_t>(h - 1 - row) * w * 4;
    uint8_t* dst = rgb.data() + static_cast<size_t>(row) * w * 3;
    for (int i = 0; i < w; ++i)
      dst[3 * i] = src[4 * i], dst[3 * i + 1] = src[4 * i + 1], dst[3 * i + 2] = src[4 * i + 2];
  }
  return rgb;
}

bool App::save_screenshot(const std::string& path, int w, int h, std::string* error) {
  return write_png_rgb(path, w, h, read_pixels_rgb(0, 0, w, h), error);
}

std::string App::take_screenshot_request() {
  std::string r;
  r.swap(screenshot_.request);
  return r;
}

bool App::busy() const {
  // A few frames after input: ImGui settles hovers, releases and layouts over more than one.
  return playing_ || generating() || files_.native || !screenshot_.request.empty() || quiet_frames_ < 4;
}

void App::frame(float dt, int fb_width, int fb_height) {
  if (playing_) {
    // Inside the playback range: from its start when outside it.
    if (playhead_ < play_start() || playhead_ > play_end()) playhead_ = static_cast<float>(play_start());
    playhead_ += dt * doc_.data().settings.fps;
    if (playhead_ > play_end()) {
      if (timeline_.loop) {
        playhead_ = static_cast<float>(play_start());
      } else {
        playhead_ = static_cast<float>(play_end());
        playing_ = false;
      }
    }
  }
  playhead_ = std::clamp(playhead_, 0.0f, static_cast<float>(last_frame()));
  autosave(dt);
  poll_generate(dt);
  poll_file_dialog();
  if (view_.follow) {
    // Over the ground only: the root's bob would shake the view. By the
    // root's step, so a pan while following keeps its offset.
    const Vec3 root = shown_pose().root;
    view_.camera.target.x += root.x - view_.followed_root.x;
    view_.camera.target.z += root.z - view_.followed_root.z;
    view_.followed_root = root;
  }

  ImGui::NewFrame();
  const ImGuiIO& io = ImGui::GetIO();
  bool input = io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f || io.MouseWheel != 0.0f ||
               io.MouseWheelH != 0.0f || !io.InputQueueCharacters.empty();
  for (bool down : io.MouseDown) input |= down;
  for (bool down : io.KeysDown) input |= down;
  quiet_frames_ = input ? 0 : quiet_frames_ + 1;
  handle_shortcuts();
  warn_fast_path();
  draw_menu();
  const float top = ImGui::GetFrameHeight();
  const float status_h = ImGui::GetFrameHeight() + 4.0f;
  const float W = io.DisplaySize.x, H = io.DisplaySize.y;
  const float timeline_h = std::clamp(0.2f * H, 140.0f, 170.0f),
              inspector_w = std::clamp(0.24f * W, 230.0f, 320.0f);
  const float mid_h = std::max(50.0f, H - top - status_h - timeline_h);
  draw_viewport(0, top, std::max(50.0f, W - inspector_w), mid_h);
  draw_inspector(W - inspector_w, top, inspector_w, mid_h);
  draw_timeline(0, top + mid_h, W, timeline_h);
  draw_status(0, H - status_h, W, status_h);
  draw_dialogs();
  ImGui::Render();

  Scene scene;
  build_scene(&scene, view_aspect());
  scene_renderer_.render(scene, view_.w, view_.h);

  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, fb_width, fb_height);
  glClearColor(0.1f, 0.1f, 0.11f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  scene_renderer_.present(view_.x, view_.y);
  imgui_.render(ImGui::GetDrawData());
}

}  // namespace mofa
