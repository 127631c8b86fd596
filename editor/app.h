// The editor application: the document, the view state (playhead, camera,
// selection) and the UI. The platform layer (window.cpp or headless.cpp)
// owns the GL context and feeds ImGui's input; App draws the same frame for
// both.
#pragma once

#include <imgui.h>

#include <memory>
#include <string>
#include <vector>

#include "clip/contacts.h"
#include "document/document.h"
#include "eval/clip_metrics.h"
#include "file_dialog.h"
#include "generation.h"
#include "gl/imgui_renderer.h"
#include "prefs.h"
#include "render/scene_renderer.h"
#include "viewport/camera.h"
#include "viewport/rotate_gizmo.h"

namespace mofa {

class App {
 public:
  App();
  ~App();

  // GL must be current and ImGui's context created. Loads shaders (errors
  // name the file) and the default rig.
  bool init(std::string* error);
  // A project (.json) or a clip (.bvh, imported as the reference). False
  // with *error naming the file; the open document is then unchanged.
  bool open(const std::string& path, std::string* error);
  void set_frame(float frame) { playhead_ = frame; }
  void set_playing(bool p) { playing_ = p; }
  void select_joint(int j) { selected_joint_ = j; }
  // The camera follows the character over the ground (on by default; the
  // viewport's header toggles it); turning it on frames the character.
  void set_follow(bool f);
  int last_frame() const;
  // Playback loops over [start, end] (the timeline's fields); end -1: the last frame.
  int play_start() const;
  int play_end() const;
  // The viewport in framebuffer pixels (x, y from the bottom, w, h) as last drawn.
  void viewport_rect(int* x, int* y, int* w, int* h) const {
    *x = view_x_, *y = view_y_, *w = view_w_, *h = view_h_;
  }
  // Its width over height; before the first frame, a wide window's 1.6.
  float view_aspect() const { return view_h_ > 0 ? static_cast<float>(view_w_) / view_h_ : 1.6f; }
  // The model Generate uses (default: the shipped one). Takes effect for
  // the next generation.
  void set_model_path(const std::string& path);
  bool generating() const { return generation_ && generation_->running(); }
  // Headless mode: recent files, preferences and the recovery file of the
  // user's own sessions are left alone, and wall-clock times go to stdout
  // instead of the status line, so a scripted render repeats pixel for pixel.
  void set_headless(bool h) { headless_ = h, recovery_on_ = !h; }
  // Autosave every `seconds` of the frames' time into the recovery file even
  // headless (scripted crash-recovery tests); headless it is otherwise off.
  void set_autosave(int seconds) { prefs_.autosave_seconds = seconds, recovery_on_ = seconds > 0; }
  // Offers the recovery file, if there is one, in a dialog.
  void check_recovery();

  // One frame: ImGui::NewFrame .. Render, the 3D view, then the UI into the
  // bound framebuffer 0 of fb_width x fb_height pixels. dt in seconds.
  void frame(float dt, int fb_width, int fb_height);
  bool wants_quit() const { return quit_; }
  // Reads back the framebuffer just drawn (call after frame()) as PNG.
  static bool save_screenshot(const std::string& path, int fb_width, int fb_height, std::string* error);
  // RGB rows top to bottom of a rectangle of framebuffer 0 (x, y from the bottom).
  static std::vector<uint8_t> read_pixels_rgb(int x, int y, int w, int h);
  // Set by View > Save Screenshot (F12); the platform layer takes it after the frame.
  std::string take_screenshot_request();
  void request_quit();  // the window's close button: asks about unsaved changes
  // Call on a clean exit: removes the recovery file when nothing is unsaved.
  void shutdown();

  const Document& document() const { return doc_; }
  Document& document() { return doc_; }
  const std::string& status() const { return status_; }

 private:
  // ui_*.cpp
  void draw_menu();
  void draw_viewport(float x, float y, float w, float h);
  void draw_timeline(float x, float y, float w, float h);
  void draw_inspector(float x, float y, float w, float h);
  void draw_status(float x, float y, float w, float h);
  void draw_dialogs();
  void handle_shortcuts();
  void build_scene(Scene* scene, float aspect);

  // Generate (ui_generate.cpp): request from the document,
  // model on the worker, result as one undoable edit.
  void start_generate();
  // The same for frames [range_first_, range_last_] of the generated clip,
  // keeping the rest (document_request.h range_request).
  void start_regenerate_range();
  void poll_generate(float dt);
  void draw_generate_controls();

