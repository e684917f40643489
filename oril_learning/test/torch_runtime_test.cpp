#include "oril_learning/core/runtime/torch_runtime.h"

#include <ATen/Parallel.h>
#include <gtest/gtest.h>
#include <torch/cuda.h>

#include <string>

namespace oril_learning {
namespace {

bool Mentions(const std::exception& error, const std::string& what) {
  return std::string(error.what()).find(what) != std::string::npos;
}

TEST(ParseDevice, AcceptsCpu) { EXPECT_TRUE(ParseDevice("cpu").is_cpu()); }

TEST(ParseDevice, RejectsUnknownNameNamingTheParameter) {
  try {
    ParseDevice("gpu", "learner/device");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "learner/device")) << error.what();
    EXPECT_TRUE(Mentions(error, "gpu")) << error.what();
  }
}

TEST(ParseDevice, RejectsMalformedCudaIndex) {
  EXPECT_THROW(ParseDevice("cuda:x"), std::invalid_argument);
}

TEST(ParseDevice, CudaOnlyWhereAvailable) {
  if (torch::cuda::is_available()) {
    EXPECT_TRUE(ParseDevice("cuda").is_cuda());
  } else {
    EXPECT_THROW(ParseDevice("cuda"), std::invalid_argument);
  }
}

TEST(ConfigureRuntime, SetsIntraOpThreads) {
  RuntimeOptions options;
  options.intra_op_threads = 2;
  ConfigureRuntime(options);
  EXPECT_EQ(at::get_num_threads(), 2);
  options.intra_op_threads = 1;
  ConfigureRuntime(options);
  EXPECT_EQ(at::get_num_threads(), 1);
}

TEST(ConfigureRuntime, RejectsZeroThreads) {
  RuntimeOptions options;
  options.intra_op_threads = 0;
  try {
    ConfigureRuntime(options);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "intra_op_threads")) << error.what();
  }
}

TEST(BlasIsOpenBlas, OpenBlasBackendIsInstalled) {
  // install_deps.sh installs libopenblas0-pthread, which makes OpenBLAS the
  // libblas.so.3 that LibTorch loads; without it training is ~10x slower.
  EXPECT_TRUE(BlasIsOpenBlas());
}

}  // namespace
}  // namespace oril_learning
