// Motion generation: the C++ API the editor uses. No LibTorch in this
// header (the network hides behind a pimpl), so the editor and the CLI
// include it freely.
//
//   std::string error;
//   auto gen = MotionGenerator::load(shipped_model_path(), &error);   // io/resources.h
//   GenerateRequest request;            // model/generate_request.h
//   request.keyframes = ...; request.path = ...;
//   std::vector<Clip> clips;
//   gen->generate(request, [&](int step, int steps) { return !cancel_requested; }, &clips, &error);
//
// Threads: a MotionGenerator is immutable after loading. generate() is
// const, keeps all its state on its own stack, runs without autograd
// (inference mode is thread-local) and draws noise from a generator of its
// own seeded by the request (never the global RNG), so it may run on a
// worker thread while other threads render, read skeleton(), or run other
// generate() calls on the same generator. LibTorch's intra-op thread count
// is process-wide; this class never changes it.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "clip/clip.h"
#include "model/generate_request.h"
#include "model/model_config.h"

namespace mofa {

struct TrainedModel;  // model/trained_model.h

// Called after each sampler step with step in [1, steps], on the thread that
// runs generate(); return false to cancel (checked between steps).
using GenerateProgress = std::function<bool(int step, int steps)>;

class MotionGenerator {
 public:
  // Loads a .mofa file (model/trained_model.h for everything it checks).
  // nullptr with *error naming the file when it is missing, truncated,
  // corrupt, of another version or does not match its own config.
  static std::unique_ptr<MotionGenerator> load(const std::string& path, std::string* error);
  // Takes over an already loaded (or randomly initialised) model; nullptr
  // with *error when its parts disagree (statistics or skeleton size).
  static std::unique_ptr<MotionGenerator> create(TrainedModel&& model, std::string* error);
  ~MotionGenerator();
  MotionGenerator(const MotionGenerator&) = delete;
  MotionGenerator& operator=(const MotionGenerator&) = delete;

  const Skeleton& skeleton() const;  // what generated clips use
  const ModelConfig& config() const;
  int max_frames() const;     // the longest request, kMaxRequestFrames
  int window_frames() const;  // the model's window; longer requests are sampled as overlapping windows

  // Threads generate() runs a step's rows on (windows x candidates, in two
  // forwards), side by side; 1 (the default) runs both on the calling
  // thread. The clips do not depend on it (bitwise). With one LibTorch intra-op thread
  // this is the fastest use of more cores here (at batch 1, two intra-op
  // threads took 0.196 s per clip against 0.100 for one). Set it before
  // sharing the generator between threads.
  void set_workers(int workers);
  int workers() const;

  // validate_generate_request against this model.
  bool validate(const GenerateRequest& request, std::string* error) const;

  // Samples request.candidates clips of request.frames frames at 20 fps into
  // *out (replaced), in the request's world frame. Same request and seed ->
  // bitwise the same clips (on one machine with one LibTorch thread count).
  // False with *error for an invalid request, "cancelled" when progress
  // returned false (*out then untouched), or a model output that does not
  // decode to a clip. With `contacts` and a model that has a contact head
  // (config().contact_joints > 0), (*contacts)[b] is candidate b's
  // foot-contact probabilities from the model's last x0 prediction, frames x
  // F in find_foot_joints' order (clip/contacts.h); empty vectors without.
  bool generate(const GenerateRequest& request, const GenerateProgress& progress, std::vector<Clip>* out,
                std::string* error, std::vector<std::vector<float>>* contacts = nullptr) const;

 private:
  struct Impl;
  explicit MotionGenerator(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mofa
