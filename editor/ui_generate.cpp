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

void App::set_model_path(const std::string& path) {
  if (generating()) return;
  job_.generation = std::make_unique<Generation>(path);
  if (job_.live) job_.generation->preload();  // the first preview does not wait for the model
}

void App::set_live(bool on) {
  job_.live = on;
  if (on && job_.generation) job_.generation->preload();
}

void App::start_generate() {
  if (generating()) return set_status("Already generating: wait for it, or Cancel");
  if (!job_.generation->start(request_from_document(doc_.data()))) return;
  job_.kind = GenerationJob::Kind::kGenerate, job_.asked = doc_.data(), job_.release_pending = false;
  job_.range_base.reset();
  job_.longest_frame_ms = 0.0f;
  job_.pressed_at = now_s();
  job_.changes = doc_.change_count(), job_.warned_stale = false;
  set_status("Generating...");
}

void App::start_regenerate_range() {
  GenerateRequest request;
  std::string error;
  if (generating()) return set_status("Already generating: wait for it, or Cancel");
  int offset = 0;
  if (!range_request(doc_.data(), job_.range_first, job_.range_last, &request, &offset, &error))
    return set_status(error, true);
  if (!job_.generation->start(request)) return;
  job_.kind = GenerationJob::Kind::kGenerate, job_.asked = doc_.data(), job_.release_pending = false;
  job_.range_base = doc_.data().generated;
  job_.range_contacts = doc_.data().generated_contacts;
  job_.first = job_.range_first, job_.last = job_.range_last, job_.offset = offset;
  job_.longest_frame_ms = 0.0f;
  job_.pressed_at = now_s();
  job_.changes = doc_.change_count(), job_.warned_stale = false;
  set_status("Regenerating frames " + std::to_string(job_.first) + "-" + std::to_string(job_.last) + "...");
}

void App::poll_generate(float dt) {
  if (!job_.generation) return;
  // Edits while the model runs stay, but the clip on its way does not see
  // them: say so once, beside what the edit said.
  const bool edited_since = doc_.change_count() != job_.changes;
  const bool live = job_.kind != GenerationJob::Kind::kGenerate;
  if (job_.generation->running()) {
    job_.longest_frame_ms = std::max(job_.longest_frame_ms, dt * 1000.0f);
    if (live) return poll_live();  // latest wins: cancels it when the document moved on
    if (edited_since && !job_.warned_stale) {
      job_.warned_stale = true;
      set_status(status_.text + (status_.text.empty() ? "" : "; ") +
                 "the generation running now uses the document as it was when it started");
    }
    return;
  }
  std::vector<Clip> clips;
  std::vector<std::vector<float>> contacts;
  std::string error;
  if (job_.orphaned) {  // dropped (drop_job) while it ran
    job_.orphaned = false;
    job_.generation->take_result(&clips, &contacts, &error);
    job_.range_base.reset();
    return;
  }
  if (!job_.generation->take_result(&clips, &contacts, &error)) {
    if (live && error == "cancelled") error.clear();  // superseded by a newer edit
    if (!error.empty())
      set_status(error == "cancelled" ? "Generation cancelled" : "Generate failed: " + error,
                 error != "cancelled");
    job_.range_base.reset();
    return poll_live();
  }
  // The candidate the user chose stays chosen (by its number) where the new set has it.
  const size_t chosen =
      std::find(job_.candidates.begin(), job_.candidates.end(), doc_.data().generated) - job_.candidates.begin();
  job_.candidates.clear();
  job_.candidate_contacts.clear();
  for (size_t i = 0; i < clips.size(); ++i) {
    Clip& c = clips[i];
    std::vector<float>& p = contacts[i];
    job_.candidate_contacts.push_back(
        job_.range_base ? splice_range(job_.range_contacts, p, job_.range_base->num_frames, job_.first, job_.last, job_.offset)
                    : std::move(p));
    job_.candidates.push_back(std::make_shared<const Clip>(
        job_.range_base ? splice_range(*job_.range_base, c, job_.first, job_.last, job_.offset) : std::move(c)));
  }
  DocumentData next = doc_.data();
  const size_t pick = chosen < job_.candidates.size() ? chosen : 0;
  next.generated = job_.candidates[pick];
  next.generated_contacts = job_.candidate_contacts[pick];
  std::string why, lock_error;
  const bool locked = relock(&next, &lock_error);
  job_.shown = job_.asked, job_.shown_changes = job_.changes;
  if (live) {
      // A preview belongs to the edit's undo step; the playhead stays.
    job_.range_base.reset();
    if (!doc_.amend(std::move(next), &why)) return set_status(why, true);
    if (job_.kind == GenerationJob::Kind::kRelease)
      set_status(locked ? "Generated" : "Generated; feet not locked: " + lock_error, !locked);
    return poll_live();
  }
  if (!doc_.apply(job_.range_base ? "Regenerate range" : "Generate", std::move(next), 0, &why))
    return set_status(why, true);
  char msg[160], timing[96];
  if (job_.range_base) {
    std::snprintf(msg, sizeof msg, "Regenerated frames %d-%d (%zu candidate%s)", job_.first, job_.last,
                  job_.candidates.size(), job_.candidates.size() == 1 ? "" : "s");
  } else {
    std::snprintf(msg, sizeof msg, "Generated %zu clip%s", job_.candidates.size(),
                  job_.candidates.size() == 1 ? "" : "s");
  }
  std::snprintf(timing, sizeof timing, " in %.2f s (longest UI frame meanwhile %.0f ms)",
                now_s() - job_.pressed_at, job_.longest_frame_ms);
  const std::string stale = edited_since ? "; it is from before your last edits (Ctrl+G again to include them)" : "";
  if (headless_) std::printf("%s%s\n", msg, timing);
  set_status((headless_ ? msg : std::string(msg) + timing) + stale +
                 (locked ? "" : "; feet not locked: " + lock_error),
             !locked);
  playhead_ = job_.range_base ? static_cast<float>(std::max(0, job_.first - 10))
                          : 0.0f;  // play the new part from just before it
  playing_ = prefs_.play_after_generate;
  job_.range_base.reset();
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
  if (job_.generation->running()) {
    job_.generation->cancel(), job_.orphaned = true;  // poll_generate drops what it ends with
  } else {
    std::vector<Clip> clips;  // a result that finished and waits: gone now
    std::vector<std::vector<float>> contacts;
    std::string error;
    job_.generation->take_result(&clips, &contacts, &error);
  }
  job_.range_base.reset();
}

