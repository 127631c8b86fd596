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
  if (!generating()) generation_ = std::make_unique<Generation>(path);
}

void App::start_generate() {
  if (generating()) return set_status("Already generating: wait for it, or Cancel");
  if (!generation_->start(request_from_document(doc_.data()))) return;
  range_base_.reset();
  longest_frame_ms_ = 0.0f;
  generate_pressed_at_ = now_s();
  generate_changes_ = doc_.change_count(), warned_stale_ = false;
  set_status("Generating...");
}

void App::start_regenerate_range() {
  GenerateRequest request;
  std::string error;
  if (generating()) return set_status("Already generating: wait for it, or Cancel");
  int offset = 0;
  if (!range_request(doc_.data(), range_first_, range_last_, &request, &offset, &error))
    return set_status(error, true);
  if (!generation_->start(request)) return;
  range_base_ = doc_.data().generated;
  range_contacts_ = doc_.data().generated_contacts;
  job_first_ = range_first_, job_last_ = range_last_, job_offset_ = offset;
  longest_frame_ms_ = 0.0f;
  generate_pressed_at_ = now_s();
  generate_changes_ = doc_.change_count(), warned_stale_ = false;
  set_status("Regenerating frames " + std::to_string(job_first_) + "-" + std::to_string(job_last_) + "...");
}

void App::poll_generate(float dt) {
  if (!generation_) return;
  // Edits while the model runs stay, but the clip on its way does not see
  // them: say so once, beside what the edit said.
  const bool edited_since = doc_.change_count() != generate_changes_;
  if (generation_->running()) {
    longest_frame_ms_ = std::max(longest_frame_ms_, dt * 1000.0f);
    if (edited_since && !warned_stale_) {
      warned_stale_ = true;
      set_status(status_ + (status_.empty() ? "" : "; ") +
                 "the generation running now uses the document as it was when it started");
    }
    return;
  }
  std::vector<Clip> clips;
  std::vector<std::vector<float>> contacts;
  std::string error;
  if (!generation_->take_result(&clips, &contacts, &error)) {
    if (!error.empty())
      set_status(error == "cancelled" ? "Generation cancelled" : "Generate failed: " + error,
                 error != "cancelled");
    return;
  }
  // The candidate the user chose stays chosen (by its number) where the new set has it.
  const size_t chosen =
      std::find(candidates_.begin(), candidates_.end(), doc_.data().generated) - candidates_.begin();
  candidates_.clear();
  candidate_contacts_.clear();
  for (size_t i = 0; i < clips.size(); ++i) {
    Clip& c = clips[i];
    std::vector<float>& p = contacts[i];
    candidate_contacts_.push_back(
        range_base_ ? splice_range(range_contacts_, p, range_base_->num_frames, job_first_, job_last_, job_offset_)
                    : std::move(p));
    candidates_.push_back(std::make_shared<const Clip>(
        range_base_ ? splice_range(*range_base_, c, job_first_, job_last_, job_offset_) : std::move(c)));
  }
  DocumentData next = doc_.data();
  const size_t pick = chosen < candidates_.size() ? chosen : 0;
  next.generated = candidates_[pick];
  next.generated_contacts = candidate_contacts_[pick];
  std::string why, lock_error;
  const bool locked = relock(&next, &lock_error);
  if (!doc_.apply(range_base_ ? "Regenerate range" : "Generate", std::move(next), 0, &why))
    return set_status(why, true);
  char msg[160], timing[96];
  if (range_base_) {
    std::snprintf(msg, sizeof msg, "Regenerated frames %d-%d (%zu candidate%s)", job_first_, job_last_,
                  candidates_.size(), candidates_.size() == 1 ? "" : "s");
  } else {
    std::snprintf(msg, sizeof msg, "Generated %zu clip%s", candidates_.size(),
                  candidates_.size() == 1 ? "" : "s");
  }
  std::snprintf(timing, sizeof timing, " in %.2f s (longest UI frame meanwhile %.0f ms)",
                now_s() - generate_pressed_at_, longest_frame_ms_);
  const std::string stale = edited_since ? "; it is from before your last edits (Ctrl+G again to include them)" : "";
  if (headless_) std::printf("%s%s\n", msg, timing);
  set_status((headless_ ? msg : std::string(msg) + timing) + stale +
                 (locked ? "" : "; feet not locked: " + lock_error),
             !locked);
  playhead_ = range_base_ ? static_cast<float>(std::max(0, job_first_ - 10))
                          : 0.0f;  // play the new part from just before it
  playing_ = prefs_.play_after_generate;
  range_base_.reset();
}

void App::draw_generate_controls() {
  if (generating()) {
    const int step = generation_->step(), steps = std::max(1, generation_->steps());
    char label[64];
    const double eta = generation_->eta_s();
    if (eta >= 0.0) {
      std::snprintf(label, sizeof label, "step %d/%d, %.1f s left", step, steps, eta);
    } else {
      std::snprintf(label, sizeof label, step == 0 ? "loading the model..." : "step %d/%d", step, steps);
    }
    ImGui::ProgressBar(static_cast<float>(step) / steps, ImVec2(-1, 0), label);
    if (ImGui::Button("Cancel", ImVec2(-1, 0))) generation_->cancel();
  } else {
    if (ImGui::Button("Generate  (Ctrl+G)", ImVec2(-1, 0))) start_generate();
    // Regenerate range: shift+drag on the ruler, or these fields.
    if (doc_.data().generated) {
      const int last = doc_.data().settings.frames - 1;
      if (range_first_ < 0) {
        const int at = static_cast<int>(std::lround(playhead_));
        range_first_ = std::clamp(at - 10, 0, last), range_last_ = std::clamp(at + 10, 0, last);
      }
      if (ImGui::DragIntRange2("range", &range_first_, &range_last_, 0.2f, 0, last)) range_set_ = true;
      range_first_ = std::clamp(range_first_, 0, last),
      range_last_ = std::clamp(range_last_, range_first_, last);
      if (ImGui::Button("Regenerate range  (Ctrl+R)", ImVec2(-1, 0))) start_regenerate_range();
    }
  }
  if (candidates_.size() > 1) {
    ImGui::TextUnformatted("candidate");  // the others are drawn as ghosts
    for (size_t i = 0; i < candidates_.size(); ++i) {
      char name[24];
      std::snprintf(name, sizeof name, "%zu", i + 1);
      const bool chosen = doc_.data().generated == candidates_[i];
      ImGui::SameLine();
      if (ImGui::RadioButton(name, chosen) && !chosen) {
        DocumentData next = doc_.data();
        next.generated = candidates_[i];
        next.generated_contacts = candidate_contacts_[i];
        std::string error;
        if (!relock(&next, &error) || !doc_.apply("Pick candidate", std::move(next), 0, &error))
          set_status(error, true);
      }
    }
  }
}

}  // namespace mofa
