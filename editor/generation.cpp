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

void Generation::submit(const GenerateRequest& request, std::shared_ptr<const JobInputs> inputs,
                        bool preview) {
  Job job{request, std::move(inputs), preview};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (running_ || preloading_) {  // the worker starts it when it is free
      waiting_ = std::move(job);
      running_ = true;
      return;
    }
    running_ = true;  // under the lock: the worker that ended before cannot be mid-exit with a job
  }
  if (worker_.joinable()) worker_.join();
  begin(request);
  worker_ = std::thread(&Generation::work, this, std::move(job));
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

MotionGenerator* Generation::load(bool preview, std::string* error) {
  const int i = preview && !paths_[1].empty() ? 1 : 0;
  std::unique_ptr<MotionGenerator>& g = generators_[i];
  if (g) return g.get();
  g = MotionGenerator::load(paths_[i], error);
  // Every core: windows and candidates side by side (the UI thread mostly waits on vsync).
  if (g) g->set_workers(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  if (i == 0) loaded_ = g != nullptr;
  return g.get();
}

void Generation::preload() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (running_ || preloading_ || generators_[0]) return;
    preloading_ = true;
  }
  if (worker_.joinable()) worker_.join();
  worker_ = std::thread([this] {
    std::string error;  // a model that cannot be loaded says so at the first job
    load(true, &error);
    load(false, &error);
    std::unique_lock<std::mutex> lock(mutex_);
    preloading_ = false;
    if (!waiting_) {
      running_ = false;
      return;
    }
    Job job = std::move(*waiting_);  // submitted while the models loaded
    waiting_.reset();
    begin(job.request);
    lock.unlock();
    work(std::move(job));
  });
}

void Generation::work(Job job) {
  for (;;) {
    std::vector<Clip> clips;
    std::vector<std::vector<float>> contacts;
    std::string error;
    MotionGenerator* generator = load(job.preview, &error);
    bool ok = generator != nullptr;
    if (ok) {
      ok = generator->generate(
          job.request,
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
    result_inputs_ = std::move(job.inputs);
    if (!waiting_) {
      running_ = false;
      return;
    }
    job = std::move(*waiting_);
    waiting_.reset();
    begin(job.request);  // not cancelled: cancel() drops the waiting job, so this one came after it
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
