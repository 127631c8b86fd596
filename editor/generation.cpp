#include "generation.h"

#include <algorithm>
#include <thread>

#include <chrono>

namespace mofa {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

Generation::~Generation() {
  cancel_ = true;
  if (worker_.joinable()) worker_.join();
}

bool Generation::start(const GenerateRequest& request) {
  if (running_) return false;
  if (worker_.joinable()) worker_.join();
  cancel_ = false;
  step_ = 0;
  steps_ = request.steps;
  first_step_at_ = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    has_result_ = false;
  }
  running_ = true;
  worker_ = std::thread(&Generation::work, this, request);
  return true;
}

bool Generation::load(std::string* error) {
  if (generator_) return true;
  generator_ = MotionGenerator::load(model_path_, error);
  // Every core: windows and candidates side by side (the UI thread mostly waits on vsync).
  if (generator_) generator_->set_workers(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  loaded_ = generator_ != nullptr;
  return loaded_;
}

void Generation::preload() {
  if (running_ || generator_) return;
  if (worker_.joinable()) worker_.join();
  running_ = true;
  worker_ = std::thread([this] {
    std::string error;  // a model that cannot be loaded says so at the first job
    load(&error);
    running_ = false;
  });
}

void Generation::work(GenerateRequest request) {
  std::vector<Clip> clips;
  std::vector<std::vector<float>> contacts;
  std::string error;
  bool ok = load(&error);
  if (ok) {
    ok = generator_->generate(
        request,
        [this](int step, int steps) {
          step_ = step;
          steps_ = steps;
          if (step == 1) first_step_at_ = now_s();
          return !cancel_;
        },
        &clips, &error, &contacts);
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    has_result_ = true;
    ok_ = ok;
    clips_ = std::move(clips);
    contacts_ = std::move(contacts);
    error_ = error;
  }
  running_ = false;
}

double Generation::eta_s() const {
  const int s = step_, n = steps_;
  const double first = first_step_at_;
  if (s < 2 || first <= 0.0) return -1.0;
  const double per_step = (now_s() - first) / (s - 1);
  return per_step * (n - s);
}

bool Generation::take_result(std::vector<Clip>* clips, std::vector<std::vector<float>>* contacts,
                             std::string* error) {
  if (running_) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!has_result_) {
    error->clear();
    return false;
  }
  has_result_ = false;
  *error = error_;
  if (!ok_) return false;
  *clips = std::move(clips_);
  *contacts = std::move(contacts_);
  return true;
}

}  // namespace mofa
