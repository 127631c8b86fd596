// The editor application: the document, the view state (playhead, camera,
// selection) and the UI. The platform layer (window.cpp or headless.cpp)
// owns the GL context and feeds ImGui's input; App draws the same frame for
// both.
#pragma once

#include <imgui.h>

#include <memory>
#include <string>
#include <vector>

#include "document/clip_overlays.h"
#include "document/document.h"
#include "document/shown_pose.h"
#include "gl/imgui_renderer.h"
#include "prefs.h"
#include "render/scene_renderer.h"
#include "ui_files.h"
#include "ui_generate.h"
#include "ui_dialogs.h"
#include "ui_path.h"
#include "ui_timeline.h"
#include "ui_tools.h"
#include "ui_viewport.h"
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
    *x = view_.x, *y = view_.y, *w = view_.w, *h = view_.h;
  }
  // Its width over height; before the first frame, a wide window's 1.6.
  float view_aspect() const { return view_.h > 0 ? static_cast<float>(view_.w) / view_.h : 1.6f; }
  // The models Generate and a drag's previews use (default: the shipped one
  // and the live one; an empty preview path: the main model previews too).
  // Takes effect for the next generation.
  void set_model_path(const std::string& path, const std::string& preview_path = "");
  bool generating() const { return job_.generation && job_.generation->running(); }
  // Live mode (on by default in the window, off headless unless asked).
  void set_live(bool on);
  void generate() { start_generate(); }  // Ctrl+G
  void new_document();                    // File > New, once any unsaved changes were dealt with
  size_t candidates() const { return job_.candidates.size(); }  // of the last generation, drawn as ghosts
  void keep_candidate();  // the chosen one stays, the others (and their ghosts) go
  // Ctrl+Z / Ctrl+Y and the Edit menu: says what it undid in the status line.
  void undo(bool redo);
  // The document's change count when the job that made the shown clip
  // started (0: none yet): a drag's input is on screen once this reaches it.
  uint64_t shown_changes() const { return job_.shown_changes; }
  // What dragging path point `frame` to (x, z) cm does (the path tool's
  // edit; end: the button is released). For --bench-drag and tests.
  bool drag_path_point(int frame, float x, float z, bool end);
  // Headless mode: recent files, preferences and the recovery file of the
  // user's own sessions are left alone, and wall-clock times go to stdout
  // instead of the status line, so a scripted render repeats pixel for pixel;
  // live mode is off (a script or --live turns it on).
  void set_headless(bool h) { headless_ = h, autosave_.recovery_on = !h, job_.live = !h; }
  // Autosave every `seconds` of the frames' time into the recovery file even
  // headless (scripted crash-recovery tests); headless it is otherwise off.
  void set_autosave(int seconds) { prefs_.autosave_seconds = seconds, autosave_.recovery_on = seconds > 0; }
  // Offers the recovery file, if there is one, in a dialog.
  void check_recovery();
  // The dialog's Restore: the recovery file's document, and the candidates
  // of its last generation (the ghosts, the one chosen). False with *error
  // set when it cannot be read, unset when there is none.
  bool restore_recovery(std::string* error);

  // One frame: ImGui::NewFrame .. Render, the 3D view, then the UI into the
  // bound framebuffer 0 of fb_width x fb_height pixels. dt in seconds.
  void frame(float dt, int fb_width, int fb_height);
  bool wants_quit() const { return quit_; }
  // Whether the next frame should be drawn at once: playback, a job, a file
  // dialog, or input in the last few frames. Otherwise the window waits for
  // input (window.cpp): under llvmpipe each frame costs ~13 ms of a core,
  // which an idle editor at 60 Hz would take from the model on 2 cores.
  bool busy() const;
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
  const std::string& status() const { return status_.text; }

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
  // The same for frames [job_.range_first, job_.range_last] of the generated clip,
  // keeping the rest (document_request.h range_request).
  void start_regenerate_range();
  void poll_generate(float dt);
  // Every job starts here: what it was asked goes with it (ui_generate.h JobInputs).
  void submit_job(const GenerateRequest& request, JobInputs in);
  // A finished job's clips into the document: one undoable edit for
  // Generate, an amend of the edit's for a preview or the release pass.
  void take_job_result(const JobInputs& in, std::vector<Clip>* clips, std::vector<std::vector<float>>* contacts);
  // Live mode (ui_generate.cpp): starts, cancels or finishes the background
  // job that follows the document's edits.
  void poll_live();
  void start_live(GenerationJob::Kind kind);
  // The document's inputs as seen: the live job starts only for what differs.
  void mark_inputs_seen();
  // Cancels the job and drops its result, also one that finished and waits
  // to be taken: File > New and Open, and undo of a live preview.
  void drop_job();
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

  // The pose at the playhead (document/shown_pose.h) on the skeleton drawn now.
  const Skeleton& shown_skeleton() const { return mofa::shown_skeleton(doc_.data()); }
  ShownPose shown_pose() const { return mofa::shown_pose(doc_.data(), *rest_, playhead_, playing_); }
  const Keyframe* posed_key() const { return mofa::posed_key(doc_.data(), playhead_, playing_); }
  // That pose on the document's character (through its joint map): false
  // when there is none or the shown skeleton cannot drive it.
  bool character_pose(const Skeleton& shown, const ShownPose& pose, std::vector<Vec3>* positions,
                      std::vector<Quat>* rotations) const;
  // The mannequin for the skeleton shown (view_.body, made again when it changes).
  std::shared_ptr<const Character> body_for(const Skeleton& skeleton);
  void reset_view();       // a new document's playhead, selection, ranges; the old one's job and candidates go
  void frame_all();        // the whole display clip (Shift+F)
  void frame_character();  // the body at the playhead, with room to move (F)
  void frame_selected();   // the selected joint, else frame_character
  void reframe();          // after opening: the character when following, else the clip
  void set_status(const std::string& s, bool error = false);
  void request_screenshot();
  void draw_metrics();
  // Lock feet on or off (settings.lock_feet, edits.h relock): one undoable
  // edit; the status line gives foot sliding before and after.
  void toggle_lock_feet();
  int quiet_frames_ = 0;  // frames since the last input (busy())
  // Once per path edit: a segment faster than a sprint is named in the status line.
  void warn_fast_path();
  void set_browse_text(const std::string& text);  // the browser's path field

  // The rooms: each tool's state lives in the header of the file that draws it.
  Document doc_;
  std::shared_ptr<const Clip> rest_;  // the default rig and its standing pose
  Prefs prefs_;
  gl::ImGuiRenderer imgui_;
  SceneRenderer scene_renderer_;
  float playhead_ = 0.0f;
  bool playing_ = false, quit_ = false, headless_ = false;
  int selected_joint_ = -1;
  uint64_t gesture_ = 0;  // merge key of the current drag (document/merge_keys.h)
  ViewportState view_;
  TimelineState timeline_;
  PathToolState path_tool_;
  RotateRingsState rings_;
  PoseClipboard clipboard_;
  FileBrowserState files_;
  GenerationJob job_;
  ClipOverlays overlays_;
  DialogState dialogs_;
  struct {
    float clock = 0.0f;
    uint64_t saved_changes = 0;
    bool recovery_on = true;  // autosave writes, a save or a clean exit removes, the recovery file
  } autosave_;
  struct {
    std::string text;
    bool error = false;
  } status_;
  struct {
    std::string request;  // set by View > Save Screenshot; the platform layer takes it
    int count = 0;
  } screenshot_;
};

}  // namespace mofa