  // Authoring (ui_tools.cpp): keys from the current pose, the path tool.
  void add_key_at_playhead();
  void delete_key_at_playhead();
  void mirror_key_at_playhead();  // left/right swapped (clip_ops.h mirror)
  void copy_pose();
  void paste_pose();  // the copied pose becomes the key at the playhead
  void path_tool(const ImVec2& origin, const ImVec2& size, bool hovered);
  void draw_path_inspector();  // ui_path.cpp
  // The selected joint's rotate rings (viewport_px: the viewport's size in
  // UI pixels); false when nothing can be posed: no joint selected, the
  // path tool on, or a clip whose skeleton is not the rig's.
  bool selection_gizmo(const glm::vec2& viewport_px, RotateGizmo* g) const;
  // Hover and drag of the rings; true while the left button belongs to
  // them (from the press on a ring to its release): no orbit, no selection.
  bool rotate_tool(const ImVec2& origin, const ImVec2& size, bool hovered);
  // Sets joint j's local rotation in the key at the playhead (a new key of
  // the shown pose when there is none). Needs the shown skeleton to be the rig's.
  void pose_joint(int j, const Quat& local, uint64_t merge_key);
  void edit(const std::string& label, DocumentData next, uint64_t merge_key = 0);

  // File dialogs (ui_files.cpp): the desktop's, else the editor's browser,
  // starting at `start` (a file or folder; empty: the working folder).
  void open_file_dialog(int dialog, const std::string& start);
  void open_browser(int dialog, const std::string& start);  // the editor's own
  void poll_file_dialog();
  void draw_file_browser();
  void file_chosen(int dialog, const std::string& path);

  void new_document();
  void save(bool save_as);
  bool save_to(const std::string& path);
  void import_clip(const std::string& path);  // File > Import Clip: the reference
  // File > Import Character (ui_character.cpp): one undoable edit; the
  // status line says how many of its joints the rig drives.
  void import_character(const std::string& path);
  void remove_character();
  void draw_character_inspector();
  void open_export_dialog();
  void export_to(const std::string& path);  // the display clip, by the file's extension
  void autosave(float dt);
  void remember(const std::string& path);  // recent files
  void request(int action);                // asks to save first when there are unsaved changes
  void run_action(int action);

  // The skeleton drawn now (the display clip's, else the rig) and its pose
  // at the playhead: the key posed there (posed_key), else the clip, else
  // SLERP between keys, else the rest pose.
  const Skeleton& shown_skeleton() const;
  void current_pose(std::vector<Quat>* rotations, Vec3* root) const;
  // That pose with its joints' global positions and rotations (FK).
  struct ShownPose {
    std::vector<Quat> local, global;
    Vec3 root{0.0f};
    std::vector<Vec3> positions;
  };
  ShownPose shown_pose() const;
  // That pose on the document's character (through its joint map): false
  // when there is none or the shown skeleton cannot drive it.
  bool character_pose(const Skeleton& shown, const ShownPose& pose, std::vector<Vec3>* positions,
                      std::vector<Quat>* rotations) const;
  // The key at the playhead's frame while paused, when the shown skeleton
  // is the rig's: the viewport shows it, so posing edits what is seen.
  const Keyframe* posed_key() const;
  // Where a key without a root stands at `frame`: on the path (else the
  // origin) at the rig's standing height, as the model will place it.
  // `path`: the document's model_path.
  Vec3 standing_at(const std::vector<PathPoint>& path, int frame) const;
  void reset_view();       // a new document's playhead, selection and ranges
  void frame_all();        // the whole display clip (Shift+F)
  void frame_character();  // the body at the playhead, with room to move (F)
  void frame_selected();   // the selected joint, else frame_character
  void reframe();          // after opening: the character when following, else the clip
  void set_status(const std::string& s, bool error = false);
  void request_screenshot();

