// Generate: the request from the document runs on the worker (generation.h)
// while the UI keeps drawing; progress, cancel, the result as one edit, and
// the candidates to pick from.
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "app.h"
#include "document/document_request.h"
#include "document/edits.h"
#include "document/merge_keys.h"
#include "model/live.h"

namespace mofa {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

void App::set_model_path(const std::string& path, const std::string& preview_path) {
  if (generating()) return;
  job_.generation = std::make_unique<Generation>(path, preview_path);
  if (job_.live) job_.generation->preload();  // the first preview does not wait for the model
}

void App::set_live(bool on) {
  job_.live = on;
  if (on && job_.generation) job_.generation->preload();
}

void App::submit_job(const GenerateRequest& request, JobInputs in) {
  in.id = ++job_.submitted;
  in.asked = job_.asked = doc_.data();
  in.changes = job_.changes = doc_.change_count();
  in.pressed_at = now_s();
  job_.kind = in.kind;
  const bool preview = in.kind == GenerationJob::Kind::kLive;
  job_.release_pending = preview;
  job_.warned_stale = false;
  job_.generation->submit(request, std::make_shared<const JobInputs>(std::move(in)), preview);
}

void App::start_generate() {
  if (generating()) return set_status("Already generating: wait for it, or Cancel");
  job_.longest_frame_ms = 0.0f;
  submit_job(request_from_document(doc_.data()), JobInputs{});
  set_status("Generating...");
}

void App::start_regenerate_range() {
  GenerateRequest request;
  std::string error;
  if (generating()) return set_status("Already generating: wait for it, or Cancel");
  JobInputs in;
  if (!range_request(doc_.data(), job_.range_first, job_.range_last, &request, &in.offset, &error))
    return set_status(error, true);
  in.range_base = doc_.data().generated;
  in.range_contacts = doc_.data().generated_contacts;
  in.first = job_.range_first, in.last = job_.range_last;
  job_.longest_frame_ms = 0.0f;
  submit_job(request, in);
  set_status("Regenerating frames " + std::to_string(in.first) + "-" + std::to_string(in.last) + "...");
}

void App::poll_generate(float dt) {
  if (!job_.generation) return;
  if (job_.generation->running()) job_.longest_frame_ms = std::max(job_.longest_frame_ms, dt * 1000.0f);
  std::vector<Clip> clips;
  std::vector<std::vector<float>> contacts;
  std::string error;
  std::shared_ptr<const JobInputs> in;
  const bool ok = job_.generation->take_result(&clips, &contacts, &error, &in);
  if (!in || in->id <= job_.dropped_through) return poll_live();  // none, or dropped (drop_job)
  if (!ok) {
    const bool live = in->kind != GenerationJob::Kind::kGenerate;
    if (live && error == "cancelled") error.clear();  // superseded by a newer edit
    if (!error.empty())
      set_status(error == "cancelled" ? "Generation cancelled" : "Generate failed: " + error,
                 error != "cancelled");
    return poll_live();
  }
  take_job_result(*in, &clips, &contacts);
  poll_live();
}

void App::take_job_result(const JobInputs& in, std::vector<Clip>* clips, std::vector<std::vector<float>>* contacts) {
  // The candidate the user chose stays chosen (by its number) where the new set has it.
  const size_t chosen =
      std::find(job_.candidates.begin(), job_.candidates.end(), doc_.data().generated) - job_.candidates.begin();
  job_.candidates.clear();
  job_.candidate_contacts.clear();
  for (size_t i = 0; i < clips->size(); ++i) {
    Clip& c = (*clips)[i];
    std::vector<float>& p = (*contacts)[i];
    job_.candidate_contacts.push_back(
        in.range_base ? splice_range(in.range_contacts, p, in.range_base->num_frames, in.first, in.last, in.offset)
                      : std::move(p));
    job_.candidates.push_back(std::make_shared<const Clip>(
        in.range_base ? splice_range(*in.range_base, c, in.first, in.last, in.offset) : std::move(c)));
  }
  DocumentData next = doc_.data();
  const size_t pick = chosen < job_.candidates.size() ? chosen : 0;
  next.generated = job_.candidates[pick];
  next.generated_contacts = job_.candidate_contacts[pick];
  std::string why, lock_error;
  const bool locked = relock(&next, &lock_error);
  job_.shown = in.asked, job_.shown_changes = in.changes;
  if (in.kind != GenerationJob::Kind::kGenerate) {
    // A preview belongs to the edit's undo step; the playhead stays.
    if (!doc_.amend(std::move(next), &why)) return set_status(why, true);
    if (in.kind == GenerationJob::Kind::kRelease)
      set_status(locked ? "Generated" : "Generated; feet not locked: " + lock_error, !locked);
    return;
  }
  const bool edited_since = doc_.change_count() != in.changes;
  if (!doc_.apply(in.range_base ? "Regenerate range" : "Generate", std::move(next), 0, &why))
    return set_status(why, true);
  char msg[160], timing[96];
  if (in.range_base) {
    std::snprintf(msg, sizeof msg, "Regenerated frames %d-%d (%zu candidate%s)", in.first, in.last,
                  job_.candidates.size(), job_.candidates.size() == 1 ? "" : "s");
  } else {
    std::snprintf(msg, sizeof msg, "Generated %zu clip%s", job_.candidates.size(),
                  job_.candidates.size() == 1 ? "" : "s");
  }
  std::snprintf(timing, sizeof timing, " in %.2f s (longest UI frame meanwhile %.0f ms)", now_s() - in.pressed_at,
                job_.longest_frame_ms);
  const std::string stale = edited_since ? "; it is from before your last edits (Ctrl+G again to include them)" : "";
  if (headless_) std::printf("%s%s\n", msg, timing);
  set_status((headless_ ? msg : std::string(msg) + timing) + stale +
                 (locked ? "" : "; feet not locked: " + lock_error),
             !locked);
  playhead_ = in.range_base ? static_cast<float>(std::max(0, in.first - 10))
                            : 0.0f;  // play the new part from just before it
  playing_ = prefs_.play_after_generate;
}

void App::keep_candidate() {
  const auto chosen = std::find(job_.candidates.begin(), job_.candidates.end(), doc_.data().generated);
  if (chosen == job_.candidates.end()) return;
  const size_t i = static_cast<size_t>(chosen - job_.candidates.begin());
  job_.candidates = {job_.candidates[i]};
  job_.candidate_contacts = {job_.candidate_contacts[i]};
  autosave_.saved_changes = ~uint64_t{0};  // not an edit, but the next autosave writes it: recovery drops the others too
  set_status("Kept candidate " + std::to_string(i + 1));
}

void App::drop_job() {
  if (!job_.generation) return;
  job_.generation->cancel();
  job_.dropped_through = job_.submitted;  // poll_generate drops what they end with
}

void App::mark_inputs_seen() {
  if (job_.kind != GenerationJob::Kind::kGenerate) drop_job();
  job_.asked = job_.shown = doc_.data();
  job_.release_pending = false;
}

void App::poll_live() {
  const DocumentData& d = doc_.data();
  const GenerationJob::Kind newest = job_.kind;
  if (job_.generation && job_.generation->running() && newest == GenerationJob::Kind::kGenerate) {
    // Edits while Generate runs stay, but the clip on its way does not see
    // them: say so once, beside what the edit said.
    if (doc_.change_count() != job_.changes && !job_.warned_stale) {
      job_.warned_stale = true;
      set_status(status_.text + (status_.text.empty() ? "" : "; ") +
                 "the generation running now uses the document as it was when it started");
    }
    return;
  }
  if (!job_.live || !job_.generation || (d.path.empty() && d.keys.empty())) return;
  const bool newer = !same_inputs(job_.asked, d), dragging = doc_.gesture_open();
  if (newer) {
    // A preview is short: the newest input waits for it (generation.h
    // submit). The full setting's is long: a newer edit cancels it.
    if (job_.generation->running() && newest == GenerationJob::Kind::kRelease) job_.generation->cancel();
    start_live(dragging ? GenerationJob::Kind::kLive : GenerationJob::Kind::kRelease);
  } else if (job_.release_pending && !dragging) {
    start_live(GenerationJob::Kind::kRelease);
  }
}

void App::start_live(GenerationJob::Kind kind) {
  const DocumentData& d = doc_.data();
  GenerateRequest request = request_from_document(d);
  JobInputs in;
  in.kind = kind;
  if (kind == GenerationJob::Kind::kLive) {
    make_live(&request);
    // Only the frames the drag changed, when the shown clip's inputs are
    // known and the range is shorter than the clip: the cost follows the
    // edit, not the clip's length.
    GenerateRequest range;
    std::string error;
    int first = 0, last = 0;
    const bool changed = d.generated && changed_frames(job_.shown, d, &first, &last);
    if (changed) clamp_live_range(&first, &last);
    if (changed && last - first + 1 + 2 * kRangeContext < d.settings.frames &&
        range_request(d, first, last, &range, &in.offset, &error)) {
      make_live(&range);
      request = std::move(range);
      in.range_base = d.generated, in.range_contacts = d.generated_contacts;
      in.first = first, in.last = last;
    }
  }
  submit_job(request, std::move(in));
}

bool App::drag_path_point(int frame, float x, float z, bool end) {
  if (!gesture_ || !doc_.gesture_open()) gesture_ = merge_key(MergeKind::kPathDrag, ImGui::GetFrameCount());
  DocumentData next = doc_.data();
  if (!move_path_point(&next, frame, x, z)) return false;
  edit("Move path point", std::move(next), gesture_);
  if (end) doc_.seal();
  return true;
}

void App::draw_generate_controls() {
  if (generating()) {
    const int step = job_.generation->step(), steps = std::max(1, job_.generation->steps());
    char label[64];
    const double eta = job_.generation->eta_s();
    if (eta >= 0.0) {
      std::snprintf(label, sizeof label, "step %d/%d, %.1f s left", step, steps, eta);
    } else {
      std::snprintf(label, sizeof label,
                    step > 0 ? "step %d/%d" : job_.generation->loaded() ? "starting..." : "loading the model...", step,
                    steps);
    }
    ImGui::ProgressBar(static_cast<float>(step) / steps, ImVec2(-1, 0), label);
    if (ImGui::Button("Cancel", ImVec2(-1, 0))) job_.generation->cancel();
  } else {
    if (ImGui::Button("Generate  (Ctrl+G)", ImVec2(-1, 0))) start_generate();
    ImGui::Checkbox("live", &job_.live);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("Edits regenerate in the background: a quick preview while dragging, the full setting after");
    // Regenerate range: shift+drag on the ruler, or these fields.
    if (doc_.data().generated) {
      const int last = doc_.data().settings.frames - 1;
      if (job_.range_first < 0) {
        const int at = static_cast<int>(std::lround(playhead_));
        job_.range_first = std::clamp(at - 10, 0, last), job_.range_last = std::clamp(at + 10, 0, last);
      }
      if (ImGui::DragIntRange2("range", &job_.range_first, &job_.range_last, 0.2f, 0, last)) job_.range_set = true;
      job_.range_first = std::clamp(job_.range_first, 0, last),
      job_.range_last = std::clamp(job_.range_last, job_.range_first, last);
      if (ImGui::Button("Regenerate range  (Ctrl+R)", ImVec2(-1, 0))) start_regenerate_range();
    }
  }
  if (job_.candidates.size() > 1) {
    ImGui::TextUnformatted("candidate");  // the others are drawn as ghosts
    for (size_t i = 0; i < job_.candidates.size(); ++i) {
      char name[24];
      std::snprintf(name, sizeof name, "%zu", i + 1);
      const bool chosen = doc_.data().generated == job_.candidates[i];
      ImGui::SameLine();
      if (ImGui::RadioButton(name, chosen) && !chosen) {
        DocumentData next = doc_.data();
        next.generated = job_.candidates[i];
        next.generated_contacts = job_.candidate_contacts[i];
        std::string error;
        if (!relock(&next, &error) || !doc_.apply("Pick candidate", std::move(next), 0, &error))
          set_status(error, true);
      }
    }
    if (ImGui::Button("Keep this candidate", ImVec2(-1, 0))) keep_candidate();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Keep the chosen candidate; the others and their ghosts go");
  }
}

}  // namespace mofa
