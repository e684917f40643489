// Data-parallel training over LibTorch's c10d (oril_learning/doc/
// data_parallel.md): one process per rank, rendezvous through a c10d::TCPStore
// served by rank 0, a Gloo process group for the collectives. Each rank
// computes gradients on its share of the global batch; AverageGradients makes
// every rank apply the same (averaged) update, so parameters stay bit-identical
// across ranks. world_size 1 creates no store and no group: every call is a
// no-op. ROS-free; c10d stays out of this header.
#ifndef ORIL_LEARNING_CORE_TRAINING_DISTRIBUTED_H_
#define ORIL_LEARNING_CORE_TRAINING_DISTRIBUTED_H_

#include <ATen/core/Tensor.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

namespace oril_learning {

struct DistributedOptions {
  int rank = 0;        // this process, in [0, world_size)
  int world_size = 1;  // processes in the job; 1 = not distributed
  std::string master_addr = "127.0.0.1";  // host of rank 0's TCPStore
  int master_port = 29500;                // [TCP port] of that store
  // "auto" (gloo on CPU, nccl on CUDA when LibTorch has it), "gloo" or
  // "nccl".
  std::string backend = "auto";
  // [s] for joining the group and for every collective: a rank that died
  // or hangs makes the others fail with an error after this long.
  double timeout = 300.0;
};

// `options` with the fields whose variable is set overridden: RANK,
// WORLD_SIZE, MASTER_ADDR, MASTER_PORT (the names torchrun uses). Throws
// std::invalid_argument naming the variable on a malformed value.
DistributedOptions ApplyDistributedEnvironment(DistributedOptions options);

// Throws std::invalid_argument naming the option (`prefix` + name).
void ValidateDistributedOptions(const DistributedOptions& options,
                                const std::string& prefix = "distributed.");

// "gloo" or "nccl" for `options.backend` on `device_type` ("cpu", "cuda").
// Throws std::invalid_argument when the backend is unknown or not built
// into this LibTorch (Debian's is CPU-only: no NCCL).
std::string ResolveBackend(const std::string& backend,
                           const std::string& device_type);

class DataParallel {
 public:
  // Joins the group: rank 0 serves the store, every rank connects and
  // builds the Gloo group. Throws std::runtime_error naming this rank, the
  // address and the timeout when the others do not join in time.
  explicit DataParallel(const DistributedOptions& options);
  ~DataParallel();
  DataParallel(const DataParallel&) = delete;
  DataParallel& operator=(const DataParallel&) = delete;

  int rank() const { return rank_; }
  int world_size() const { return world_size_; }
  bool is_primary() const { return rank_ == 0; }
  std::chrono::milliseconds timeout() const { return timeout_; }

  // Replaces the gradient of every parameter with its mean over ranks, in
  // one all-reduce of one flat buffer per call. Parameters without a
  // gradient are skipped (the same ones on every rank: same graph).
  void AverageGradients(const std::vector<at::Tensor>& parameters);
  // Copies rank 0's values of `tensors` into every rank's, in place, as one
  // flat buffer per dtype.
  void Broadcast(const std::vector<at::Tensor>& tensors);
  // Every rank's `tensor` (same size and dtype on all), by rank.
  std::vector<at::Tensor> AllGather(const at::Tensor& tensor);
  // Element-wise mean over ranks of a few scalars (metrics).
  std::vector<double> Mean(const std::vector<double>& values);
  // The largest value over ranks (e.g. stop flags, steps).
  int64_t Max(int64_t value);
  // Waits for every rank; `timeout` zero = the group's timeout.
  void Barrier(std::chrono::milliseconds timeout = {});

  // What AverageGradients has moved so far (benchmarks): all-reduces,
  // bytes of gradients, and wall time in them (waiting for slower ranks
  // included) [s].
  struct Traffic {
    int64_t calls = 0;
    int64_t bytes = 0;
    double seconds = 0.0;
  };
  const Traffic& gradient_traffic() const { return traffic_; }

 private:
  struct Group;
  int rank_ = 0;
  int world_size_ = 1;
  std::chrono::milliseconds timeout_{0};
  Traffic traffic_;
  std::unique_ptr<Group> group_;  // null when world_size is 1
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_TRAINING_DISTRIBUTED_H_
