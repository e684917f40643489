// Agents end to end on small data: every agent steps, exact resume from a
// checkpoint, the policy artifact, and bad input.
#include "oril_learning/core/agents/agent.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>
#include <torch/serialize/input-archive.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include "oril_learning/core/agents/offline_evaluation.h"
#include "oril_learning/core/agents/policy.h"
#include "oril_learning/core/data/dataset_config.h"
#include "oril_learning/core/networks/networks.h"
#include "oril_learning/core/networks/reward_model.h"
#include "oril_learning/core/runtime/artifact_manifest.h"
#include "oril_learning/core/runtime/torch_runtime.h"
#include "test_data.h"

namespace oril_learning {
namespace {

using testing::PointDataset;
using testing::TinyConfig;

bool Mentions(const std::exception& error, const std::string& what) {
  return std::string(error.what()).find(what) != std::string::npos;
}

std::string TempDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("oril_agent_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

std::shared_ptr<const Dataset> PointData() {
  return std::make_shared<Dataset>(PointDataset(3, 2, 5, 15, 4));
}

// A small dataset with proprio and a 16x16 image.
std::shared_ptr<const Dataset> PixelData() {
  return std::make_shared<Dataset>(testing::CameraDataset(16, 6, 12));
}

class EveryAgent : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryAgent, StepsOnStateAndPixelsWithFiniteLosses) {
  for (const auto& dataset : {PointData(), PixelData()}) {
    AgentConfig config = TinyConfig(GetParam());
    auto agent = MakeAgent(config, dataset);
    EXPECT_EQ(agent->name(), GetParam());
    Metrics metrics;
    for (int i = 0; i < 3; ++i) metrics = agent->Step();
    EXPECT_EQ(agent->step(), 3);
    EXPECT_EQ(metrics.at("step"), 3);
    for (const auto& [key, value] : metrics) {
      EXPECT_TRUE(std::isfinite(value)) << key;
    }
    EXPECT_GT(agent->FlopsPerStep(), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(All, EveryAgent,
                         ::testing::Values("FR", "ORIL_R", "ORIL_P", "ORIL_T",
                                           "CRR_GT", "BC_pos", "BC_all"));

TEST(CrrOptions, ExpWeightsMaxBaselineUnboundedPuAndTwoPhase) {
  AgentConfig config = TinyConfig("ORIL_P");
  config.reward.non_negative = false;  // the default is true
  config.crr.weights = WeightMode::kExp;
  config.crr.baseline = AdvantageBaseline::kMax;
  config.crr.schedule = Schedule::kTwoPhase;
  config.crr.reward_steps = 2;
  auto agent = MakeAgent(config, PointData());
  const Metrics first = agent->Step();
  EXPECT_EQ(first.at("phase"), 1);
  EXPECT_EQ(first.count("critic_loss"), 0u);  // reward model only
  agent->Step();
  const Metrics third = agent->Step();
  EXPECT_EQ(third.at("phase"), 2);
  EXPECT_EQ(third.count("reward_loss"), 0u);  // CRR on annotated rewards
  // exp weights are positive and clipped; a max baseline makes A <= 0.
  EXPECT_GT(third.at("weight_mean"), 0.0);
  EXPECT_LE(third.at("weight_mean"), config.crr.weight_clip);
  EXPECT_GT(third.at("reward_mean"), 0.0);
  EXPECT_LT(third.at("reward_mean"), 1.0);
}

// crr.reward_cache keeps each state's target reward until the reward target
// network changes: the updates of a reward pass per sampled state (one-step
// and n-step targets, state and pixels), with fewer passes. Equal up to
// float rounding, not bit for bit: a state's reward is computed in another
// batch (the last digits differ from the first update on).
TEST(CrrOptions, RewardCacheGivesTheSameUpdatesWithFewerRewardPasses) {
  for (const auto& dataset : {PointData(), PixelData()}) {
    for (const int64_t n_step : {int64_t{1}, int64_t{5}}) {
      AgentConfig uncached = TinyConfig("ORIL_P");
      uncached.crr.n_step = n_step;
      uncached.crr.target_update_period = 3;
      uncached.crr.reward_cache = false;
      AgentConfig cached = uncached;
      cached.crr.reward_cache = true;
      auto per_sample = MakeAgent(uncached, dataset);
      auto kept = MakeAgent(cached, dataset);
      for (int i = 0; i < 7; ++i) {
        const Metrics expected = per_sample->Step();
        const Metrics got = kept->Step();
        ASSERT_EQ(got.size(), expected.size());
        for (const auto& [key, value] : expected) {
          EXPECT_NEAR(got.at(key), value, 1e-4 * (1.0 + std::abs(value)))
              << key << ", n_step " << n_step << ", step " << i + 1;
        }
      }
      EXPECT_LT(kept->FlopsPerStep(), per_sample->FlopsPerStep());
    }
  }
}

// crr.n_step > 1 sums the rewards of n transitions before bootstrapping:
// every reward source steps with it, it changes the critic's target, and a
// second update thread gives the same numbers as one (for n = 1 too).
TEST(CrrOptions, NStepTargetsForEveryRewardSource) {
  for (const std::string agent : {"CRR_GT", "FR", "ORIL_P", "ORIL_T"}) {
    for (const Schedule schedule : {Schedule::kJoint, Schedule::kTwoPhase}) {
      if (schedule == Schedule::kTwoPhase && agent != "ORIL_P") continue;
      AgentConfig one_step = TinyConfig(agent);
      one_step.crr.n_step = 1;
      one_step.crr.schedule = schedule;
      one_step.crr.reward_steps = 2;
      one_step.update_threads = 1;
      AgentConfig n_step = one_step;
      n_step.crr.n_step = 5;
      AgentConfig concurrent = n_step;
      concurrent.update_threads = 2;
      AgentConfig one_step_concurrent = one_step;
      one_step_concurrent.update_threads = 2;
      auto first = MakeAgent(one_step, PointData());
      auto second = MakeAgent(n_step, PointData());
      auto third = MakeAgent(concurrent, PointData());
      auto fourth = MakeAgent(one_step_concurrent, PointData());
      Metrics a, b, c;
      for (int i = 0; i < 4; ++i) {
        a = first->Step();
        b = second->Step();
        c = third->Step();
        EXPECT_EQ(b, c) << agent << " step " << i + 1;
        EXPECT_EQ(a, fourth->Step()) << agent << " step " << i + 1;
      }
      for (const auto& [key, value] : b) {
        EXPECT_TRUE(std::isfinite(value)) << agent << " " << key;
      }
      // The critic fits another target than the one-step one.
      EXPECT_NE(a.at("critic_loss"), b.at("critic_loss")) << agent;
    }
  }
}

// The policy's and critic's input augmentation (DrQ's random shift) changes
// the updates when on; off, its other values change nothing (no draw).
TEST(InputAugmentation, ChangesTheUpdatesOnlyWhenOn) {
  for (const std::string agent : {"BC_pos", "CRR_GT", "ORIL_P"}) {
    const AgentConfig plain = TinyConfig(agent);
    AgentConfig off = plain;
    off.input_augmentation.image_shift = 7;
    off.input_augmentation.state_noise = 0.3;
    AgentConfig on = plain;
    on.input_augmentation.enabled = true;
    on.input_augmentation.image_shift = 2;
    auto reference = MakeAgent(plain, PixelData());
    auto unchanged = MakeAgent(off, PixelData());
    auto shifted = MakeAgent(on, PixelData());
    bool differs = false;
    for (int i = 0; i < 3; ++i) {
      const Metrics metrics = reference->Step();
      EXPECT_EQ(unchanged->Step(), metrics) << agent << " step " << i + 1;
      differs = differs || shifted->Step() != metrics;
    }
    EXPECT_TRUE(differs) << agent << ": the shift had no effect";
  }
}

// Demonstrations whose last state says where a bright square was in the
// image: episode e ends with proprio[1] = e (the arm at the target).
std::shared_ptr<const Dataset> SquareTargetData() {
  constexpr int kSide = 16, kLength = 8, kEpisodes = 8;
  ObservationSpec spec;
  spec.vector_keys = {{"proprio", 2}};
  spec.image_key = "camera";
  spec.image_height = kSide;
  spec.image_width = kSide;
  DatasetBuilder builder(spec, testing::ActionNames(2));
  for (int e = 0; e < kEpisodes; ++e) {
    builder.BeginEpisode(
        "square_" + std::to_string(e),
        e % 2 == 0 ? EpisodeLabel::kDemonstration : EpisodeLabel::kUnlabeled);
    for (int t = 0; t < kLength; ++t) {
      StepObservation observation;
      const float progress = static_cast<float>(t) / (kLength - 1);
      observation.vectors["proprio"] = {progress, progress * e};
      observation.image.assign(kSide * kSide * 3, 0);
      for (int y = 6; y < 9; ++y) {
        for (int x = 1 + e; x < 4 + e; ++x) {
          for (int c = 0; c < 3; ++c)
            observation.image[(y * kSide + x) * 3 + c] = 255;
        }
      }
      builder.AddStep(observation, {0.1f * e, 0.0f}, 0.0f);
    }
    builder.EndEpisode();
  }
  return std::make_shared<Dataset>(builder.Build());
}

TEST(FinalStateAuxiliary, OffByDefaultLearnsWhereTheDemonstrationEnds) {
  for (const std::string agent : {"BC_pos", "BC_all", "CRR_GT", "ORIL_P"}) {
    AgentConfig config = TinyConfig(agent);
    EXPECT_EQ(
        MakeAgent(config, SquareTargetData())->Step().count("final_state_loss"),
        0u)
        << agent << ": off by default";
    config.auxiliary.final_state = 1.0;
    auto learner = MakeAgent(config, SquareTargetData());
    const double first = learner->Step().at("final_state_loss");
    double last = first;
    for (int i = 0; i < 150; ++i) last = learner->Step().at("final_state_loss");
    EXPECT_LT(last, 0.5 * first) << agent;
  }
  // From the image: a dataset without one is refused, naming the key.
  AgentConfig state_only = TinyConfig("BC_pos");
  state_only.auxiliary.final_state = 1.0;
  try {
    MakeAgent(state_only, PointData());
    FAIL() << "a state dataset was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("auxiliary.final_state"),
              std::string::npos);
  }
}

// Each episode shows its square in one place: the episode contrast learns
// to tell the episodes apart from the image, over D_E and D_U alike.
TEST(EpisodeContrastAuxiliary, OffByDefaultLearnsToTellEpisodesApart) {
  for (const std::string agent : {"BC_pos", "ORIL_P"}) {
    AgentConfig config = TinyConfig(agent);
    EXPECT_EQ(
        MakeAgent(config, SquareTargetData())->Step().count("contrast_loss"),
        0u)
        << agent << ": off by default";
    config.auxiliary.episode_contrast = 1.0;
    config.auxiliary.contrast_pairs = 64;  // more than the 8 episodes
    auto learner = MakeAgent(config, SquareTargetData());
    const double first = learner->Step().at("contrast_loss");
    // Chance: log(8) for 8 episodes, whatever contrast_pairs asks.
    EXPECT_NEAR(first, std::log(8.0), 0.5) << agent;
    double last = first;
    for (int i = 0; i < 150; ++i) last = learner->Step().at("contrast_loss");
    EXPECT_LT(last, 0.5 * first) << agent;
  }
  AgentConfig state_only = TinyConfig("BC_pos");
  state_only.auxiliary.episode_contrast = 1.0;
  try {
    MakeAgent(state_only, PointData());
    FAIL() << "a state dataset was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("auxiliary.episode_contrast"),
              std::string::npos);
  }
}

TEST(TargetNetworks, CopiedEveryPeriodUpdates) {
  AgentConfig config = TinyConfig("ORIL_P");
  config.crr.target_update_period = 4;
  auto agent = MakeAgent(config, PointData());
  std::vector<int> updated;
  for (int i = 1; i <= 12; ++i) {
    if (agent->Step().at("target_update") == 1.0) updated.push_back(i);
  }
  EXPECT_EQ(updated, (std::vector<int>{4, 8, 12}));
  // Right after a copy the target reward network is the online one, so the
  // rewards CRR uses change only at the period.
  ObservationBatch states;
  states.state = at::linspace(-1.0, 1.0, 5).view({5, 1});
  const at::Tensor after_copy = agent->RewardOf(states);
  for (int i = 13; i <= 15; ++i) agent->Step();
  EXPECT_TRUE(at::equal(agent->RewardOf(states), after_copy));
  agent->Step();  // step 16 copies
  EXPECT_FALSE(at::equal(agent->RewardOf(states), after_copy));
}

TEST(AnnotateEpisode, RewardOfEverySuccessorState) {
  const auto dataset = PointData();
  auto agent = MakeAgent(TinyConfig("ORIL_R"), dataset);
  agent->Step();
  const EpisodeInfo& episode = dataset->episodes()[2];
  const at::Tensor rewards = AnnotateEpisode(*agent, *dataset, 2);
  ASSERT_EQ(rewards.numel(), episode.length - 1);
  const at::Tensor expected = agent->RewardOf(dataset->Observations(at::arange(
      episode.begin + 1, episode.begin + episode.length, at::kLong)));
  EXPECT_TRUE(at::allclose(rewards, expected));
  EXPECT_TRUE((rewards > 0).all().item<bool>());
  EXPECT_TRUE((rewards < 1).all().item<bool>());
  EXPECT_THROW(AnnotateEpisode(*agent, *dataset, 99), std::out_of_range);
  auto bc = MakeAgent(TinyConfig("BC_pos"), dataset);
  EXPECT_THROW(AnnotateEpisode(*bc, *dataset, 0), std::logic_error);
}

// Two-phase: once the reward model is final, the episode's annotation is
// the one CRR trains on, not a second pass of the reward network; it is
// what that pass would give.
TEST(AnnotateEpisode, TwoPhaseGivesTheRewardsCrrTrainsOn) {
  const auto dataset = PointData();
  AgentConfig config = TinyConfig("ORIL_P");
  config.crr.schedule = Schedule::kTwoPhase;
  config.crr.reward_steps = 2;
  config.crr.target_update_period = 1;  // phase 2 copies targets every step
  auto agent = MakeAgent(config, dataset);
  const EpisodeInfo& episode = dataset->episodes()[1];
  const int64_t last = episode.begin + episode.length - 1;
  agent->Step();
  EXPECT_FALSE(agent->HeldRewards(*dataset, episode.begin, last).defined());
  for (int i = 0; i < 5; ++i) agent->Step();  // phase 2 from step 3
  const at::Tensor held = agent->HeldRewards(*dataset, episode.begin, last);
  ASSERT_TRUE(held.defined());
  const at::Tensor rewards = AnnotateEpisode(*agent, *dataset, 1);
  ASSERT_EQ(rewards.numel(), episode.length - 1);
  EXPECT_TRUE(at::equal(rewards, held));
  const at::Tensor recomputed = agent->RewardOf(dataset->Observations(
      at::arange(episode.begin + 1, last + 1, at::kLong)));
  EXPECT_TRUE(at::allclose(rewards, recomputed));
  // A copy: the caller cannot change the rewards CRR trains on.
  rewards.fill_(-1.0);
  EXPECT_TRUE(
      at::equal(agent->HeldRewards(*dataset, episode.begin, last), held));
  // Only for the agent's own dataset, and only in two phases.
  const auto other = PointData();
  EXPECT_FALSE(agent->HeldRewards(*other, episode.begin, last).defined());
  EXPECT_TRUE(at::allclose(AnnotateEpisode(*agent, *other, 1), recomputed));
  auto joint = MakeAgent(TinyConfig("ORIL_P"), dataset);
  for (int i = 0; i < 4; ++i) joint->Step();
  EXPECT_FALSE(joint->HeldRewards(*dataset, episode.begin, last).defined());
}

// With reward.observation_keys the reward model sees only those keys: two
// states that differ in the others get the same reward, and so do pixel
// observations with different images when the image is left out.
TEST(RewardObservationKeys, TheRewardIgnoresEveryOtherKey) {
  const auto counting =
      std::make_shared<Dataset>(testing::CountingDataset(2, 4, 8));
  AgentConfig config = TinyConfig("ORIL_P");
  config.reward.observation_keys = {"time"};
  auto agent = MakeAgent(config, counting);
  for (int i = 0; i < 3; ++i) agent->Step();
  ObservationBatch batch;
  batch.state = at::tensor({0.0f, 5.0f, 3.0f, 5.0f, 3.0f, 1.0f}).view({3, 2});
  const at::Tensor reward = agent->RewardOf(batch);
  EXPECT_EQ(reward[0].item<float>(), reward[1].item<float>());
  EXPECT_NE(reward[0].item<float>(), reward[2].item<float>());

  const auto pixels = PixelData();
  AgentConfig pixel_config = TinyConfig("ORIL_R");
  pixel_config.reward.observation_keys = {"proprio"};
  auto pixel_agent = MakeAgent(pixel_config, pixels);
  pixel_agent->Step();
  ObservationBatch two = pixels->Observations(at::tensor({3, 3}, at::kLong));
  two.image = two.image.clone();
  two.image[1].fill_(0);
  const at::Tensor pixel_reward = pixel_agent->RewardOf(two);
  EXPECT_EQ(pixel_reward[0].item<float>(), pixel_reward[1].item<float>());

  config.reward.observation_keys = {"time", "target_pose"};
  try {
    MakeAgent(config, counting);
    FAIL() << "an unknown reward key was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "reward.observation_keys")) << error.what();
    EXPECT_TRUE(Mentions(error, "target_pose")) << error.what();
    EXPECT_TRUE(Mentions(error, " id time")) << error.what();
  }
}

// Exported policy parameters of an agent, by name.
std::map<std::string, at::Tensor> PolicyParameters(const Agent& agent,
                                                   const std::string& name) {
  const std::string dir = TempDir(name);
  agent.ExportPolicy(dir);
  std::ifstream in(dir + "/" + kPolicySpecFile);
  std::stringstream text;
  text << in.rdbuf();
  const PolicySpec spec = PolicySpecFromJson(text.str(), name);
  ObservationEncoder encoder(spec.observation, spec.network);
  PolicyNet policy(encoder->output_size(), spec.action_names.size(),
                   spec.network);
  torch::serialize::InputArchive archive, encoder_archive, policy_archive;
  archive.load_from(dir + "/" + kPolicyWeightsFile);
  archive.read("encoder", encoder_archive);
  archive.read("policy", policy_archive);
  encoder->load(encoder_archive);
  policy->load(policy_archive);
  std::map<std::string, at::Tensor> parameters;
  for (const auto& item : encoder->named_parameters()) {
    parameters["encoder." + item.key()] = item.value().detach().clone();
  }
  for (const auto& item : policy->named_parameters()) {
    parameters["policy." + item.key()] = item.value().detach().clone();
  }
  std::filesystem::remove_all(dir);
  return parameters;
}

// The exported policies of `expected` and `actual` hold the same
// parameters, bit for bit.
void ExpectSamePolicy(const Agent& expected, const Agent& actual) {
  const auto want = PolicyParameters(expected, "expected");
  const auto got = PolicyParameters(actual, "actual");
  ASSERT_EQ(want.size(), got.size());
  for (const auto& [key, value] : want) {
    EXPECT_TRUE(at::equal(value, got.at(key))) << key;
  }
}

// An agent and schedule, on state or pixels.
struct ResumeCase {
  std::string agent;
  Schedule schedule;
  bool pixels;
  bool reward_cache = false;    // checkpointed with the run
  double policy_average = 0.0;  // the exported average, checkpointed too
  double reward_average = 0.0;  // the target reward's average, likewise

