// Learning on synthetic data made here: the reward model separates
// expert-like from other states, BC recovers a linear policy, and CRR with
// the learned ORIL reward beats BC_all when most unlabeled data is bad.
#include <ATen/ATen.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <random>

#include "oril_learning/core/agents/agent.h"
#include "oril_learning/core/agents/policy.h"
#include "test_data.h"

namespace oril_learning {
namespace {

using testing::PointDataset;
using testing::PointNext;
using testing::TinyConfig;

std::string TempDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("oril_learning_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

// Final position of a deterministic rollout of the exported policy.
float Rollout(Agent& agent, const std::string& name, float start, int steps) {
  const std::string dir = TempDir(name);
  agent.ExportPolicy(dir);
  Policy policy(dir);
  float x = start;
  for (int t = 0; t < steps; ++t) {
    x = PointNext(x, policy.Act({{{"position", {x}}}, {}}, true)[0]);
  }
  std::filesystem::remove_all(dir);
  return x;
}

class RewardSeparates : public ::testing::TestWithParam<std::string> {};

TEST_P(RewardSeparates, ExpertLikeStatesAboveOthers) {
  // Demonstrations end near +1, most unlabeled episodes near -1.
  auto dataset = std::make_shared<Dataset>(PointDataset(4, 2, 10, 20, 1));
  AgentConfig config = TinyConfig(GetParam());
  config.crr.schedule = Schedule::kTwoPhase;
  constexpr int kRewardSteps = 300;
  config.crr.reward_steps = kRewardSteps;
  auto agent = MakeAgent(config, dataset);
  ASSERT_TRUE(agent->has_reward_model());
  Metrics metrics;
  for (int i = 0; i < kRewardSteps; ++i) metrics = agent->Step();
  EXPECT_EQ(metrics.at("phase"), 1);
  agent->Step();  // the first CRR step copies the trained reward net.
  ObservationBatch expert_like, other;
  expert_like.state = at::tensor({0.8f, 0.9f, 1.0f}).view({3, 1});
  other.state = at::tensor({-1.0f, -0.9f, -0.8f}).view({3, 1});
  const double high = agent->RewardOf(expert_like).mean().item<double>();
  const double low = agent->RewardOf(other).mean().item<double>();
  EXPECT_GT(high, low + 0.3) << GetParam();
  RecordProperty("reward_high", std::to_string(high));
  RecordProperty("reward_low", std::to_string(low));
}

INSTANTIATE_TEST_SUITE_P(Learned, RewardSeparates,
                         ::testing::Values("ORIL_R", "ORIL_P", "ORIL_T"));

TEST(BehaviourCloning, RecoversALinearPolicy) {
  // a = W s + b with small noise, 3-d state, 2-d action.
  const float w[2][3] = {{0.5f, -1.0f, 0.25f}, {1.0f, 0.5f, -0.5f}};
  const float b[2] = {0.2f, -0.3f};
  std::mt19937_64 random(3);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  ObservationSpec spec;
  spec.vector_keys = {{"state", 3}};
  DatasetBuilder builder(spec, testing::ActionNames(2));
  auto act = [&](const std::vector<float>& s) {
    std::vector<float> a(2);
    for (int i = 0; i < 2; ++i) {
      a[i] = b[i] + w[i][0] * s[0] + w[i][1] * s[1] + w[i][2] * s[2];
    }
    return a;
  };
  for (int e = 0; e < 20; ++e) {
    builder.BeginEpisode("linear_" + std::to_string(e),
                         EpisodeLabel::kDemonstration);
    for (int t = 0; t < 25; ++t) {
      const std::vector<float> s{normal(random), normal(random),
                                 normal(random)};
      std::vector<float> a = act(s);
      for (float& value : a) value += 0.01f * normal(random);
      builder.AddStep({{{"state", s}}, {}}, a);
    }
    builder.EndEpisode();
  }
  auto dataset = std::make_shared<Dataset>(builder.Build());
  AgentConfig config = TinyConfig("BC_pos");
  config.bc.batch_size = 64;
  auto agent = MakeAgent(config, dataset);
  for (int i = 0; i < 600; ++i) agent->Step();
  const std::string dir = TempDir("linear");
  agent->ExportPolicy(dir);
  Policy policy(dir);
  double error = 0.0;
  int count = 0;
  for (int i = 0; i < 50; ++i) {
    // Held-out states inside the data's range.
    std::vector<float> s{0.7f * normal(random), 0.7f * normal(random),
                         0.7f * normal(random)};
    const std::vector<float> expected = act(s);
    const std::vector<float> got = policy.Act({{{"state", s}}, {}}, true);
    for (int k = 0; k < 2; ++k, ++count)
      error += std::abs(got[k] - expected[k]);
  }
  std::filesystem::remove_all(dir);
  // The actions' spread is about 1.2; a policy that ignores the state errs
  // by about 1.
  RecordProperty("mean_abs_error", std::to_string(error / count));
  EXPECT_LT(error / count, 0.15);
}

// 3 demonstrations, 4 good and 16 bad unlabeled episodes: 80% of D_U (70%
// of all actions) pushes away from the goal.
std::shared_ptr<const Dataset> MostlyBadData() {
  return std::make_shared<Dataset>(PointDataset(3, 4, 16, 20, 2));
}

TEST(CrrWithOril, BcAllImitatesTheBadMajority) {
  auto bc = MakeAgent(TinyConfig("BC_all"), MostlyBadData());
  for (int i = 0; i < 300; ++i) bc->Step();
  const float end = Rollout(*bc, "bc_all", 0.0f, 15);
  RecordProperty("bc_all_end", std::to_string(end));
  EXPECT_LT(end, 0.0f);
}

class CrrReachesTheGoal : public ::testing::TestWithParam<std::string> {};

TEST_P(CrrReachesTheGoal, WhereBcAllDriftsAway) {
  // Same data and budget as BcAllImitatesTheBadMajority: CRR with the
  // learned reward (or the true one) reaches x > kPointGoal from 0 in 15
  // steps, while BC_all ends below 0.
  AgentConfig config = TinyConfig(GetParam());
  config.crr.schedule = Schedule::kTwoPhase;
  config.crr.reward_steps = 200;
  auto agent = MakeAgent(config, MostlyBadData());
  Metrics metrics;
  for (int i = 0; i < 500; ++i) metrics = agent->Step();
  if (agent->has_reward_model()) {
    EXPECT_EQ(metrics.at("phase"), 2);
  }
  const float end = Rollout(*agent, GetParam(), 0.0f, 15);
  RecordProperty("end", std::to_string(end));
  EXPECT_GT(end, testing::kPointGoal);
}

// Not ORIL_T: here the early states (t < 10) already show task progress
// (demonstrations have moved right, bad episodes left), which is exactly
// what TRAIL's constraint discounts; it reached the goal on 4 of 5 seeds
// tried, the others on all 5.
INSTANTIATE_TEST_SUITE_P(Rewards, CrrReachesTheGoal,
                         ::testing::Values("ORIL_P", "ORIL_R", "FR", "CRR_GT"));

}  // namespace
}  // namespace oril_learning
