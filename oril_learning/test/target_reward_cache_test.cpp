// TargetRewardCache: each state's reward computed once until cleared.
#include "oril_learning/core/agents/target_reward_cache.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace oril_learning {
namespace {

// A stand-in reward: 0.1 x the state's index, and the states it was asked.
struct CountingReward {
  std::vector<int64_t> asked;
  at::Tensor operator()(const at::Tensor& states) {
    for (int64_t i = 0; i < states.size(0); ++i) {
      asked.push_back(states[i].item<int64_t>());
    }
    return states.to(at::kFloat) * 0.1;
  }
};

TEST(TargetRewardCache, ComputesEachStateOnceUntilCleared) {
  TargetRewardCache cache(10, at::kCPU);
  CountingReward reward;
  const auto compute = [&](const at::Tensor& s) { return reward(s); };
  // A window shape [2, 3] with a repeated state: computed once, in order.
  const at::Tensor first =
      at::tensor({4, 5, 6, 6, 7, 7}, at::kLong).view({2, 3});
  const at::Tensor values = cache.Lookup(first, compute);
  EXPECT_EQ(values.sizes(), first.sizes());
  EXPECT_TRUE(at::allclose(values, first.to(at::kFloat) * 0.1));
  EXPECT_EQ(reward.asked, (std::vector<int64_t>{4, 5, 6, 7}));
  // Cached states are looked up; only the new one is computed.
  cache.Lookup(at::tensor({7, 4, 2}, at::kLong), compute);
  EXPECT_EQ(reward.asked, (std::vector<int64_t>{4, 5, 6, 7, 2}));
  EXPECT_EQ(cache.computed(), 5);
  // A cleared cache (the target network changed) computes anew.
  cache.Clear();
  cache.Lookup(at::tensor({4}, at::kLong), compute);
  EXPECT_EQ(reward.asked.back(), 4);
  EXPECT_EQ(cache.computed(), 6);
}

TEST(TargetRewardCache, AComputeOfTheWrongSizeIsAnError) {
  TargetRewardCache cache(4, at::kCPU);
  EXPECT_THROW(cache.Lookup(at::tensor({1, 2}, at::kLong),
                            [](const at::Tensor&) { return at::zeros({1}); }),
               std::logic_error);
}

}  // namespace
}  // namespace oril_learning
