#include "train/collective.h"

// Debian's LibTorch is built with Gloo, but its headers only declare
// ProcessGroupGloo under this macro (PyTorch's own build defines it).
#define USE_C10D_GLOO 1
#include <chrono>
#include <cstdlib>
#include <torch/csrc/distributed/c10d/FileStore.hpp>
#include <torch/csrc/distributed/c10d/PrefixStore.hpp>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

namespace mofa {

struct Collective::Group {
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
};

namespace {

std::string where(int rank, int world) {
  return "rank " + std::to_string(rank) + " of " + std::to_string(world);
}

// The address Gloo's sockets bind to: loopback for one machine; for several,
// GLOO_SOCKET_IFNAME's interface if set (as PyTorch reads it), else the
// address this machine's hostname resolves to.
std::shared_ptr<gloo::transport::Device> gloo_device(const WorldOptions& o) {
  const bool local = !o.store_file.empty() || o.master_host == "127.0.0.1" || o.master_host == "localhost";
  if (local) return c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1");
  if (const char* iface = std::getenv("GLOO_SOCKET_IFNAME"); iface != nullptr && *iface != '\0')
    return c10d::ProcessGroupGloo::createDeviceForInterface(iface);
  return c10d::ProcessGroupGloo::createDefaultDevice();
}

// c10 errors carry a C++ backtrace after the first line; keep the message.
std::string first_line(const std::exception& e) {
  const std::string what = e.what();
  return what.substr(0, what.find('\n'));
}

[[noreturn]] void lost(int rank, int world, const std::exception& e) {
  throw CollectiveError(where(rank, world) + ": lost the other workers (" + first_line(e) + ")");
}

}  // namespace

bool parse_master(const std::string& text, std::string* host, int* port) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) return false;
  const std::string p = text.substr(colon + 1);
  if (p.size() > 5 || p.find_first_not_of("0123456789") != std::string::npos) return false;
  const int n = std::atoi(p.c_str());
  if (n < 1 || n > 65535) return false;
  *host = text.substr(0, colon);
  *port = n;
  return true;
}

Collective::Collective() = default;
Collective::~Collective() = default;

std::unique_ptr<Collective> Collective::join(const WorldOptions& o, std::string* error) {
  auto c = std::make_unique<Collective>();
  c->rank_ = o.rank;
  c->world_ = o.world;
  if (o.world == 1) return c;
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(o.timeout_s * 1000.0));
  const std::string place = o.store_file.empty()
                                ? "--master " + o.master_host + ":" + std::to_string(o.master_port)
                                : "store " + o.store_file;
  auto group = std::make_unique<Group>();
  try {
    if (!o.store_file.empty()) {
      group->store = c10::make_intrusive<c10d::FileStore>(o.store_file, o.world);
    } else {
      c10d::TCPStoreOptions so;
      so.port = static_cast<uint16_t>(o.master_port);
      so.isServer = o.rank == 0;
      so.numWorkers = o.world;
      so.waitWorkers = false;  // ProcessGroupGloo's rendezvous waits, with the timeout below
      so.timeout = timeout;
      group->store = c10::make_intrusive<c10d::TCPStore>(o.master_host, so);
    }
    group->store->setTimeout(timeout);
    auto options = c10d::ProcessGroupGloo::Options::create(timeout);
    options->devices.push_back(gloo_device(o));
    // A prefix per run keeps a reused store's old keys out of the way.
    auto store = c10::make_intrusive<c10d::PrefixStore>("mofa-train", group->store);
    group->group = c10::make_intrusive<c10d::ProcessGroupGloo>(store, o.rank, o.world, options);
  } catch (const std::exception& e) {
    *error =
        where(o.rank, o.world) + ": could not meet the other workers through " + place + ": " + first_line(e);
    return nullptr;
  }
  c->group_ = std::move(group);
  return c;
}

void Collective::sum(const std::vector<torch::Tensor>& tensors) {
  if (world_ == 1 || tensors.empty()) return;
  size_t first = 0;
  while (first < tensors.size()) {
    // One bucket: tensors [first, last) of one dtype, at least one, at most
    // kBucketFloats elements unless a single tensor is larger.
    size_t last = first;
    int64_t floats = 0;
    while (last < tensors.size() &&
           (last == first || (floats + tensors[last].numel() <= kBucketFloats &&
                              tensors[last].scalar_type() == tensors[first].scalar_type())))
      floats += tensors[last++].numel();
    std::vector<torch::Tensor> flat_parts;
    for (size_t i = first; i < last; ++i)
      flat_parts.push_back(tensors[i].detach().reshape({-1}).to(torch::kCPU));
    std::vector<at::Tensor> bucket{torch::cat(flat_parts)};  // (floats)
    try {
      group_->group->allreduce(bucket)->wait();
    } catch (const std::exception& e) {
      lost(rank_, world_, e);
    }
    int64_t offset = 0;
    for (size_t i = first; i < last; ++i) {
      const int64_t n = tensors[i].numel();
      tensors[i].detach().copy_(bucket[0].narrow(0, offset, n).view(tensors[i].sizes()));
      offset += n;
    }
    first = last;
  }
}

void Collective::barrier() {
  if (world_ == 1) return;
  try {
    group_->group->barrier()->wait();
  } catch (const std::exception& e) {
    lost(rank_, world_, e);
  }
}

}  // namespace mofa
