// The synthetic dataset both learner benchmarks time updates on: random
// observations (40-d state, or 18-d proprio + a 64x64 image), every 5th
// episode a demonstration, 9-d actions (the Jaco's 6 arm joints + 3
// fingers), random sparse rewards. Fixed seed: every run sees the same data.
#ifndef ORIL_LEARNING_BENCHMARK_SYNTHETIC_DATASET_H_
#define ORIL_LEARNING_BENCHMARK_SYNTHETIC_DATASET_H_

#include <memory>

#include "oril_learning/core/data/dataset.h"

namespace oril_learning {

std::shared_ptr<const Dataset> BenchmarkDataset(bool pixels, int episodes,
                                                int length);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_BENCHMARK_SYNTHETIC_DATASET_H_
