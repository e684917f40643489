// Needs USE_C10D_GLOO (set for this file only in CMakeLists.txt): the Gloo
// process group header is empty without it.
#include "oril_learning/core/training/distributed.h"

#include <ATen/ATen.h>
#include <c10/core/GradMode.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

namespace oril_learning {
namespace {

std::string ErrorText(const std::exception& error) {
  if (const auto* c10_error = dynamic_cast<const c10::Error*>(&error)) {
    return c10_error->what_without_backtrace();
  }
  return error.what();
}

int ParseEnvInt(const char* name, const char* text) {
  try {
    size_t used = 0;
    const int value = std::stoi(text, &used);
    if (used == std::string(text).size()) return value;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(std::string("environment variable ") + name +
                              "='" + text + "' is not an integer");
}

// "2.5 s", not "2.500000 s".
std::string SecondsText(double seconds) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g s", seconds);
  return text;
}

bool IsLoopback(const std::string& host) {
  return host == "localhost" || host.rfind("127.", 0) == 0 || host == "::1";
}

// The interface Gloo's pairs listen on. GLOO_SOCKET_IFNAME wins (as in
// PyTorch); a loopback master means a one-machine job, so bind loopback
// (this host's name may resolve to an address other ranks cannot reach);
// otherwise the address this host's name resolves to.
std::shared_ptr<::gloo::transport::Device> MakeDevice(
    const std::string& master_addr) {
  const char* interface = std::getenv("GLOO_SOCKET_IFNAME");
  if (interface && *interface) {
    return c10d::ProcessGroupGloo::createDeviceForInterface(interface);
  }
  if (IsLoopback(master_addr)) {
    return c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1");
  }
  return c10d::ProcessGroupGloo::createDefaultDevice();
}

// Tensors grouped by dtype (one flat buffer per group), in first-seen order.
std::vector<std::vector<at::Tensor>> ByDtype(
    const std::vector<at::Tensor>& tensors) {
  std::vector<std::vector<at::Tensor>> groups;
  std::map<at::ScalarType, size_t> index;
  for (const at::Tensor& tensor : tensors) {
    const auto found = index.emplace(tensor.scalar_type(), groups.size());
    if (found.second) groups.emplace_back();
    groups[found.first->second].push_back(tensor);
  }
  return groups;
}

at::Tensor Flatten(const std::vector<at::Tensor>& tensors) {
  std::vector<at::Tensor> flat;
  flat.reserve(tensors.size());
  for (const at::Tensor& tensor : tensors) flat.push_back(tensor.reshape({-1}));
  return at::cat(flat);
}

void Unflatten(const at::Tensor& flat, const std::vector<at::Tensor>& into) {
  c10::NoGradGuard no_grad;  // parameters are leaves that require grad
  int64_t offset = 0;
  for (const at::Tensor& tensor : into) {
    const int64_t count = tensor.numel();
    tensor.copy_(flat.narrow(0, offset, count).view_as(tensor));
    offset += count;
  }
}

}  // namespace

DistributedOptions ApplyDistributedEnvironment(DistributedOptions options) {
  if (const char* v = std::getenv("RANK"))
    options.rank = ParseEnvInt("RANK", v);
  if (const char* v = std::getenv("WORLD_SIZE")) {
    options.world_size = ParseEnvInt("WORLD_SIZE", v);
  }
  if (const char* v = std::getenv("MASTER_ADDR")) options.master_addr = v;
  if (const char* v = std::getenv("MASTER_PORT")) {
    options.master_port = ParseEnvInt("MASTER_PORT", v);
  }
  return options;
}

void ValidateDistributedOptions(const DistributedOptions& options,
                                const std::string& prefix) {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument(prefix + what);
  };
  if (options.world_size < 1) {
    fail("world_size must be >= 1 (got " + std::to_string(options.world_size) +
         ")");
  }
  if (options.rank < 0 || options.rank >= options.world_size) {
    fail("rank must be in [0, world_size) = [0, " +
         std::to_string(options.world_size) + ") (got " +
         std::to_string(options.rank) + ")");
  }
  if (options.master_addr.empty()) fail("master_addr must not be empty");
  if (options.master_port < 1 || options.master_port > 65535) {
    fail("master_port must be in [1, 65535] (got " +
         std::to_string(options.master_port) + ")");
  }
  if (!(options.timeout > 0.0)) fail("timeout must be > 0 [s]");
  if (options.backend != "auto" && options.backend != "gloo" &&
      options.backend != "nccl") {
    fail("backend must be auto, gloo or nccl (got '" + options.backend + "')");
  }
}

