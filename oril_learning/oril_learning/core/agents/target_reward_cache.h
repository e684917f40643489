#pragma once

#include <ATen/ATen.h>

#include <cstdint>
#include <functional>

namespace oril_learning {

// R(s) of the target reward network per dataset step, each computed on its
// first use and kept until the target network changes. A joint update asks
// for the rewards of n states per transition; between target updates the
// same state's reward is the same number, so on a dataset of a few times
// (updates per target period x batch x n) steps most are looked up, not
// recomputed (README, "Reward cache"). Exact up to float rounding: a state
// is computed in another batch than without the cache.
class TargetRewardCache {
 public:
  // compute(states): the rewards [k] of k dataset steps (long, CPU).
  using Compute = std::function<at::Tensor(const at::Tensor& states)>;

  TargetRewardCache() = default;
  TargetRewardCache(int64_t steps, const at::Device& device);

  // The rewards of `states` (dataset steps, long, CPU, any shape), in that
  // shape; the ones not cached yet computed in one call, each state once.
  at::Tensor Lookup(const at::Tensor& states, const Compute& compute);

  // The target network changed: every value is stale.
  void Clear();

  // Rewards computed since construction (a diagnostic for tests and
  // benchmarks: lookups that hit the cache compute none).
  int64_t computed() const { return computed_; }

  // The values, NaN where not computed: checkpointed, so that a resumed
  // run computes what the uninterrupted one computed.
  at::Tensor* values() { return &values_; }

 private:
  at::Tensor values_;  // [steps] float; NaN = not computed
  int64_t computed_ = 0;
};

}  // namespace oril_learning
