#include "oril_learning/core/runtime/torch_runtime.h"

#include <ATen/Parallel.h>
#include <dlfcn.h>
#include <malloc.h>
#include <sched.h>
#include <torch/cuda.h>

#include <algorithm>
#include <stdexcept>
#include <thread>

#include "oril_learning/core/runtime/block_cache.h"

namespace oril_learning {
namespace {

// OpenBLAS's thread setter, looked up at run time: LibTorch links the
// generic libblas.so.3, which is OpenBLAS only when that alternative is set.
using BlasSetThreads = void (*)(int);

BlasSetThreads FindOpenBlasSetThreads() {
  return reinterpret_cast<BlasSetThreads>(
      dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
}

// LibTorch's CPU allocator keeps no cache: every tensor of an update is a
// malloc and a free. With glibc's defaults a freed block above the mmap
// threshold, or a heap top above the trim threshold, goes back to the
// kernel, and the next update page-faults it in again. Both thresholds adapt
// to the process's history, so whether they do is luck: `train` of ORIL_P on
// the demo's dataset spent 18% of its time in page faults and ran at half
// the benchmark's rate (README "Performance"). Fixed thresholds keep the
// small blocks in the process; tensors of >= 1 MB come from the block cache
// (block_cache.h), since a second thread's arena cannot keep them.
constexpr int kMmapThreshold = 64 << 20;   // [bytes] larger blocks: mmap
constexpr int kTrimThreshold = 512 << 20;  // [bytes] free heap top kept

void RetainFreedMemory() {
  mallopt(M_MMAP_THRESHOLD, kMmapThreshold);
  mallopt(M_TRIM_THRESHOLD, kTrimThreshold);
}

}  // namespace

c10::Device ParseDevice(const std::string& name, const std::string& parameter) {
  if (name != "cpu" && name.rfind("cuda", 0) != 0) {
    throw std::invalid_argument("parameter '" + parameter +
                                "': unknown device '" + name +
                                "' (expected cpu, cuda or cuda:N)");
  }
  c10::Device device(c10::kCPU);
  try {
    device = c10::Device(name);
  } catch (const std::exception&) {
    throw std::invalid_argument("parameter '" + parameter +
                                "': malformed device '" + name +
                                "' (expected cpu, cuda or cuda:N)");
  }
  if (device.is_cuda()) {
    if (!torch::cuda::is_available()) {
      throw std::invalid_argument("parameter '" + parameter + "': device '" +
                                  name +
                                  "' requested but this LibTorch sees no CUDA "
                                  "device; use cpu");
    }
    if (device.has_index() &&
        device.index() >= static_cast<int>(torch::cuda::device_count())) {
      throw std::invalid_argument("parameter '" + parameter + "': device '" +
                                  name + "' does not exist");
    }
  }
  return device;
}

c10::Device ConfigureRuntime(const RuntimeOptions& options) {
  if (options.intra_op_threads < 1) {
    throw std::invalid_argument(
        "parameter 'intra_op_threads' must be >= 1, got " +
        std::to_string(options.intra_op_threads));
  }
  if (options.blas_threads < 0) {
    throw std::invalid_argument("parameter 'blas_threads' must be >= 0, got " +
                                std::to_string(options.blas_threads));
  }
  const c10::Device device = ParseDevice(options.device);
  RetainFreedMemory();
  UseBlockCache(options.block_cache);
  at::set_num_threads(options.intra_op_threads);
  if (options.blas_threads > 0) {
    if (BlasSetThreads set_threads = FindOpenBlasSetThreads()) {
      set_threads(options.blas_threads);
    }
  }
  return device;
}

int UsableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) {
    return std::max(1, CPU_COUNT(&set));
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

bool BlasIsOpenBlas() { return FindOpenBlasSetThreads() != nullptr; }

}  // namespace oril_learning
