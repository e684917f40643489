// A training run end to end on bags written here: dataset through the
// cache, updates, metrics, checkpoints, resume, artifact, annotations.
#include "oril_learning/core/training/training_run.h"

#include <gtest/gtest.h>
#include <rosbag/view.h>
#include <std_msgs/Float32.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>

#include "oril_learning/core/agents/agent.h"
#include "oril_learning/core/agents/policy.h"
#include "oril_learning/core/config/resume_settings.h"
#include "oril_learning/ros/annotated_bag.h"
#include "oril_learning/ros/bag_converter.h"
#include "oril_learning/ros/bag_dataset.h"
#include "synthetic_bags.h"

namespace oril_learning {
namespace {

namespace fs = std::filesystem;
using namespace testing_bags;  // NOLINT: test helpers

// Tiny networks: the test checks the plumbing, not learning.
constexpr char kTinyAgent[] = R"(
agent: ORIL_P
seed: 3
network: {preset: cpu, state_embedding: 8, cnn_channels: [4, 4, 4],
          image_embedding: 8, torso_width: 16, torso_blocks: 1, atoms: 11}
batch: {expert: 4, unlabeled_1: 4, unlabeled_2: 4, early: 2}
)";

class TrainingRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/oril_training_run_XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
    WriteBag(dir_ + "/demo_0.bag", {"d0"});
    WriteBag(dir_ + "/u_1.bag", {"u1", "scripted/random"});
    WriteBag(dir_ + "/u_2.bag", {"u2", "scripted/noisy_0.5"});
    data_ = std::make_shared<CachedDataset>(
        LoadBagDataset(Config(dir_), [](const std::string&) {}));
  }
  void TearDown() override { fs::remove_all(dir_); }

  TrainingOptions Options(int64_t steps) const {
    TrainingOptions options;
    options.output_dir = dir_ + "/run";
    options.steps = steps;
    options.log_every = 2;
    options.checkpoint_every = 3;
    return options;
  }

  std::string dir_;
  std::shared_ptr<const CachedDataset> data_;
};

std::string ReadAll(const fs::path& path) {
  std::ifstream file(path);
  return std::string(std::istreambuf_iterator<char>(file), {});
}