std::string ResolveBackend(const std::string& backend,
                           const std::string& device_type) {
  // NCCL needs a CUDA build of LibTorch with c10d NCCL; this code is built
  // against Debian's CPU-only LibTorch and has no NCCL path yet.
  constexpr bool kHaveNccl = false;
  if (backend == "gloo") return "gloo";
  if (backend == "auto") {
    return device_type == "cuda" && kHaveNccl ? "nccl" : "gloo";
  }
  if (backend == "nccl") {
    throw std::invalid_argument(
        "distributed.backend 'nccl' is not available: this build of "
        "oril_learning uses a LibTorch without NCCL (Debian's is CPU-only); "
        "use backend gloo");
  }
  throw std::invalid_argument(
      "distributed.backend must be auto, gloo or nccl (got '" + backend + "')");
}

struct DataParallel::Group {
  // Declared first, destroyed last: the process group talks through it.
  c10::intrusive_ptr<c10d::TCPStore> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> process_group;
};

DataParallel::DataParallel(const DistributedOptions& options)
    : rank_(options.rank), world_size_(options.world_size) {
  ValidateDistributedOptions(options);
  timeout_ = std::chrono::milliseconds(
      static_cast<int64_t>(options.timeout * 1000.0 + 0.5));
  if (world_size_ == 1) return;
  ResolveBackend(options.backend, "cpu");
  const std::string where = "distributed: rank " + std::to_string(rank_) +
                            " of " + std::to_string(world_size_) + " at " +
                            options.master_addr + ":" +
                            std::to_string(options.master_port);
  auto group = std::make_unique<Group>();
  try {
    c10d::TCPStoreOptions store_options;
    store_options.port = static_cast<uint16_t>(options.master_port);
    store_options.isServer = rank_ == 0;
    store_options.numWorkers = static_cast<size_t>(world_size_);
    store_options.waitWorkers = true;  // rank 0 waits for the others
    store_options.timeout = timeout_;
    group->store =
        c10::make_intrusive<c10d::TCPStore>(options.master_addr, store_options);
  } catch (const std::exception& error) {
    throw std::runtime_error(
        where + ": the group did not form within the " +
        SecondsText(options.timeout) + " timeout (" +
        (rank_ == 0 ? "rank 0 serves the store: is the port free, and did "
                      "every rank start?"
                    : "cannot reach rank 0's store: is rank 0 running, and "
                      "MASTER_ADDR/MASTER_PORT the same on every rank?") +
        "): " + ErrorText(error));
  }
  try {
    auto pg_options = c10d::ProcessGroupGloo::Options::create(timeout_);
    pg_options->devices.push_back(MakeDevice(options.master_addr));
    pg_options->threads = 1;  // one collective at a time
    group->process_group = c10::make_intrusive<c10d::ProcessGroupGloo>(
        group->store, rank_, world_size_, pg_options);
  } catch (const std::exception& error) {
    throw std::runtime_error(
        where + ": the Gloo process group did not form within the " +
        SecondsText(options.timeout) + " timeout (did all " +
        std::to_string(world_size_) +
        " ranks start, with the same WORLD_SIZE?): " + ErrorText(error));
  }
  group_ = std::move(group);
}

DataParallel::~DataParallel() = default;