  Document doc_;
  std::shared_ptr<const Clip> rest_;  // the default rig and its standing pose
  Prefs prefs_;
  std::unique_ptr<Generation> generation_;
  std::vector<std::shared_ptr<const Clip>>
      candidates_;  // of the last generation; the chosen one is `generated`
  std::vector<std::vector<float>>
      candidate_contacts_;  // their contact probabilities (DocumentData::generated_contacts)
  int range_first_ = -1,
      range_last_ = -1;     // the frames Regenerate range redoes (shift+drag on the ruler); -1: none
  bool range_set_ = false;  // the user set the range (drag or fields): only then is its band drawn
  std::shared_ptr<const Clip> range_base_;  // while a range job runs: the clip its results are spliced into
  std::vector<float> range_contacts_;       // and that clip's contact probabilities
  int job_first_ = 0, job_last_ = 0, job_offset_ = 0;  // that job's range; its request starts at job_offset_
  float longest_frame_ms_ = 0.0f;
  // Foot contacts of the display clip, recomputed when the clip changes.
  const FootContacts* contacts();
  // Overlays of the display clip against the document's keys and path
  // (eval/clip_metrics.h), recomputed when any of the three changes. The
  // keys and path are measured only when the clip runs at the document's
  // rate (a 30 fps reference has other frame numbers).
  const ClipMetrics* metrics();
  void draw_metrics();
  // Lock feet on or off (settings.lock_feet, edits.h relock): one undoable
  // edit; the status line gives foot sliding before and after.
  void toggle_lock_feet();
  // Ctrl+Z / Ctrl+Y and the Edit menu: says what it undid in the status line.
  void undo(bool redo);
  // Once per path edit: a segment faster than a sprint is named in the status line.
  void warn_fast_path();
  std::vector<PathPoint> warned_path_;  // the path warn_fast_path last looked at
  const Clip* metrics_clip_ = nullptr;
  std::vector<Keyframe> metrics_keys_;
  std::vector<PathPoint> metrics_path_;
  bool metrics_ok_ = false;
  ClipMetrics metrics_;
  int plot_ = 0;  // the timeline's per-frame curve: 0 off, 1 foot slide, 2 path deviation, 3 acceleration, 4 stance
  const Clip* contacts_clip_ = nullptr;
  bool contacts_ok_ = false;
  FootContacts contacts_;  // the display clip's contacts, found again only when contacts_clip_ changes
  double generate_pressed_at_ = 0.0;
  uint64_t generate_changes_ = 0;  // the document's change count when the running job started
  bool warned_stale_ = false;      // an edit since then has been pointed out
  gl::ImGuiRenderer imgui_;
  SceneRenderer scene_renderer_;
  OrbitCamera camera_;
  float playhead_ = 0.0f;
  bool playing_ = false, loop_ = true, show_grid_ = true, show_key_ghosts_ = true, quit_ = false,
       headless_ = false, follow_ = true, show_body_ = true;
  // The mannequin for the skeleton shown (made again when it changes); null
  // for a skeleton it cannot fit (bones are drawn instead).
  std::shared_ptr<const Character> body_for(const Skeleton& skeleton);
  std::shared_ptr<const Character> body_;
  Skeleton body_skeleton_;
  bool software_gl_ = false;  // llvmpipe and the like: antialiasing costs most of a frame
  bool recovery_on_ = true;  // autosave writes, a save or a clean exit removes, the recovery file
  Vec3 followed_root_{0.0f};  // the root the follow camera last moved with
  int selected_joint_ = -1, hovered_joint_ = -1;
  int view_x_ = 0, view_y_ = 0, view_w_ = 0, view_h_ = 0;  // viewport in framebuffer pixels, set by the UI
  float autosave_clock_ = 0.0f;
  uint64_t autosaved_changes_ = 0;
  std::string status_, screenshot_request_;
  int screenshot_count_ = 0;
  bool status_error_ = false;

  // Dialog state.
  int pending_action_ = 0;    // waiting for "save changes?"
  std::string pending_path_;  // the file a pending Open Recent opens
  int path_dialog_ = 0;       // the editor's browser is open for this (app_actions.h), waiting for a path
  char path_buf_[1024] = {0};
  std::string browse_folder_, browse_listed_, browse_error_;  // the folder shown, and the one listed
  std::vector<DirEntry> browse_entries_;
  bool browse_refocus_ = false;  // the path field takes the keyboard again next frame
  std::string browse_pending_text_;  // set_browse_text's text, for the field while it is active
  void set_browse_text(const std::string& text);
  std::unique_ptr<NativeFileDialog> native_dialog_;  // the desktop's dialog, while one is open
  int native_kind_ = 0;                               // what it is choosing for
  bool show_shortcuts_ = false, show_prefs_ = false, show_about_ = false;
  bool offer_recovery_ = false;
  bool path_mode_ = false;                     // the viewport's left button draws the path
  int dragged_point_ = -1;                     // frame of the path point being dragged, -1 none
  int selected_point_ = -1;                    // frame of the path point the inspector edits, -1 none
  bool sketching_ = false;                     // a left drag from empty ground is drawing the path
  int dragged_dot_ = -1;                       // frame of the path point being retimed on the timeline
  int range_anchor_ = -1;                      // where a shift+drag on the ruler began
  int dragged_key_ = -1;                       // frame of the key being dragged on the timeline
  float view_first_ = 0.0f, view_span_ = 0.0f;  // the timeline shows frames [first, first + span]; span 0: all
  int play_first_ = 0, play_last_ = -1;         // the playback range; -1: to the last frame
  uint64_t gesture_ = 0;                       // merge key of the current drag
  int ring_hovered_ = -1, ring_dragged_ = -1;  // rotate ring axis under the mouse / being dragged
  float ring_angle_ = 0.0f;                    // radians the drag has turned so far
  glm::vec2 ring_mouse_{0.0f};                 // the mouse at the drag's last step, viewport pixels
  Quat ring_start_{1, 0, 0, 0};                // the joint's local rotation when the drag began
  std::vector<Quat> pose_clipboard_;
  int key_group_ = -1;  // what K keys: -1 the whole pose, else a BodyGroup (a partial key)
  Vec3 root_clipboard_{0.0f};
  std::string recovery_when_, recovery_original_;
};

}  // namespace mofa