TEST_F(TrainingRunTest, WritesMetricsCheckpointArtifactAndAnnotations) {
  const AgentConfig config = AgentConfigFromYaml(kTinyAgent);
  TrainingRun run(Options(6), config, data_);
  std::vector<int64_t> progress_steps;
  std::vector<std::string> annotated;
  std::vector<const EpisodeRecord*> annotated_episodes;
  ASSERT_TRUE(run.Run(
      [&](const TrainingProgress& p) { progress_steps.push_back(p.step); },
      [&](const EpisodeAnnotation& a) {
        annotated.push_back(WriteAnnotatedBag(a, dir_ + "/annotated"));
        annotated_episodes.push_back(a.episode);
      }));
  EXPECT_EQ(progress_steps, (std::vector<int64_t>{2, 4, 6}));
  const fs::path out = dir_ + "/run";
  EXPECT_TRUE(fs::exists(out / "checkpoint" / kCheckpointFile));
  EXPECT_TRUE(fs::exists(out / "resolved_config.yaml"));
  const YAML::Node report =
      YAML::LoadFile((out / "dataset_report.yaml").string());
  EXPECT_NE(ReadAll(out / "dataset_report.yaml").find("u_2.bag"),
            std::string::npos);
  // What the policy was trained on: per stream, how old its messages were.
  ASSERT_EQ(report["observation_ages"].size(), 2u);  // joints, camera
  EXPECT_EQ(report["observation_ages"][1]["topic"].as<std::string>(),
            "/camera/image_raw");
  EXPECT_LE(report["observation_ages"][0]["max_s"].as<double>(),
            Config(dir_).alignment_tolerance + 1e-9);
  EXPECT_GE(report["observation_ages"][0]["max_s"].as<double>(),
            report["observation_ages"][0]["p99_worst_s"].as<double>());
  const std::string metrics = ReadAll(out / "metrics.csv");
  EXPECT_EQ(metrics.rfind("step,metric,value\n", 0), 0u);
  EXPECT_NE(metrics.find("\n6,critic_loss,"), std::string::npos) << metrics;

  // The artifact loads into a policy that acts on a converted observation.
  Policy policy((out / "policy").string());
  EXPECT_EQ(policy.spec().action_names, kJoints);
  std::vector<int64_t> sizes;
  const auto episode = ConvertBag(dir_ + "/demo_0.bag", Config(dir_), &sizes);
  EXPECT_EQ(policy.Act(episode[0].steps[0].observation, true).size(), 2u);

  // One annotation per episode: a CSV row per step, a bag with `reward`.
  EXPECT_TRUE(fs::exists(out / "annotations" / "summary.csv"));
  const std::string csv = ReadAll(out / "annotations" / "d0.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), kSteps + 1);
  ASSERT_EQ(annotated.size(), 3u);
  rosbag::Bag bag(annotated[0], rosbag::bagmode::Read);
  rosbag::View rewards(bag,
                       rosbag::TopicQuery(std::string("/") + kRewardTopic));
  EXPECT_EQ(rewards.size(), static_cast<uint32_t>(kSteps - 1));
  // Each stamp t carries the trained model's reward of s_{t+1}: the final
  // checkpoint, loaded into a fresh agent, gives the same numbers.
  const EpisodeRecord& record = *annotated_episodes.at(0);
  std::unique_ptr<Agent> agent =
      MakeAgent(config, std::shared_ptr<const Dataset>(data_, &data_->dataset));
  agent->LoadCheckpoint((out / "checkpoint").string());
  std::map<int64_t, float> expected;  // stamp of step t -> R(s_{t+1})
  for (int64_t t = 0; t + 1 < record.length; ++t) {
    const at::Tensor next = at::full({1}, record.begin + t + 1, at::kLong);
    expected[data_->stamps[record.begin + t].item<int64_t>()] =
        agent->RewardOf(data_->dataset.Observations(next)).item<float>();
  }
  bool differs_from_own_state = false;
  for (const rosbag::MessageInstance& m : rewards) {
    const float r = m.instantiate<std_msgs::Float32>()->data;
    const int64_t stamp = static_cast<int64_t>(m.getTime().toNSec());
    ASSERT_EQ(expected.count(stamp), 1u) << "reward at an unknown stamp";
    EXPECT_NEAR(r, expected.at(stamp), 1e-5) << "stamp " << stamp;
    const int64_t t = std::distance(expected.begin(), expected.find(stamp));
    const at::Tensor own = at::full({1}, record.begin + t, at::kLong);
    const float own_reward =
        agent->RewardOf(data_->dataset.Observations(own)).item<float>();
    differs_from_own_state |= std::abs(own_reward - r) > 1e-4;
  }
  // Otherwise R(s_t) and R(s_{t+1}) could not be told apart here.
  EXPECT_TRUE(differs_from_own_state);
  rosbag::View all(bag);
  EXPECT_GT(all.size(), rewards.size());  // the original topics are kept
}

TEST_F(TrainingRunTest, SnapshotsArePolicyArtifactsWithTheirDatasetConfig) {
  TrainingOptions options = Options(6);
  options.snapshot_every = 2;
  options.artifact_dataset_yaml = DatasetConfigToYaml(Config(dir_));
  TrainingRun run(options, AgentConfigFromYaml(kTinyAgent), data_);
  ASSERT_TRUE(run.Run(nullptr, nullptr));
  for (int64_t step : {2, 4, 6}) {
    const fs::path snapshot = SnapshotDir(options.output_dir, step);
    EXPECT_EQ(snapshot.filename(), "step_0000000" + std::to_string(step));
    Policy policy(snapshot.string());  // loads: a whole artifact
    EXPECT_EQ(policy.spec().step, step);
    EXPECT_EQ(ReadAll(snapshot / kPolicyDatasetFile),
              options.artifact_dataset_yaml);
  }
  EXPECT_FALSE(fs::exists(SnapshotDir(options.output_dir, 1)));
  EXPECT_EQ(
      ReadAll(fs::path(options.output_dir) / "policy" / kPolicyDatasetFile),
      options.artifact_dataset_yaml);
}

// Each episode's part of the data in annotations/summary.csv: the halves
// of D_U follow unlabeled_split_seed, which defaults to the training seed.
TEST_F(TrainingRunTest, AnnotationsNameEachEpisodesPartOfTheSplitSeedsSplit) {
  for (int i = 3; i <= 8; ++i) {
    const std::string id = "u" + std::to_string(i);
    WriteBag(dir_ + "/" + id + ".bag", {id, "scripted/random"});
  }
  const auto data = std::make_shared<CachedDataset>(
      LoadBagDataset(Config(dir_), [](const std::string&) {}));
  int runs = 0;
  const auto parts_of = [&](const std::string& settings) {
    TrainingOptions options = Options(1);
    options.output_dir = dir_ + "/run_" + std::to_string(++runs);
    std::string yaml = kTinyAgent;
    yaml.replace(yaml.find("seed: 3\n"), 8, settings);
    TrainingRun run(options, AgentConfigFromYaml(yaml), data);
    EXPECT_TRUE(run.Run(nullptr, nullptr));
    std::ifstream summary(fs::path(options.output_dir) / "annotations" /
                          "summary.csv");
    std::string line;
    std::getline(summary, line);
    EXPECT_EQ(line, "episode,label,source,outcome,length,mean_reward,part");
    std::map<std::string, std::string> parts;
    while (std::getline(summary, line)) {
      parts[line.substr(0, line.find(','))] = line.substr(line.rfind(',') + 1);
    }
    return parts;
  };
  const auto seed_0 = parts_of("seed: 0\n");
  const auto seed_1 = parts_of("seed: 1\n");
  ASSERT_EQ(seed_0.size(), 9u);
  EXPECT_EQ(seed_0.at("d0"), "D_E");
  EXPECT_EQ(std::count_if(seed_0.begin(), seed_0.end(),
                          [](const auto& p) { return p.second == "D_U^1"; }),
            4);
  EXPECT_EQ(std::count_if(seed_0.begin(), seed_0.end(),
                          [](const auto& p) { return p.second == "D_U^2"; }),
            4);
  EXPECT_NE(seed_1, seed_0);
  EXPECT_EQ(parts_of("seed: 1\nunlabeled_split_seed: 0\n"), seed_0);
  EXPECT_EQ(parts_of("seed: 0\nunlabeled_split_seed: 1\n"), seed_1);
  // Without the split, every unlabeled episode is in D_U whole.
  for (const auto& [episode, part] :
       parts_of("seed: 0\nreward: {split_unlabeled: false}\n")) {
    EXPECT_EQ(part, episode == "d0" ? "D_E" : "D_U") << episode;
  }
}

TEST_F(TrainingRunTest, InterruptedRunResumesToTheSameWeights) {
  const AgentConfig config = AgentConfigFromYaml(kTinyAgent);
  {  // Uninterrupted reference in its own folder.
    TrainingOptions options = Options(6);
    options.output_dir = dir_ + "/reference";
    TrainingRun reference(options, config, data_);
    ASSERT_TRUE(reference.Run({}));
  }
  {
    std::atomic<bool> stop{false};
    TrainingRun first(Options(6), config, data_);
    // Stop after the progress report at step 4 (between checkpoints 3 and 6).
    EXPECT_FALSE(first.Run(
        [&](const TrainingProgress& p) {
          if (p.step == 4) stop = true;
        },
        {}, &stop));
  }
  TrainingRun second(Options(6), config, data_);
  EXPECT_EQ(second.resumed_from(), 4);
  ASSERT_TRUE(second.Run({}));
  const std::string resumed = ReadAll(dir_ + "/run/metrics.csv");
  const std::string reference = ReadAll(dir_ + "/reference/metrics.csv");
  EXPECT_EQ(resumed, reference);
  EXPECT_EQ(ReadAll(dir_ + "/run/policy/" + kPolicyWeightsFile),
            ReadAll(dir_ + "/reference/policy/" + kPolicyWeightsFile));
}

// A checkpoint trained under one learning rate is not continued under
// another: the error names the setting and the file that holds the old one.
TEST_F(TrainingRunTest, ResumeUnderOtherLearningSettingsIsRefused) {
  const AgentConfig config = AgentConfigFromYaml(kTinyAgent);
  {
    TrainingRun first(Options(3), config, data_);
    ASSERT_TRUE(first.Run({}));
  }
  AgentConfig faster = config;
  faster.crr.learning_rate = 0.001;
  try {
    TrainingRun second(Options(6), faster, data_);
    FAIL() << "resumed under another crr.learning_rate";
  } catch (const std::runtime_error& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("crr.learning_rate"), std::string::npos) << what;
    EXPECT_NE(what.find("checkpoint/settings.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("0.0003 -> 0.001"), std::string::npos) << what;
    EXPECT_NE(what.find("--fresh"), std::string::npos) << what;
  }
  // The refused attempt left the run as it was: the old settings resume.
  TrainingRun again(Options(6), config, data_);
  EXPECT_EQ(again.resumed_from(), 3);
  // --fresh starts over in the same folder under the new settings, and drops
  // the old checkpoint at once: a fresh run killed before its first save
  // must not leave the old weights to be resumed under the new settings.
  TrainingOptions fresh = Options(6);
  fresh.resume = false;
  TrainingRun restarted(fresh, faster, data_);
  EXPECT_EQ(restarted.resumed_from(), 0);
  EXPECT_FALSE(fs::exists(dir_ + "/run/checkpoint"));
  TrainingRun after_kill(Options(6), faster, data_);
  EXPECT_EQ(after_kill.resumed_from(), 0);
}

// The settings travel inside the checkpoint folder, so they describe the
// checkpoint whatever happens to resolved_config.yaml.
TEST_F(TrainingRunTest, CheckpointHoldsItsSettings) {
  const AgentConfig config = AgentConfigFromYaml(kTinyAgent);
  {
    TrainingRun first(Options(3), config, data_);
    ASSERT_TRUE(first.Run({}));
  }
  EXPECT_EQ(ReadAll(dir_ + "/run/checkpoint/settings.yaml"),
            AgentConfigToYaml(config));
  fs::remove(dir_ + "/run/resolved_config.yaml");
  AgentConfig other = config;
  other.seed += 1;
  EXPECT_THROW(TrainingRun(Options(6), other, data_), std::runtime_error);
  // A truncated settings file is named as unreadable, not as a change.
  { std::ofstream(dir_ + "/run/checkpoint/settings.yaml") << ""; }
  try {
    TrainingRun broken(Options(6), config, data_);
    FAIL() << "resumed with an empty settings.yaml";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("unreadable"), std::string::npos)
        << error.what();
  }
}

// What may change on a resume without changing what is learned: the budget
// and the thread counts.
TEST_F(TrainingRunTest, ResumeWithALongerBudgetAndOtherThreadsIsAllowed) {
  const AgentConfig config = AgentConfigFromYaml(kTinyAgent);
  {
    TrainingRun first(Options(3), config, data_);
    ASSERT_TRUE(first.Run({}));
  }
  AgentConfig threaded = config;
  threaded.update_threads = 2;
  TrainingRun longer(Options(6), threaded, data_);
  EXPECT_EQ(longer.resumed_from(), 3);
  EXPECT_TRUE(longer.Run({}));
}

TEST(ChangedLearningSettings, NamesEachChangedAddedOrRemovedSetting) {
  const std::string before =
      "agent: ORIL_P\nseed: 0\nupdate_threads: 0\n"
      "network: {cnn_channels: [16, 32], atoms: 51}\n"
      "crr: {learning_rate: 0.0003}\ntraining: {steps: 100}\n";
  const std::string now =
      "agent: ORIL_P\nseed: 0\nupdate_threads: 2\n"
      "network: {cnn_channels: [16, 64], atoms: 51}\n"
      "crr: {learning_rate: 0.0003, weights: exp}\ntraining: {steps: 900}\n";
  EXPECT_EQ(ChangedLearningSettings(before, now),
            (std::vector<std::string>{"network.cnn_channels: [16, 32] -> "
                                      "[16, 64]",
                                      "crr.weights: (absent) -> exp"}));
  EXPECT_TRUE(ChangedLearningSettings(before, before).empty());
  EXPECT_EQ(
      ChangedLearningSettings("agent: BC_all\nseed: 0\n", "agent: BC_all\n"),
      std::vector<std::string>{"seed: 0 -> (absent)"});
  EXPECT_THROW(ChangedLearningSettings("a: [", now), std::runtime_error);
  EXPECT_THROW(ChangedLearningSettings("", now), std::runtime_error);
}

TEST(ChangedLearningSettings, ComparesNumbersByValue) {
  EXPECT_TRUE(ChangedLearningSettings("crr: {learning_rate: 0.0003}",
                                      "crr: {learning_rate: "
                                      "0.00029999999999999997}")
                  .empty());
  EXPECT_EQ(
      ChangedLearningSettings("crr: {learning_rate: 0.00029999999999999997}",
                              "crr: {learning_rate: 0.001}"),
      std::vector<std::string>{"crr.learning_rate: 0.0003 -> 0.001"});
}

// Runs made before crr.n_step existed had one-step targets: they resume
// under n_step 1 and are refused under 5.
TEST(ChangedLearningSettings, OlderRunsHadOneStepTargets) {
  EXPECT_TRUE(ChangedLearningSettings("crr: {discount: 0.99}",
                                      "crr: {discount: 0.99, n_step: 1}")
                  .empty());
  EXPECT_EQ(ChangedLearningSettings("crr: {discount: 0.99}",
                                    "crr: {discount: 0.99, n_step: 5}"),
            std::vector<std::string>{"crr.n_step: 1 -> 5"});
  // Before policy_average, the last weights were exported.
  EXPECT_TRUE(ChangedLearningSettings("seed: 0", "seed: 0\npolicy_average: 0.0")
                  .empty());
  EXPECT_EQ(
      ChangedLearningSettings("seed: 0", "seed: 0\npolicy_average: 0.999"),
      std::vector<std::string>{"policy_average: 0 -> 0.999"});
  // Before reward.average, the target reward copied the last weights.
  EXPECT_TRUE(ChangedLearningSettings("reward: {eta: 0.5}",
                                      "reward: {eta: 0.5, average: 0.0}")
                  .empty());
  EXPECT_EQ(ChangedLearningSettings("reward: {eta: 0.5}",
                                    "reward: {eta: 0.5, average: 0.999}"),
            std::vector<std::string>{"reward.average: 0 -> 0.999"});
  // Before reward.pu_loss, ORIL_P's loss was the log loss.
  EXPECT_TRUE(ChangedLearningSettings("reward: {eta: 0.5}",
                                      "reward: {eta: 0.5, pu_loss: log}")
                  .empty());
  EXPECT_EQ(ChangedLearningSettings("reward: {eta: 0.5}",
                                    "reward: {eta: 0.5, pu_loss: sigmoid}"),
            std::vector<std::string>{"reward.pu_loss: log -> sigmoid"});
  // Before unlabeled_split_seed and init_seed, the training seed split D_U and
  // drew the initial weights.
  EXPECT_TRUE(
      ChangedLearningSettings("seed: 1", "seed: 1\nunlabeled_split_seed: -1")
          .empty());
  EXPECT_EQ(
      ChangedLearningSettings("seed: 1", "seed: 1\nunlabeled_split_seed: 0"),
      std::vector<std::string>{"unlabeled_split_seed: -1 -> 0"});
  EXPECT_TRUE(
      ChangedLearningSettings("seed: 1", "seed: 1\ninit_seed: -1").empty());
}

TEST_F(TrainingRunTest, MissingOutputDirIsRefused) {
  TrainingOptions options = Options(2);
  options.output_dir.clear();
  EXPECT_THROW(TrainingRun(options, AgentConfigFromYaml(kTinyAgent), data_),
               std::invalid_argument);
}

}  // namespace
}  // namespace oril_learning