namespace {

// Runs one collective to completion, turning c10d/Gloo failures (timeout,
// peer closed the connection) into an error that says who and what.
void Complete(int rank, int world_size, std::chrono::milliseconds timeout,
              const std::string& what,
              const std::function<c10::intrusive_ptr<c10d::Work>()>& start) {
  try {
    start()->wait();
  } catch (const std::exception& error) {
    throw std::runtime_error(
        "distributed: rank " + std::to_string(rank) + " of " +
        std::to_string(world_size) + ": " + what +
        " failed: another rank died, was stopped or did not answer within "
        "the " +
        SecondsText(timeout.count() / 1000.0) + " timeout (" +
        ErrorText(error) + ")");
  }
}

}  // namespace

void DataParallel::AverageGradients(const std::vector<at::Tensor>& parameters) {
  if (!group_) return;
  std::vector<at::Tensor> gradients;
  for (const at::Tensor& p : parameters) {
    if (p.grad().defined()) gradients.push_back(p.grad());
  }
  for (const std::vector<at::Tensor>& same_dtype : ByDtype(gradients)) {
    std::vector<at::Tensor> buffer{Flatten(same_dtype)};
    const auto start = std::chrono::steady_clock::now();
    Complete(rank_, world_size_, timeout_, "all-reduce of gradients",
             [&] { return group_->process_group->allreduce(buffer); });
    traffic_.seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    traffic_.calls += 1;
    traffic_.bytes += buffer[0].numel() * buffer[0].element_size();
    buffer[0].div_(world_size_);
    Unflatten(buffer[0], same_dtype);
  }
}

void DataParallel::Broadcast(const std::vector<at::Tensor>& tensors) {
  if (!group_) return;
  for (const std::vector<at::Tensor>& same_dtype : ByDtype(tensors)) {
    std::vector<at::Tensor> buffer{Flatten(same_dtype).contiguous()};
    Complete(rank_, world_size_, timeout_, "broadcast from rank 0",
             [&] { return group_->process_group->broadcast(buffer); });
    Unflatten(buffer[0], same_dtype);
  }
}

std::vector<at::Tensor> DataParallel::AllGather(const at::Tensor& tensor) {
  if (!group_) return {tensor};
  std::vector<at::Tensor> input{tensor.contiguous()};
  std::vector<std::vector<at::Tensor>> output(1);
  for (int r = 0; r < world_size_; ++r) {
    output[0].push_back(at::empty_like(input[0]));
  }
  Complete(rank_, world_size_, timeout_, "all-gather",
           [&] { return group_->process_group->allgather(output, input); });
  return output[0];
}

std::vector<double> DataParallel::Mean(const std::vector<double>& values) {
  if (!group_ || values.empty()) return values;
  std::vector<at::Tensor> buffer{at::tensor(values, at::kDouble)};
  Complete(rank_, world_size_, timeout_, "all-reduce of metrics",
           [&] { return group_->process_group->allreduce(buffer); });
  buffer[0].div_(world_size_);
  const double* data = buffer[0].data_ptr<double>();
  return std::vector<double>(data, data + values.size());
}

int64_t DataParallel::Max(int64_t value) {
  if (!group_) return value;
  std::vector<at::Tensor> buffer{at::tensor({value}, at::kLong)};
  c10d::AllreduceOptions options;
  options.reduceOp = c10d::ReduceOp::MAX;
  Complete(rank_, world_size_, timeout_, "all-reduce (max)",
           [&] { return group_->process_group->allreduce(buffer, options); });
  return buffer[0].item<int64_t>();
}

void DataParallel::Barrier(std::chrono::milliseconds timeout) {
  if (!group_) return;
  c10d::BarrierOptions options;
  if (timeout.count() > 0) options.timeout = timeout;
  Complete(rank_, world_size_, timeout.count() > 0 ? timeout : timeout_,
           "barrier", [&] { return group_->process_group->barrier(options); });
}

}  // namespace oril_learning
