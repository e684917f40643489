// Device and thread settings of the learner, parsed from parameters and
// applied once per process. ROS-free; every tool that runs LibTorch calls
// ConfigureRuntime before building networks.
#ifndef ORIL_LEARNING_CORE_RUNTIME_TORCH_RUNTIME_H_
#define ORIL_LEARNING_CORE_RUNTIME_TORCH_RUNTIME_H_

#include <c10/core/Device.h>

#include <string>

namespace oril_learning {

struct RuntimeOptions {
  // "cpu", "cuda" or "cuda:N". Default cpu.
  std::string device = "cpu";
  // ATen intra-op threads [count, >= 1]. Default 1: on 2 cores a training
  // step of the 1024-wide MLP is faster on 1 thread than on 2, since ATen's
  // and OpenBLAS's thread pools oversubscribe the cores. (An agent config's
  // 0 means "by input" and is resolved by the agent before it gets here.)
  int intra_op_threads = 1;
  // OpenBLAS threads [count, >= 1, or 0 = leave as is]. Default 1.
  int blas_threads = 1;
  // Keep freed tensor blocks of >= 1 MB for reuse (block_cache.h) instead of
  // handing them back to the kernel. Process-wide. Default on.
  bool block_cache = true;
};

// Parses a device name; throws std::invalid_argument naming the parameter
// when it is malformed or names CUDA on a machine without it.
c10::Device ParseDevice(const std::string& name,
                        const std::string& parameter = "device");

// Applies thread counts and the allocator settings (the block cache and
// glibc's thresholds) and returns the parsed device. Throws
// std::invalid_argument on counts < 1, naming the option.
c10::Device ConfigureRuntime(const RuntimeOptions& options);

// Cores this process may run on: its affinity mask (taskset, a container's
// cpuset), or the machine's cores when the mask cannot be read. >= 1.
int UsableCores();

// True when the BLAS that LibTorch loaded is OpenBLAS (the reference BLAS is
// about 10x slower; see README "Performance").
bool BlasIsOpenBlas();

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_RUNTIME_TORCH_RUNTIME_H_