  std::shared_ptr<const Dataset> Data() const {
    return pixels ? PixelData() : PointData();
  }
  AgentConfig Config(int64_t reward_steps, int64_t target_period) const {
    AgentConfig config = TinyConfig(agent);
    config.crr.schedule = schedule;
    config.crr.reward_steps = reward_steps;
    config.crr.target_update_period = target_period;
    config.crr.reward_cache = reward_cache;
    config.policy_average = policy_average;
    config.reward.average = reward_average;
    return config;
  }
};

class Resume : public ::testing::TestWithParam<ResumeCase> {};

TEST_P(Resume, StopSaveLoadContinueEqualsUninterrupted) {
  const ResumeCase& param = GetParam();
  const auto dataset = param.Data();
  AgentConfig config = param.Config(/*reward_steps=*/6, /*target_period=*/4);
  constexpr int kTotal = 14;
  constexpr int kStop = 9;  // after a target update and phase switch

  auto uninterrupted = MakeAgent(config, dataset);
  for (int i = 0; i < kTotal; ++i) uninterrupted->Step();
  const Metrics last = uninterrupted->Step();

  const std::string dir = TempDir("resume");
  {
    auto first = MakeAgent(config, dataset);
    for (int i = 0; i < kStop; ++i) first->Step();
    first->SaveCheckpoint(dir);
    // Steps after the save must not leak into the resumed run.
    first->Step();
  }
  auto resumed = MakeAgent(config, dataset);
  resumed->LoadCheckpoint(dir);
  EXPECT_EQ(resumed->step(), kStop);
  for (int i = kStop; i < kTotal; ++i) resumed->Step();
  EXPECT_EQ(resumed->Step(), last);  // every metric, bit for bit

  ExpectSamePolicy(*uninterrupted, *resumed);
  // Two phases: the annotation comes back with the checkpoint.
  const at::Tensor held = uninterrupted->HeldRewards(*dataset, 0, 5);
  ASSERT_EQ(held.defined(), param.schedule == Schedule::kTwoPhase);
  if (held.defined()) {
    EXPECT_TRUE(at::equal(resumed->HeldRewards(*dataset, 0, 5), held));
  }
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Agents, Resume,
    ::testing::Values(
        ResumeCase{"ORIL_P", Schedule::kJoint, false},
        ResumeCase{"ORIL_T", Schedule::kTwoPhase, false},
        ResumeCase{"ORIL_R", Schedule::kJoint, true},
        ResumeCase{"ORIL_P", Schedule::kJoint, true, true},
        ResumeCase{"BC_all", Schedule::kJoint, false},
        ResumeCase{"ORIL_P", Schedule::kTwoPhase, false, false, 0.9},
        ResumeCase{"ORIL_R", Schedule::kJoint, false, false, 0.0, 0.9}));

// policy_average exports a moving average of the encoder's and policy's
// weights over the policy updates (phase 2 only, in two phases), with a
// short memory over the first updates ((1 + n) / (10 + n)) until the decay
// caps it (0.3: from the third update on), and trains as without it; a
// checkpoint without the average is not resumed with one.
TEST(PolicyAverage, ExportsTheMovingAverageAndTrainsAsWithout) {
  const auto dataset = PixelData();
  for (const std::string agent : {"BC_pos", "ORIL_P"}) {
    AgentConfig plain_config = TinyConfig(agent);
    plain_config.crr.schedule = Schedule::kTwoPhase;
    plain_config.crr.reward_steps = 3;
    AgentConfig averaged_config = plain_config;
    constexpr double kDecay = 0.3;
    averaged_config.policy_average = kDecay;
    auto plain = MakeAgent(plain_config, dataset);
    auto averaged = MakeAgent(averaged_config, dataset);
    std::map<std::string, at::Tensor> expected =
        PolicyParameters(*plain, "initial");
    int64_t updates = 0;
    for (int i = 1; i <= 9; ++i) {
      ASSERT_EQ(averaged->Step(), plain->Step()) << agent << " step " << i;
      if (agent == "ORIL_P" && i <= 3) continue;  // the reward phase
      const double decay = std::min(kDecay, (1.0 + updates) / (10.0 + updates));
      ++updates;
      for (auto& [key, value] : PolicyParameters(*plain, "live")) {
        expected[key] = expected[key] * decay + value * (1.0 - decay);
      }
    }
    const auto live = PolicyParameters(*plain, "live");
    const auto exported = PolicyParameters(*averaged, "averaged");
    ASSERT_EQ(exported.size(), expected.size());
    bool differs = false;
    for (const auto& [key, value] : exported) {
      EXPECT_TRUE(at::allclose(value, expected.at(key), 1e-5, 1e-6))
          << agent << " " << key;
      differs = differs || !at::equal(value, live.at(key));
    }
    EXPECT_TRUE(differs) << agent << ": the export is the last weights";

    const std::string dir = TempDir("average_" + agent);
    plain->SaveCheckpoint(dir);
    auto resumed = MakeAgent(averaged_config, dataset);
    try {
      resumed->LoadCheckpoint(dir);
      ADD_FAILURE() << agent << ": a checkpoint without the average loaded";
    } catch (const std::runtime_error& error) {
      EXPECT_TRUE(Mentions(error, "policy_average")) << error.what();
    }
    std::filesystem::remove_all(dir);
  }
}

// A module of an agent's checkpoint, as a reward network of `config`.
std::map<std::string, at::Tensor> RewardModule(const Agent& agent,
                                               const ObservationSpec& spec,
                                               const AgentConfig& config,
                                               const std::string& key) {
  const std::string dir = TempDir("reward_module");
  agent.SaveCheckpoint(dir);
  torch::serialize::InputArchive archive, part;
  archive.load_from(dir + "/" + kCheckpointFile);
  archive.read("module/" + key, part);
  RewardNet net(RewardObservationSpec(spec, config.reward), config.network);
  net->load(part);
  std::map<std::string, at::Tensor> parameters;
  for (const auto& item : net->named_parameters()) {
    parameters[item.key()] = item.value().detach().clone();
  }
  std::filesystem::remove_all(dir);
  return parameters;
}

// reward.average: the target reward network, and so the two-phase
// annotation, copies a moving average of the online reward network over the
// reward updates (the policy average's warm-up and cap; 0.3 caps from the
// third update), and the reward phase trains as without it; a checkpoint
// without the average is not resumed with one.
TEST(RewardAverage, AnnotatesWithTheMovingAverageAndTrainsAsWithout) {
  const auto dataset = PixelData();
  AgentConfig plain_config = TinyConfig("ORIL_P");
  plain_config.crr.schedule = Schedule::kTwoPhase;
  constexpr int kRewardSteps = 5;
  plain_config.crr.reward_steps = kRewardSteps;
  AgentConfig averaged_config = plain_config;
  constexpr double kDecay = 0.3;
  averaged_config.reward.average = kDecay;
  auto plain = MakeAgent(plain_config, dataset);
  auto averaged = MakeAgent(averaged_config, dataset);
  const ObservationSpec& spec = dataset->spec();
  auto expected = RewardModule(*plain, spec, plain_config, "reward");
  for (int i = 0; i < kRewardSteps; ++i) {
    ASSERT_EQ(averaged->Step(), plain->Step()) << "reward step " << i + 1;
    const double decay = std::min(kDecay, (1.0 + i) / (10.0 + i));
    for (auto& [key, value] :
         RewardModule(*plain, spec, plain_config, "reward")) {
      expected[key] = expected[key] * decay + value * (1.0 - decay);
    }
  }
  // The first policy update annotates every transition.
  averaged->Step();
  plain->Step();
  const auto live = RewardModule(*plain, spec, plain_config, "reward");
  const auto target =
      RewardModule(*averaged, spec, averaged_config, "target_reward");
  ASSERT_EQ(target.size(), expected.size());
  bool differs = false;
  for (const auto& [key, value] : target) {
    EXPECT_TRUE(at::allclose(value, expected.at(key), 1e-5, 1e-6)) << key;
    differs = differs || !at::equal(value, live.at(key));
  }
  EXPECT_TRUE(differs) << "the target is the last weights";
  const int64_t steps = dataset->num_steps();
  EXPECT_FALSE(at::allclose(averaged->HeldRewards(*dataset, 0, steps),
                            plain->HeldRewards(*dataset, 0, steps)))
      << "the annotation is the last weights'";

  const std::string dir = TempDir("reward_average");
  plain->SaveCheckpoint(dir);
  auto resumed = MakeAgent(averaged_config, dataset);
  try {
    resumed->LoadCheckpoint(dir);
    ADD_FAILURE() << "a checkpoint without the reward average loaded";
  } catch (const std::runtime_error& error) {
    EXPECT_TRUE(Mentions(error, "reward.average")) << error.what();
  }
  std::filesystem::remove_all(dir);
}

bool SameTensors(const std::map<std::string, at::Tensor>& a,
                 const std::map<std::string, at::Tensor>& b) {
  if (a.size() != b.size()) return false;
  for (const auto& [key, value] : a) {
    if (!b.count(key) || !at::equal(value, b.at(key))) return false;
  }
  return true;
}

// init_seed: the networks start as init_seed's, and what training draws
// (batches, augmentation) is still seed's.
TEST(InitSeed, ChoosesTheInitialWeightsOnly) {
  const auto dataset = PixelData();
  const ObservationSpec& spec = dataset->spec();
  AgentConfig seed_0 = TinyConfig("ORIL_P");
  seed_0.seed = 0;
  AgentConfig seed_1 = seed_0;
  seed_1.seed = 1;
  AgentConfig mixed = seed_1;
  mixed.init_seed = 0;
  mixed.unlabeled_split_seed = 0;  // seed 0's split: only the draws differ
  auto zero = MakeAgent(seed_0, dataset);
  auto one = MakeAgent(seed_1, dataset);
  auto one_from_zero = MakeAgent(mixed, dataset);
  const auto policy_0 = PolicyParameters(*zero, "init_0");
  EXPECT_TRUE(
      SameTensors(PolicyParameters(*one_from_zero, "init_mixed"), policy_0));
  EXPECT_FALSE(SameTensors(PolicyParameters(*one, "init_1"), policy_0));
  EXPECT_TRUE(SameTensors(RewardModule(*one_from_zero, spec, mixed, "reward"),
                          RewardModule(*zero, spec, seed_0, "reward")));
  // The same weights, seed 1's batches: another first update.
  EXPECT_NE(one_from_zero->Step(), zero->Step());
}

// update_threads 0 (auto) takes a second thread, except where one was
// measured faster: without the block cache, a learned reward that reads the
// camera over an n-step window.
TEST(UpdateThreads, AutoTakesBothCoresInOneProcessOnStateAndPixels) {
  const int intra_op = at::get_num_threads();
  at::set_num_threads(1);
  const int both = UsableCores() >= 2 ? 2 : 1;
  AgentConfig config = TinyConfig("ORIL_P");
  config.update_threads = 0;
  config.crr.n_step = 5;
  // A camera reward over a 5-step window too: the block cache keeps its
  // large blocks (block_cache.h).
  EXPECT_EQ(MakeAgent(config, PixelData())->update_threads(), both);
  EXPECT_EQ(MakeAgent(config, PointData())->update_threads(), both);
  AgentConfig ground_truth = config;
  ground_truth.agent = "CRR_GT";
  EXPECT_EQ(MakeAgent(ground_truth, PixelData())->update_threads(), both);
  AgentConfig uncached = config;
  uncached.runtime.block_cache = false;
  EXPECT_EQ(MakeAgent(uncached, PixelData())->update_threads(), 1);
  EXPECT_EQ(MakeAgent(uncached, PointData())->update_threads(), both);
  AgentConfig one = config;
  one.update_threads = 1;
  EXPECT_EQ(MakeAgent(one, PixelData())->update_threads(), 1);
  AgentConfig forced = config;
  forced.update_threads = 2;
  EXPECT_EQ(MakeAgent(forced, PixelData())->update_threads(), 2);
  at::set_num_threads(intra_op);
}

// update_threads 2 runs the rewards, the TD target and the reward model's
// step beside the critic and policy step: the same numbers as one thread,
// bit for bit, at every step and in the trained policy.
class UpdateThreads : public ::testing::TestWithParam<ResumeCase> {};

TEST_P(UpdateThreads, TwoThreadsGiveTheNumbersOfOne) {
  const ResumeCase& param = GetParam();
  const auto dataset = param.Data();
  // With and without the policy and critic's input augmentation: its draws
  // come before the side task's.
  for (const bool augmented : {false, true}) {
    AgentConfig config = param.Config(/*reward_steps=*/4, /*target_period=*/3);
    config.reward.augmentation.enabled = true;
    config.reward.augmentation.state_noise = 0.1;
    config.input_augmentation.enabled = augmented;
    config.input_augmentation.image_shift = 2;
    config.input_augmentation.state_noise = 0.05;
    config.update_threads = 1;
    AgentConfig concurrent = config;
    concurrent.update_threads = 2;
    auto one = MakeAgent(config, dataset);
    auto two = MakeAgent(concurrent, dataset);
    for (int i = 0; i < 12; ++i) {
      EXPECT_EQ(one->Step(), two->Step())
          << "step " << i + 1 << ", input augmentation " << augmented;
    }
    ExpectSamePolicy(*one, *two);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Agents, UpdateThreads,
    ::testing::Values(ResumeCase{"ORIL_P", Schedule::kJoint, false},
                      ResumeCase{"ORIL_T", Schedule::kJoint, false},
                      ResumeCase{"ORIL_P", Schedule::kTwoPhase, false},
                      ResumeCase{"ORIL_R", Schedule::kJoint, true},
                      ResumeCase{"CRR_GT", Schedule::kJoint, false},
                      ResumeCase{"FR", Schedule::kJoint, false},
                      ResumeCase{"BC_all", Schedule::kJoint, false}));

TEST(UpdateThreads, ADivergingSideOrMainPartStopsWithAClearError) {
  // The reward model (side task) or the critic (main thread) diverges; the
  // error reaches the caller either way, and nothing waits forever.
  AgentConfig reward = TinyConfig("ORIL_P");
  reward.reward.learning_rate = 1e30;
  reward.reward.gradient_clip = 1e30;
  AgentConfig critic = TinyConfig("CRR_GT");
  critic.crr.learning_rate = 1e12;
  critic.crr.gradient_clip = 1e30;
  for (AgentConfig config : {reward, critic}) {
    config.update_threads = 2;
    auto agent = MakeAgent(config, PointData());
    bool stopped = false;
    for (int i = 0; i < 50 && !stopped; ++i) {
      try {
        agent->Step();
      } catch (const std::runtime_error& error) {
        stopped = true;
        EXPECT_TRUE(Mentions(error, "non-finite")) << error.what();
      }
    }
    EXPECT_TRUE(stopped) << config.agent;
  }
}

TEST(Checkpoint, RejectsMismatchedAndCorruptFiles) {
  const auto dataset = PointData();
  const std::string dir = TempDir("bad_checkpoint");
  auto agent = MakeAgent(TinyConfig("ORIL_P"), dataset);
  agent->Step();
  agent->SaveCheckpoint(dir);

  // Another agent, another network size.
  auto other = MakeAgent(TinyConfig("ORIL_R"), dataset);
  try {
    other->LoadCheckpoint(dir);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_TRUE(Mentions(error, kCheckpointMetaFile)) << error.what();
  }
  AgentConfig wider = TinyConfig("ORIL_P");
  wider.network.torso_width = 48;
  EXPECT_THROW(MakeAgent(wider, dataset)->LoadCheckpoint(dir),
               std::runtime_error);
  // A critic of 5-step targets is not resumed as a one-step one.
  AgentConfig one_step = TinyConfig("ORIL_P");
  one_step.crr.n_step = 1;
  try {
    MakeAgent(one_step, dataset)->LoadCheckpoint(dir);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_TRUE(Mentions(error, "n_step")) << error.what();
  }

  // Corrupt weights, corrupt meta, missing directory.
  { std::ofstream(dir + "/" + kCheckpointFile) << "not a checkpoint"; }
  auto same = MakeAgent(TinyConfig("ORIL_P"), dataset);
  try {
    same->LoadCheckpoint(dir);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_TRUE(Mentions(error, kCheckpointFile)) << error.what();
  }
  { std::ofstream(dir + "/" + kCheckpointMetaFile) << "{ broken"; }
  EXPECT_THROW(same->LoadCheckpoint(dir), std::runtime_error);
  EXPECT_THROW(same->LoadCheckpoint(dir + "/missing"), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(PolicyArtifact, LoadsAndActsWithinLimits) {
  const auto dataset = PixelData();
  auto agent = MakeAgent(TinyConfig("ORIL_P"), dataset);
  for (int i = 0; i < 2; ++i) agent->Step();
  const std::string dir = TempDir("artifact");
  agent->ExportPolicy(dir);
  Policy policy(dir, "cpu", 1);
  EXPECT_EQ(policy.spec().agent, "ORIL_P");
  EXPECT_EQ(policy.spec().step, 2);
  EXPECT_EQ(policy.spec().observation, dataset->spec());
  EXPECT_EQ(policy.spec().action_names, dataset->action_names());
  StepObservation observation;
  observation.vectors["proprio"] = {0.1f, 0.2f, 0.3f, 0.4f};
  observation.image.assign(16 * 16 * 3, 100);
  const std::vector<float> mode = policy.Act(observation, true);
  ASSERT_EQ(mode.size(), 2u);
  EXPECT_EQ(policy.Act(observation, true), mode);  // deterministic
  for (int i = 0; i < 20; ++i) {
    const std::vector<float> sample = policy.Act(observation, false);
    for (size_t k = 0; k < sample.size(); ++k) {
      EXPECT_GE(sample[k], policy.spec().action_low[k]);
      EXPECT_LE(sample[k], policy.spec().action_high[k]);
    }
  }
  // Wrong observation sizes name the entry.
  StepObservation bad = observation;
  bad.vectors["proprio"].push_back(0.0f);
  try {
    policy.Act(bad, true);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "proprio")) << error.what();
  }
  bad = observation;
  bad.image.resize(10);
  EXPECT_THROW(policy.Act(bad, true), std::invalid_argument);
  bad = observation;
  bad.vectors["proprio"][0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(policy.Act(bad, true), std::invalid_argument);
  std::filesystem::remove_all(dir);
}

// The offline action error is Act's action against the recorded one on
// every step, in units of the policy's action std; another dataset's
// observation is refused, naming both.
TEST(OfflineEvaluation, ActionErrorIsActsErrorOnEveryStep) {
  const auto dataset = PixelData();
  auto agent = MakeAgent(TinyConfig("BC_pos"), dataset);
  for (int i = 0; i < 2; ++i) agent->Step();
  const std::string dir = TempDir("offline_evaluation");
  agent->ExportPolicy(dir);
  Policy policy(dir, "cpu", 1);
  const ActionErrorReport report =
      EvaluateActionError(policy, *dataset, true, /*batch_size=*/5);
  ASSERT_EQ(report.episodes.size(), dataset->episodes().size());
  EXPECT_EQ(report.steps, dataset->num_steps());
  const EpisodeInfo& episode = dataset->episodes()[1];
  double squared = 0.0;
  for (int64_t t = episode.begin; t < episode.begin + episode.length; ++t) {
    const ObservationBatch one = dataset->Observations(at::tensor({t}));
    StepObservation observation;
    observation.vectors["proprio"] =
        std::vector<float>(one.state.data_ptr<float>(),
                           one.state.data_ptr<float>() + one.state.numel());
    observation.image =
        std::vector<uint8_t>(one.image.data_ptr<uint8_t>(),
                             one.image.data_ptr<uint8_t>() + one.image.numel());
    const std::vector<float> action = policy.Act(observation, true);
    for (size_t k = 0; k < action.size(); ++k) {
      const double error =
          (action[k] - dataset->actions()[t][k].item<float>()) /
          policy.spec().action_std[k];
      squared += error * error;
    }
  }
  EXPECT_EQ(report.episodes[1].id, episode.id);
  EXPECT_EQ(report.episodes[1].steps, episode.length);
  EXPECT_NEAR(report.episodes[1].mean_squared_error,
              squared / (episode.length * dataset->action_size()), 1e-4);
  try {
    EvaluateActionError(policy, *PointData());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "is not the policy's")) << error.what();
    EXPECT_TRUE(Mentions(error, "image 16x16")) << error.what();
  }
  std::filesystem::remove_all(dir);
}

// Writes the artifact's manifest anew after a test changed its files on
// purpose: the loader's own checks behind the manifest are under test.
void Reseal(const std::string& dir) {
  WriteManifest(dir, {kPolicyWeightsFile, kPolicySpecFile});
}

// A spatial-softmax image head travels with the artifact (a flatten head
// could not load its output layer) and with the checkpoint.
TEST(PolicyArtifact, SpatialSoftmaxHeadActsAsTheAgent) {
  const auto dataset = PixelData();
  AgentConfig config = TinyConfig("BC_pos");
  config.network.image_head = ImageHead::kSpatialSoftmax;
  auto agent = MakeAgent(config, dataset);
  for (int i = 0; i < 2; ++i) agent->Step();
  const std::string dir = TempDir("artifact_spatial_softmax");
  agent->ExportPolicy(dir);
  Policy policy(dir, "cpu", 1);
  StepObservation observation;
  observation.vectors["proprio"] = {0.1f, 0.2f, 0.3f, 0.4f};
  observation.image.assign(16 * 16 * 3, 100);
  Policy again(dir, "cpu", 1);
  EXPECT_EQ(policy.Act(observation, true), again.Act(observation, true));
  // Resuming under the other head is refused.
  agent->SaveCheckpoint(dir + "/checkpoint");
  EXPECT_THROW(MakeAgent(TinyConfig("BC_pos"), dataset)
                   ->LoadCheckpoint(dir + "/checkpoint"),
               std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(PolicyArtifact, RejectsCorruptOrMismatchedArtifacts) {
  const auto dataset = PointData();
  auto agent = MakeAgent(TinyConfig("BC_all"), dataset);
  const std::string dir = TempDir("bad_artifact");
  agent->ExportPolicy(dir);
  const std::string spec_path = dir + "/" + kPolicySpecFile;
  std::stringstream text;
  text << std::ifstream(spec_path).rdbuf();
  const std::string good_spec = text.str();

  // A spec whose network does not match the weights.
  PolicySpec spec = PolicySpecFromJson(good_spec, spec_path);
  spec.network.torso_width = 64;
  { std::ofstream(spec_path) << PolicySpecToJson(spec); }
  Reseal(dir);
  try {
    Policy policy(dir);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_TRUE(Mentions(error, kPolicyWeightsFile)) << error.what();
  }
  // Normalisation of the wrong size; unparsable spec; missing fields.
  spec = PolicySpecFromJson(good_spec, spec_path);
  spec.state_mean.push_back(0.0f);
  { std::ofstream(spec_path) << PolicySpecToJson(spec); }
  Reseal(dir);
  EXPECT_THROW(Policy policy(dir), std::runtime_error);
  { std::ofstream(spec_path) << "{\"format_version\": 1}"; }
  Reseal(dir);
  EXPECT_THROW(Policy policy(dir), std::runtime_error);
  { std::ofstream(spec_path) << "not json"; }
  Reseal(dir);
  try {
    Policy policy(dir);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& error) {
    EXPECT_TRUE(Mentions(error, kPolicySpecFile)) << error.what();
  }
  // Good spec, corrupt weights.
  { std::ofstream(spec_path) << good_spec; }
  { std::ofstream(dir + "/" + kPolicyWeightsFile) << "garbage"; }
  Reseal(dir);
  EXPECT_THROW(Policy policy(dir), std::runtime_error);
  EXPECT_THROW(Policy policy(dir + "/missing"), std::runtime_error);
  std::filesystem::remove_all(dir);
}

// Overwrites one byte in the middle of `path`.
void FlipByte(const std::string& path) {
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  file.seekg(0, std::ios::end);
  const std::streamoff middle = file.tellg() / 2;
  file.seekg(middle);
  const char byte = static_cast<char>(file.get());
  file.seekp(middle);
  file.put(static_cast<char>(byte ^ 0x5a));
}

std::string LoadError(const std::function<void()>& load) {
  try {
    load();
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "";
}

// A corrupted artifact never reaches the arm: a flipped byte, a truncated
// or a missing file, a non-finite statistic, an artifact without manifest
// (its export did not finish) are refused, naming the file.
TEST(Integrity, CorruptedPolicyArtifactsAreRefusedNamingTheFile) {
  const auto dataset = PointData();
  auto agent = MakeAgent(TinyConfig("BC_all"), dataset);
  const std::string good = TempDir("integrity_good");
  agent->ExportPolicy(good, "observation: {}\n");
  EXPECT_NO_THROW(Policy policy(good));
  const auto fresh_copy = [&](const std::string& name) {
    const std::string dir = TempDir(name);
    std::filesystem::copy(good, dir);
    return dir;
  };
  const auto expect_refused = [&](const std::string& dir,
                                  const std::string& file,
                                  const std::string& what) {
    const std::string error = LoadError([&] { Policy policy(dir); });
    EXPECT_NE(error.find(file), std::string::npos) << error;
    EXPECT_NE(error.find(what), std::string::npos) << error;
    std::filesystem::remove_all(dir);
  };
  std::string dir = fresh_copy("integrity_flip");
  FlipByte(dir + "/" + kPolicyWeightsFile);
  expect_refused(dir, kPolicyWeightsFile, "SHA-256");
  dir = fresh_copy("integrity_flip_dataset");
  FlipByte(dir + "/" + kPolicyDatasetFile);
  expect_refused(dir, kPolicyDatasetFile, "SHA-256");
  dir = fresh_copy("integrity_truncated");
  std::filesystem::resize_file(
      dir + "/" + kPolicyWeightsFile,
      std::filesystem::file_size(dir + "/" + kPolicyWeightsFile) / 2);
  expect_refused(dir, kPolicyWeightsFile, "truncated");
  dir = fresh_copy("integrity_missing");
  std::filesystem::remove(dir + "/" + kPolicySpecFile);
  expect_refused(dir, kPolicySpecFile, "missing");
  dir = fresh_copy("integrity_no_manifest");
  std::filesystem::remove(dir + "/" + kManifestFile);
  expect_refused(dir, kManifestFile, "export");
  // Non-finite normalisation, with a manifest that matches it: a NaN (JSON
  // writers emit null) and a value beyond float's range (inf once read).
  for (const char* value : {"null", "1e39"}) {
    dir = fresh_copy("integrity_nan");
    std::stringstream text;
    text << std::ifstream(dir + "/" + kPolicySpecFile).rdbuf();
    PolicySpec spec = PolicySpecFromJson(text.str(), "spec");
    spec.state_std[0] = std::numeric_limits<float>::quiet_NaN();
    std::string with_nan = PolicySpecToJson(spec);
    const size_t null_at = with_nan.find("null");
    ASSERT_NE(null_at, std::string::npos) << with_nan;
    with_nan.replace(null_at, 4, value);
    std::ofstream(dir + "/" + kPolicySpecFile) << with_nan;
    WriteManifest(dir,
                  {kPolicyWeightsFile, kPolicySpecFile, kPolicyDatasetFile});
    expect_refused(dir, kPolicySpecFile, "state_std");
  }
  std::filesystem::remove_all(good);
}

TEST(Integrity, CorruptedCheckpointsAreRefusedBeforeResuming) {
  const auto dataset = PointData();
  auto agent = MakeAgent(TinyConfig("ORIL_P"), dataset);
  agent->Step();
  const std::string good = TempDir("integrity_checkpoint");
  agent->SaveCheckpoint(good);
  auto resumed = MakeAgent(TinyConfig("ORIL_P"), dataset);
  EXPECT_NO_THROW(resumed->LoadCheckpoint(good));
  for (const char* file : {kCheckpointFile, kCheckpointMetaFile}) {
    const std::string dir = TempDir("integrity_checkpoint_flip");
    std::filesystem::copy(good, dir);
    FlipByte(dir + "/" + file);
    auto other = MakeAgent(TinyConfig("ORIL_P"), dataset);
    const std::string error = LoadError([&] { other->LoadCheckpoint(dir); });
    EXPECT_NE(error.find(file), std::string::npos) << error;
    EXPECT_NE(error.find("SHA-256"), std::string::npos) << error;
    EXPECT_EQ(other->step(), 0) << "a corrupt checkpoint changed the agent";
    std::filesystem::remove_all(dir);
  }
  std::filesystem::remove_all(good);
}

TEST(Integrity, Sha256MatchesTheStandardVectors) {
  EXPECT_EQ(Sha256Hex(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // Two blocks (FIPS 180-4 example).
  EXPECT_EQ(
      Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
      "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(BadInput, EmptyDemonstrationSet) {
  const auto no_demos = std::make_shared<Dataset>(PointDataset(0, 2, 4, 10, 1));
  for (const char* name : {"ORIL_P", "ORIL_R", "ORIL_T", "FR", "BC_pos"}) {
    try {
      MakeAgent(TinyConfig(name), no_demos);
      FAIL() << "expected std::invalid_argument for " << name;
    } catch (const std::invalid_argument& error) {
      EXPECT_TRUE(Mentions(error, "D_E is empty")) << error.what();
    }
  }
  // Agents that do not need D_E still work.
  EXPECT_NO_THROW(MakeAgent(TinyConfig("BC_all"), no_demos)->Step());
  EXPECT_NO_THROW(MakeAgent(TinyConfig("CRR_GT"), no_demos)->Step());
}

TEST(BadInput, MissingRewardsOrUnlabeledEpisodes) {
  ObservationSpec spec;
  spec.vector_keys = {{"x", 1}};
  DatasetBuilder builder(spec, testing::ActionNames(1));
  for (int e = 0; e < 3; ++e) {
    builder.BeginEpisode(
        "e" + std::to_string(e),
        e == 0 ? EpisodeLabel::kDemonstration : EpisodeLabel::kUnlabeled);
    for (int t = 0; t < 4; ++t)
      builder.AddStep({{{"x", {1.0f * t}}}, {}}, {0.0f});
    builder.EndEpisode();
  }
  const auto dataset = std::make_shared<Dataset>(builder.Build());
  try {
    MakeAgent(TinyConfig("CRR_GT"), dataset);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "ground-truth")) << error.what();
  }
  const auto one_unlabeled =
      std::make_shared<Dataset>(PointDataset(2, 0, 1, 10, 1));
  EXPECT_THROW(MakeAgent(TinyConfig("ORIL_P"), one_unlabeled),
               std::invalid_argument);
  AgentConfig no_split = TinyConfig("ORIL_P");
  no_split.reward.split_unlabeled = false;
  EXPECT_NO_THROW(MakeAgent(no_split, one_unlabeled)->Step());
}

TEST(BadInput, NanInABatchIsCaughtBeforeTraining) {
  // NaN can only reach a batch through the data; the dataset refuses it,
  // naming where.
  at::Tensor state = at::zeros({6, 1});
  state[4][0] = std::numeric_limits<float>::quiet_NaN();
  ObservationSpec spec;
  spec.vector_keys = {{"x", 1}};
  try {
    Dataset dataset(spec, testing::ActionNames(1),
                    {{"d", EpisodeLabel::kDemonstration, 0, 3},
                     {"u", EpisodeLabel::kUnlabeled, 3, 3}},
                    state, at::Tensor(), at::zeros({6, 1}), at::Tensor());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "episode 'u' step 1")) << error.what();
  }
}

TEST(BadInput, DivergingTrainingStopsWithAClearError) {
  // Absurd learning rates and no clipping make the losses overflow; the
  // agent must say so instead of training on NaN.
  AgentConfig config = TinyConfig("CRR_GT");
  config.crr.learning_rate = 1e12;
  config.crr.gradient_clip = 1e30;
  auto agent = MakeAgent(config, PointData());
  bool stopped = false;
  for (int i = 0; i < 50 && !stopped; ++i) {
    try {
      agent->Step();
    } catch (const std::runtime_error& error) {
      stopped = true;
      EXPECT_TRUE(Mentions(error, "non-finite")) << error.what();
    }
  }
  EXPECT_TRUE(stopped);
}

TEST(BadInput, RewardOfChecksSizesAndAgent) {
  auto agent = MakeAgent(TinyConfig("ORIL_P"), PixelData());
  ObservationBatch wrong;
  wrong.state = at::zeros({2, 5});
  wrong.image = at::zeros({2, 16, 16, 3}, at::kByte);
  EXPECT_THROW(agent->RewardOf(wrong), std::invalid_argument);
  wrong.state = at::zeros({2, 4});
  wrong.image = at::zeros({2, 8, 16, 3}, at::kByte);
  EXPECT_THROW(agent->RewardOf(wrong), std::invalid_argument);
  wrong.image = at::zeros({2, 16, 16, 3}, at::kByte);
  EXPECT_EQ(agent->RewardOf(wrong).sizes(), (at::IntArrayRef{2}));
  auto bc = MakeAgent(TinyConfig("BC_all"), PixelData());
  EXPECT_FALSE(bc->has_reward_model());
  EXPECT_THROW(bc->RewardOf(wrong), std::logic_error);
}

}  // namespace
}  // namespace oril_learning
