// The workers of one data-parallel training run and the one collective they
// need: a sum of tensors across workers, through LibTorch's c10d with the
// Gloo backend (NCCL has the same API on GPUs). Workers meet through a
// FileStore (one machine: the launcher of `mofa train --nproc N` makes one
// in the run folder) or a TCPStore that rank 0 serves at --master HOST:PORT
// (several machines). A world of one joins nothing and every call returns
// at once, so the single-process trainer runs the same code.
//
// Failures throw CollectiveError with a message that says which rank saw
// what: a worker that dies closes its sockets, and the others' next
// collective fails within moments instead of hanging.
#pragma once

#include <torch/torch.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace mofa {

struct WorldOptions {
  int rank = 0, world = 1;
  std::string store_file;   // a FileStore path (one machine) ...
  std::string master_host;  // ... or rank 0's TCPStore at master_host:master_port
  int master_port = 0;
  double timeout_s = 120.0;  // rendezvous and each collective
};

class CollectiveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "host:port" -> host, port in [1, 65535]; false for anything else.
bool parse_master(const std::string& text, std::string* host, int* port);

class Collective {
 public:
  Collective();  // a world of one
  ~Collective();
  Collective(const Collective&) = delete;
  Collective& operator=(const Collective&) = delete;

  // Meets the other workers; false with *error (naming the store or the
  // master address) when the rendezvous fails or times out.
  static std::unique_ptr<Collective> join(const WorldOptions& options, std::string* error);

  int rank() const { return rank_; }
  int world() const { return world_; }

  // Sums the tensors in place across workers: same shapes, dtypes and
  // order on every worker. Flattened into buckets of one dtype and at most
  // kBucketFloats elements, so many small gradients cost a few messages. Tensors on
  // another device travel through the CPU (Gloo's transport).
  void sum(const std::vector<torch::Tensor>& tensors);
  // Every worker has reached this point.
  void barrier();

  static constexpr int64_t kBucketFloats = 4 << 20;  // 16 MB of float32

 private:
  struct Group;
  std::unique_ptr<Group> group_;
  int rank_ = 0, world_ = 1;
};

}  // namespace mofa
