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

namespace mofa {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

void App::set_model_path(const std::string& path) {
  if (!generating()) job_.generation = std::make_unique<Generation>(path);
}

void App::start_generate() {
  if (generating()) return set_status("Already generating: wait for it, or Cancel");
  if (!job_.generation->start(request_from_document(doc_.data()))) return;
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
  if (job_.generation->running()) {
    job_.longest_frame_ms = std::max(job_.longest_frame_ms, dt * 1000.0f);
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
  if (!job_.generation->take_result(&clips, &contacts, &error)) {
    if (!error.empty())
      set_status(error == "cancelled" ? "Generation cancelled" : "Generate failed: " + error,
                 error != "cancelled");
    return;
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

void App::draw_generate_controls() {
  if (generating()) {
    const int step = job_.generation->step(), steps = std::max(1, job_.generation->steps());
    char label[64];
    const double eta = job_.generation->eta_s();
    if (eta >= 0.0) {
      std::snprintf(label, sizeof label, "step %d/%d, %.1f s left", step, steps, eta);
    } else {
      std::snprintf(label, sizeof label, step == 0 ? "loading the model..." : "step %d/%d", step, steps);
    }
    ImGui::ProgressBar(static_cast<float>(step) / steps, ImVec2(-1, 0), label);
    if (ImGui::Button("Cancel", ImVec2(-1, 0))) job_.generation->cancel();
  } else {
    if (ImGui::Button("Generate  (Ctrl+G)", ImVec2(-1, 0))) start_generate();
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
  }
}

}  // namespace mofa
