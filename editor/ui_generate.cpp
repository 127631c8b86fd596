// Generate: the request from the document runs on the worker (generation.h)
// while the UI keeps drawing; progress, cancel, the result as one edit, and
// the candidates to pick from.
#include <imgui.h>

#include <chrono>
#include <cstdio>

#include "app.h"
#include "document/document_request.h"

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
  if (generating()) return;
  const GenerateRequest request = request_from_document(doc_.data());
  if (!generation_->start(request)) return;
  longest_frame_ms_ = 0.0f;
  generate_pressed_at_ = now_s();
  set_status("Generating...");
}

void App::poll_generate(float dt) {
  if (!generation_) return;
  if (generation_->running()) {
    longest_frame_ms_ = std::max(longest_frame_ms_, dt * 1000.0f);
    return;
  }
  std::vector<Clip> clips;
  std::string error;
  if (!generation_->take_result(&clips, &error)) {
    if (!error.empty()) set_status(error == "cancelled" ? "Generation cancelled" : "Generate failed: " + error, error != "cancelled");
    return;
  }
  candidates_.clear();
  for (Clip& c : clips) candidates_.push_back(std::make_shared<const Clip>(std::move(c)));
  DocumentData next = doc_.data();
  next.generated = candidates_.front();
  std::string why;
  if (!doc_.apply("Generate", std::move(next), 0, &why)) return set_status(why, true);
  char msg[160], timing[96];
  std::snprintf(msg, sizeof msg, "Generated %zu clip%s", candidates_.size(), candidates_.size() == 1 ? "" : "s");
  std::snprintf(timing, sizeof timing, " in %.2f s (longest UI frame meanwhile %.0f ms)", now_s() - generate_pressed_at_,
                longest_frame_ms_);
  if (headless_) std::printf("%s%s\n", msg, timing);
  set_status(headless_ ? msg : std::string(msg) + timing);
  playhead_ = 0.0f;
  playing_ = true;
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
  } else if (ImGui::Button("Generate  (Ctrl+G)", ImVec2(-1, 0))) {
    start_generate();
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
        std::string error;
        if (!doc_.apply("Pick candidate", std::move(next), 0, &error)) set_status(error, true);
      }
    }
  }
}

}  // namespace mofa