void App::mark_inputs_seen() {
  if (job_.kind != GenerationJob::Kind::kGenerate) drop_job();
  job_.asked = job_.shown = doc_.data();
  job_.release_pending = false;
}

void App::poll_live() {
  const DocumentData& d = doc_.data();
  if (!job_.live || !job_.generation || (d.path.empty() && d.keys.empty())) return;
  const bool newer = !same_inputs(job_.asked, d), dragging = doc_.gesture_open();
  if (job_.generation->running()) {
    // A live job is short: it finishes and the newest input goes next. The
    // full setting's is long: a newer edit cancels it.
    if (newer && job_.kind == GenerationJob::Kind::kRelease) job_.generation->cancel();
    return;
  }
  if (newer) {
    start_live(dragging ? GenerationJob::Kind::kLive : GenerationJob::Kind::kRelease);
  } else if (job_.release_pending && !dragging) {
    start_live(GenerationJob::Kind::kRelease);
  }
}

void App::start_live(GenerationJob::Kind kind) {
  const DocumentData& d = doc_.data();
  GenerateRequest request = request_from_document(d);
  job_.range_base.reset();
  int first = 0, last = 0, offset = 0;
  if (kind == GenerationJob::Kind::kLive) {
    make_live(&request);
    // Only the frames the drag changed, when the shown clip's inputs are
    // known and the range is shorter than the clip: the cost follows the
    // edit, not the clip's length.
    GenerateRequest range;
    std::string error;
    const bool changed = d.generated && changed_frames(job_.shown, d, &first, &last);
    if (changed) clamp_live_range(&first, &last);
    if (changed && last - first + 1 + 2 * kRangeContext < d.settings.frames &&
        range_request(d, first, last, &range, &offset, &error)) {
      make_live(&range);
      request = std::move(range);
      job_.range_base = d.generated, job_.range_contacts = d.generated_contacts;
      job_.first = first, job_.last = last, job_.offset = offset;
    }
  }
  if (!job_.generation->start(request)) return;
  job_.kind = kind, job_.asked = d, job_.release_pending = kind == GenerationJob::Kind::kLive;
  job_.changes = doc_.change_count(), job_.warned_stale = false;
  job_.pressed_at = now_s();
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
