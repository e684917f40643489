#include "oril_learning/core/config/config.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

namespace oril_learning {
namespace {

bool Mentions(const std::exception& error, const std::string& what) {
  return std::string(error.what()).find(what) != std::string::npos;
}

void ExpectRejected(const std::string& yaml, const std::string& mention) {
  try {
    AgentConfigFromYaml(yaml, "learner.yaml");
    FAIL() << "expected std::invalid_argument for: " << yaml;
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "learner.yaml")) << error.what();
    EXPECT_TRUE(Mentions(error, mention)) << error.what();
  }
}

TEST(AgentConfig, EmptyDocumentGivesTheDocumentedDefaults) {
  const AgentConfig config = AgentConfigFromYaml("", "empty");
  EXPECT_EQ(config.agent, "ORIL_P");
  EXPECT_EQ(config.runtime.device, "cpu");
  EXPECT_EQ(config.network, NetworkPreset("cpu"));
  EXPECT_DOUBLE_EQ(config.crr.learning_rate, 3e-4);
  EXPECT_DOUBLE_EQ(config.bc.learning_rate, 3e-4);
  EXPECT_DOUBLE_EQ(config.reward.learning_rate, 3e-4);
  EXPECT_DOUBLE_EQ(config.network.min_scale, 1.0);
  EXPECT_DOUBLE_EQ(config.crr.gradient_clip, 40.0);
  EXPECT_DOUBLE_EQ(config.crr.discount, 0.99);
  EXPECT_EQ(config.crr.target_update_period, 100);
  EXPECT_EQ(config.crr.n_step, 5);
  EXPECT_EQ(config.crr.action_samples, 4);
  EXPECT_EQ(config.crr.weights, WeightMode::kBinary);
  EXPECT_DOUBLE_EQ(config.crr.weight_clip, 20.0);
  EXPECT_DOUBLE_EQ(config.reward.eta, 0.5);
  EXPECT_EQ(config.reward.early_steps, 10);
  EXPECT_EQ(config.network.mixture_components, 5);
  EXPECT_EQ(config.batch.expert, config.batch.unlabeled_1);
}

TEST(AgentConfig, ShippedDefaultsFileMatchesTheStructs) {
  // config/agent_defaults.yaml documents every key; it must not drift.
  const AgentConfig shipped = LoadAgentConfig(
      std::string(ORIL_LEARNING_SOURCE_DIR) + "/config/agent_defaults.yaml");
  EXPECT_EQ(AgentConfigToYaml(shipped), AgentConfigToYaml(AgentConfig()));
}

TEST(AgentConfig, ReadsEveryPart) {
  const AgentConfig config = AgentConfigFromYaml(R"(
agent: ORIL
seed: 42
intra_op_threads: 2
update_threads: 1
network: {preset: paper, torso_blocks: 3, image_head: spatial_softmax}
batch: {expert: 8}
reward: {non_negative: true, augmentation: {image_shift: 2}}
crr: {weights: exp, baseline: max, schedule: two_phase, reward_steps: 7}
bc: {batch_size: 10}
input_augmentation: {enabled: true, image_shift: 3}
)");
  EXPECT_EQ(config.agent, "ORIL_P");
  EXPECT_EQ(config.seed, 42u);
  EXPECT_EQ(config.runtime.intra_op_threads, 2);
  EXPECT_EQ(config.update_threads, 1);
  EXPECT_EQ(config.network.torso_width, 1024);
  EXPECT_EQ(config.network.torso_blocks, 3);
  EXPECT_EQ(config.network.image_head, ImageHead::kSpatialSoftmax);
  EXPECT_EQ(config.batch.expert, 8);
  EXPECT_TRUE(config.reward.non_negative);
  EXPECT_EQ(config.reward.augmentation.image_shift, 2);
  EXPECT_EQ(config.crr.weights, WeightMode::kExp);
  EXPECT_EQ(config.crr.baseline, AdvantageBaseline::kMax);
  EXPECT_EQ(config.crr.schedule, Schedule::kTwoPhase);
  EXPECT_EQ(config.crr.reward_steps, 7);
  EXPECT_EQ(config.bc.batch_size, 10);
  EXPECT_TRUE(config.input_augmentation.enabled);
  EXPECT_EQ(config.input_augmentation.image_shift, 3);
}

TEST(AgentConfig, ResolvedYamlReadsBackTheSame) {
  AgentConfig config = AgentConfigFromYaml(
      "agent: ORIL_T\nnetwork: {preset: paper}\ncrr: {weights: exp}\n");
  const AgentConfig again =
      AgentConfigFromYaml(AgentConfigToYaml(config), "resolved");
  EXPECT_EQ(AgentConfigToYaml(again), AgentConfigToYaml(config));
  EXPECT_EQ(again.network, config.network);
  EXPECT_EQ(again.crr.weights, WeightMode::kExp);
}

TEST(AgentConfig, RejectsBadInputNamingFileAndKey) {
  ExpectRejected("crr: {learning_rat: 0.1}", "crr.learning_rat");
  ExpectRejected("agent: DQN", "DQN");
  ExpectRejected("crr: {discount: fast}", "crr.discount");
  ExpectRejected("crr: {weights: linear}", "crr.weights");
  ExpectRejected("crr: {discount: 1.5}", "crr.discount");
  ExpectRejected("reward: {eta: 0}", "reward.eta");
  ExpectRejected("network: {preset: huge}", "huge");
  ExpectRejected("network: 3", "network");
  ExpectRejected("batch: {expert: 0}", "batch.expert");
  ExpectRejected("update_threads: 3", "update_threads");
  ExpectRejected("crr: {n_step: 0}", "crr.n_step");
  ExpectRejected("network: {image_head: pooled}", "network.image_head");
  ExpectRejected("input_augmentation: {image_shift: -1}",
                 "input_augmentation.image_shift");
  ExpectRejected("unlabeled_split_seed: -2", "unlabeled_split_seed");
  ExpectRejected("init_seed: -2", "init_seed");
  ExpectRejected("crr: [1, 2", "not valid YAML");
  EXPECT_THROW(LoadAgentConfig("/nonexistent/learner.yaml"),
               std::invalid_argument);
}

// `train --list-agents`: scripts read which agents learn a reward from it.
TEST(AgentKinds, TheYamlListsEveryAgentOnce) {
  const YAML::Node listed = YAML::Load(AgentKindsYaml());
  ASSERT_TRUE(listed.IsMap());
  EXPECT_EQ(listed.size(), AgentKinds().size());
  for (const AgentKind& kind : AgentKinds()) {
    ASSERT_TRUE(listed[kind.name]) << kind.name;
    EXPECT_EQ(listed[kind.name]["learns_reward"].as<bool>(),
              kind.learns_reward());
  }
  EXPECT_TRUE(listed["ORIL_T"]["learns_reward"].as<bool>());
  EXPECT_FALSE(listed["CRR_GT"]["learns_reward"].as<bool>());
  EXPECT_EQ(listed["BC_pos"]["learner"].as<std::string>(), "bc");
  EXPECT_TRUE(listed["BC_pos"]["demonstrations_only"].as<bool>());
}

}  // namespace
}  // namespace oril_learning
