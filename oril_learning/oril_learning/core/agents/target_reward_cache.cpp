#include "oril_learning/core/agents/target_reward_cache.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace oril_learning {

TargetRewardCache::TargetRewardCache(int64_t steps, const at::Device& device)
    : values_(at::full({steps}, std::numeric_limits<float>::quiet_NaN(),
                       at::TensorOptions(device).dtype(at::kFloat))) {}

at::Tensor TargetRewardCache::Lookup(const at::Tensor& states,
                                     const Compute& compute) {
  const at::Tensor flat = states.reshape({-1});
  const at::Tensor index = flat.to(values_.device());
  const at::Tensor missing = at::isnan(values_.index_select(0, index)).cpu();
  if (missing.any().item<bool>()) {
    const at::Tensor missing_states =
        std::get<0>(at::_unique(flat.masked_select(missing), /*sorted=*/true));
    const at::Tensor rewards = compute(missing_states).reshape({-1});
    if (rewards.size(0) != missing_states.size(0)) {
      throw std::logic_error("TargetRewardCache: compute returned " +
                             std::to_string(rewards.size(0)) + " rewards for " +
                             std::to_string(missing_states.size(0)) +
                             " states");
    }
    values_.index_copy_(0, missing_states.to(values_.device()),
                        rewards.to(values_.device(), at::kFloat));
    computed_ += missing_states.size(0);
  }
  return values_.index_select(0, index).view(states.sizes());
}

void TargetRewardCache::Clear() {
  values_.fill_(std::numeric_limits<float>::quiet_NaN());
}

}  // namespace oril_learning
