#include "generation.h"

#include <algorithm>
#include <chrono>
#include <thread>

namespace mofa {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

Generation::~Generation() {
  cancel();
  if (worker_.joinable()) worker_.join();
}

void Generation::submit(const GenerateRequest& request, std::shared_ptr<const JobInputs> inputs) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (running_) {
      waiting_ = Job(request, std::move(inputs));
      return;
    }
    running_ = true;  // under the lock: the worker that ended before cannot be mid-exit with a job
  }
  if (worker_.joinable()) worker_.join();
  begin(request);
  worker_ = std::thread(&Generation::work, this, Job(request, std::move(inputs)));
}

void Generation::begin(const GenerateRequest& request) {
  cancel_ = false;
  step_ = 0;
  steps_ = request.steps;
  first_step_at_ = 0.0;
}

void Generation::cancel() {
  std::lock_guard<std::mutex> lock(mutex_);
  waiting_.reset();
  cancel_ = true;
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
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (running_ || generator_) return;
    running_ = true;
  }
  if (worker_.joinable()) worker_.join();
  worker_ = std::thread([this] {
    std::string error;  // a model that cannot be loaded says so at the first job
    load(&error);
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = false;
  });
}

void Generation::work(Job job) {
  for (;;) {
    std::vector<Clip> clips;
    std::vector<std::vector<float>> contacts;
    std::string error;
    bool ok = load(&error);
    if (ok) {
      ok = generator_->generate(
          job.first,
          [this](int step, int steps) {
            step_ = step;
            steps_ = steps;
            if (step == 1) first_step_at_ = now_s();
            return !cancel_;
          },
          &clips, &error, &contacts);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    has_result_ = true;
    ok_ = ok;
    clips_ = std::move(clips);
    contacts_ = std::move(contacts);
    error_ = error;
    result_inputs_ = std::move(job.second);
    if (!waiting_) {
      running_ = false;
      return;
    }
    job = std::move(*waiting_);
    waiting_.reset();
    begin(job.first);  // not cancelled: cancel() drops the waiting job, so this one came after it
  }
}

double Generation::eta_s() const {
  const int s = step_, n = steps_;
  const double first = first_step_at_;
  if (s < 2 || first <= 0.0) return -1.0;
  const double per_step = (now_s() - first) / (s - 1);
  return per_step * (n - s);
}

bool Generation::take_result(std::vector<Clip>* clips, std::vector<std::vector<float>>* contacts,
                             std::string* error, std::shared_ptr<const JobInputs>* inputs) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!has_result_) {
    error->clear();
    return false;
  }
  has_result_ = false;
  *error = error_;
  if (inputs) *inputs = std::move(result_inputs_);
  result_inputs_.reset();
  if (!ok_) return false;
  *clips = std::move(clips_);
  *contacts = std::move(contacts_);
  return true;
}

}  // namespace mofa
