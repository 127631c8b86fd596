// Runs the model on a worker thread so the UI keeps drawing: one job at a
// time, progress and cancellation between sampler steps, each model loaded
// once (on the worker, the first time) and kept. A preview (a drag's live
// job) may run a smaller model than the rest (io/resources.h
// live_model_path). The UI thread polls.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "clip/clip.h"
#include "model/generate.h"

namespace mofa {

// What the caller asked a job for (ui_generate.h), handed back with its result.
struct JobInputs;

class Generation {
 public:
  // `preview_model_path` empty: previews run the main model too.
  explicit Generation(std::string model_path, std::string preview_model_path = "")
      : paths_{std::move(model_path), std::move(preview_model_path)} {}
  ~Generation();  // cancels and joins
  Generation(const Generation&) = delete;
  Generation& operator=(const Generation&) = delete;

  // Runs `request` now when idle; while a job runs it waits, and the worker
  // starts it the moment that job ends (not at the UI's next poll: a live
  // preview reaches the screen a frame sooner). A request that waited is
  // replaced (latest wins). `preview`: the preview model runs it.
  void submit(const GenerateRequest& request, std::shared_ptr<const JobInputs> inputs = nullptr,
              bool preview = false);
  // Loads both models on the worker now, so the first job does not wait
  // for them (live mode's first preview); a job submitted meanwhile waits
  // and starts when they are loaded.
  void preload();
  // Cancels the running job and drops the one that waits.
  void cancel();

  bool running() const { return running_; }  // a job runs or waits
  bool loaded() const { return loaded_; }    // the main model is in memory
  int step() const { return step_; }
  int steps() const { return steps_; }
  // Seconds left at the pace so far; < 0 before the first step.
  double eta_s() const;

  // The newest job that ended (a newer one may run): its clips, or false
  // with *error ("cancelled", a model that cannot be loaded, a request it
  // refuses); *inputs are submit()'s. Each result is handed out once, and a
  // result not taken before a newer job ends is dropped. False with an
  // empty *error when none waits.
  bool take_result(std::vector<Clip>* clips, std::vector<std::vector<float>>* contacts, std::string* error,
                   std::shared_ptr<const JobInputs>* inputs = nullptr);

 private:
  struct Job {
    GenerateRequest request;
    std::shared_ptr<const JobInputs> inputs;
    bool preview = false;
  };
  void work(Job job);
  void begin(const GenerateRequest& request);  // progress back to 0, not cancelled
  // The generator that runs a job (loaded on the worker), or null with *error.
  MotionGenerator* load(bool preview, std::string* error);

  std::string paths_[2];                            // main, preview ("" = the main one)
  std::unique_ptr<MotionGenerator> generators_[2];  // touched by the worker only while running_
  std::thread worker_;
  std::atomic<bool> running_{false}, cancel_{false}, loaded_{false};
  std::atomic<int> step_{0}, steps_{0};
  std::atomic<double> first_step_at_{0.0};
  std::mutex mutex_;         // guards the waiting job, the result, preloading_ and running_'s changes
  bool preloading_ = false;  // the worker loads the models and has no job
  std::optional<Job> waiting_;
  bool has_result_ = false, ok_ = false;
  std::vector<Clip> clips_;
  std::vector<std::vector<float>> contacts_;  // generate()'s, per clip
  std::string error_;
  std::shared_ptr<const JobInputs> result_inputs_;
};

}  // namespace mofa
