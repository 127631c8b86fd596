// Runs the model on a worker thread so the UI keeps drawing: one job at a
// time, progress and cancellation between sampler steps, the model loaded
// once (on the worker, the first time) and kept. The UI thread polls.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "clip/clip.h"
#include "model/generate.h"

namespace mofa {

class Generation {
 public:
  explicit Generation(std::string model_path) : model_path_(std::move(model_path)) {}
  ~Generation();  // cancels and joins
  Generation(const Generation&) = delete;
  Generation& operator=(const Generation&) = delete;

  // False when a job is still running.
  bool start(const GenerateRequest& request);
  // Loads the model on the worker now, so the first job does not wait for
  // it (live mode's first preview); running() until it is loaded.
  void preload();
  void cancel() { cancel_ = true; }

  bool running() const { return running_; }
  bool loaded() const { return loaded_; }  // the model is in memory
  int step() const { return step_; }
  int steps() const { return steps_; }
  // Seconds left at the pace so far; < 0 before the first step.
  double eta_s() const;

  // After a job ended (running() false): its clips, or false with *error
  // ("cancelled", a model that cannot be loaded, a request it refuses).
  // Each result is handed out once; false with an empty *error when none waits.
  bool take_result(std::vector<Clip>* clips, std::vector<std::vector<float>>* contacts, std::string* error);

 private:
  void work(GenerateRequest request);
  bool load(std::string* error);  // on the worker

  std::string model_path_;
  std::unique_ptr<MotionGenerator> generator_;  // touched by the worker only while running_
  std::thread worker_;
  std::atomic<bool> running_{false}, cancel_{false}, loaded_{false};
  std::atomic<int> step_{0}, steps_{0};
  std::atomic<double> first_step_at_{0.0};
  std::mutex mutex_;  // guards the result
  bool has_result_ = false, ok_ = false;
  std::vector<Clip> clips_;
  std::vector<std::vector<float>> contacts_;  // generate()'s, per clip
  std::string error_;
};

}  // namespace mofa
