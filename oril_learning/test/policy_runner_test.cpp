// The deployed loop's rules without a master: when a command goes out, what
// it answers, and the zeros of the watchdog, the refusal and the switch.
// An untrained policy of the real architecture reads joint_states (2 joints)
// and one object pose; time is given, never read.
#include "oril_learning/deploy/policy_runner.h"

#include <geometry_msgs/PoseArray.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "oril_learning/core/data/observation_layout.h"
#include "oril_learning/core/networks/network_config.h"
#include "oril_learning/core/networks/networks.h"

namespace oril_learning {
namespace {

namespace fs = std::filesystem;

constexpr int64_t kMs = 1000000;  // [ns]
const std::vector<std::string> kJoints = {"j1", "j2"};

DatasetConfig Config() {
  DatasetConfig config;
  config.demonstrations.bags = {"/nonexistent/demo_*.bag"};
  config.unlabeled.bags = {"/nonexistent/*.bag"};
  config.proprio.joints = kJoints;
  config.vectors.push_back(
      {"object_poses", "object_poses", "geometry_msgs/PoseArray", 7});
  config.action.joints = kJoints;
  config.alignment_tolerance = 0.01;
  return config;
}

// An untrained artifact for Config(): wide action limits, identity
// normalisation.
void WriteArtifact(const std::string& dir, double step_period = 0.0) {
  DatasetConfig config = Config();
  config.step_period = step_period;
  PolicySpec p;
  p.agent = "untrained";
  p.observation = SpecFor(config, {7});
  p.action_names = kJoints;
  p.action_low.assign(kJoints.size(), -10.0f);
  p.action_high.assign(kJoints.size(), 10.0f);
  p.state_mean.assign(p.observation.state_size(), 0.0f);
  p.state_std.assign(p.observation.state_size(), 1.0f);
  p.action_mean.assign(kJoints.size(), 0.0f);
  p.action_std.assign(kJoints.size(), 1.0f);
  NetworkConfig network;
  ObservationEncoder encoder(p.observation, network);
  PolicyNet policy(encoder->output_size(), kJoints.size(), network);
  WritePolicyArtifact(dir, p, encoder, policy, DatasetConfigToYaml(config));
}

sensor_msgs::JointState Joints(int64_t stamp, double value = 0.1) {
  sensor_msgs::JointState m;
  m.header.stamp.fromNSec(static_cast<uint64_t>(stamp));
  m.name = kJoints;
  m.position = {value, -value};
  m.velocity = {0.0, 0.0};
  return m;
}

geometry_msgs::PoseArray Poses(int64_t stamp, int count = 1) {
  geometry_msgs::PoseArray m;
  m.header.stamp.fromNSec(static_cast<uint64_t>(stamp));
  m.poses.resize(count);
  for (auto& pose : m.poses) pose.orientation.w = 1.0;
  return m;
}

// Steady time 1000 s + stamp: each message arrives as it is stamped.
RunnerTime At(int64_t stamp) { return {1000.0 + stamp * 1e-9, stamp}; }

class PolicyRunnerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char pattern[] = "/tmp/oril_runner_XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
    WriteArtifact(dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  PolicyRunner Runner(Trigger trigger) {
    PolicyRunnerOptions options;
    options.policy_dir = dir_;
    options.trigger = trigger;
    options.safety.max_delta = 0.0;  // the action as the policy gives it
    return PolicyRunner(
        options, [this](PolicyRunner::Severity s, const std::string& text) {
          logged_.push_back(text);
          fatal_ = fatal_ || s == PolicyRunner::Severity::kFatal;
        });
  }

  static std::string dir_;
  std::vector<std::string> logged_;
  bool fatal_ = false;
};

std::string PolicyRunnerTest::dir_;

TEST_F(PolicyRunnerTest, ObservationModeAnswersEachStepOnceItIsWhole) {
  PolicyRunner runner = Runner(Trigger::kObservation);
  const int64_t t = 2000 * kMs;
  EXPECT_TRUE(runner.OnJointState(Joints(t), At(t)).empty());
  EXPECT_NE(runner.status().waiting_for.find("object_poses"),
            std::string::npos);
  const RunnerCommands answer = runner.OnVector(0, Poses(t), At(t + kMs));
  ASSERT_EQ(answer.size(), 1u);
  EXPECT_EQ(answer[0].stamp, t);
  EXPECT_EQ(answer[0].safe.reason, ZeroReason::kNone);
  EXPECT_EQ(answer[0].safe.velocity.size(), kJoints.size());
  EXPECT_TRUE(runner.status().waiting_for.empty());
  // The next step's poses first: its joint_states completes it at once.
  const int64_t next = t + 50 * kMs;
  EXPECT_TRUE(runner.OnVector(0, Poses(next), At(next)).empty());
  const RunnerCommands second = runner.OnJointState(Joints(next), At(next));
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].stamp, next);
  EXPECT_EQ(runner.status().published, 2);
  EXPECT_EQ(runner.last_state().size(), 4u + 7u);
}

TEST_F(PolicyRunnerTest, ARepeatedStepGetsTheSameAnswerAgain) {
  PolicyRunner runner = Runner(Trigger::kObservation);
  const int64_t t = 2000 * kMs;
  runner.OnVector(0, Poses(t), At(t));
  const RunnerCommands first = runner.OnJointState(Joints(t), At(t));
  ASSERT_EQ(first.size(), 1u);
  const RunnerCommands again = runner.OnJointState(Joints(t), At(t + kMs));
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].stamp, t);
  EXPECT_EQ(again[0].safe.velocity, first[0].safe.velocity);
  EXPECT_EQ(runner.status().published, 1);  // a resend, not a new command
}

TEST_F(PolicyRunnerTest, ASupersededStepIsAnsweredWithAZeroNamingWhatItLacked) {
  PolicyRunner runner = Runner(Trigger::kObservation);
  const int64_t t = 2000 * kMs, next = t + 50 * kMs;
  EXPECT_TRUE(runner.OnJointState(Joints(t), At(t)).empty());
  const RunnerCommands out = runner.OnJointState(Joints(next), At(next));
  ASSERT_EQ(out.size(), 1u);  // the old step's answer; the new one waits
  EXPECT_EQ(out[0].stamp, t);
  EXPECT_EQ(out[0].safe.reason, ZeroReason::kNoObservation);
  EXPECT_EQ(out[0].safe.velocity, std::vector<double>(kJoints.size(), 0.0));
  EXPECT_NE(runner.status().problem.find("object_poses"), std::string::npos);
  // Settle answers the pending step without waiting for more.
  const RunnerCommands settled = runner.Settle(At(next + kMs));
  ASSERT_EQ(settled.size(), 1u);
  EXPECT_EQ(settled[0].stamp, next);
  EXPECT_TRUE(runner.Settle(At(next + 2 * kMs)).empty());
}

TEST_F(PolicyRunnerTest, WatchdogSendsZerosWhileObservationsAreStale) {
  PolicyRunner runner = Runner(Trigger::kObservation);
  const int64_t t = 2000 * kMs;
  // No command before the first answer: nothing to stop yet.
  EXPECT_TRUE(runner.Tick(At(t + 1000 * kMs)).empty());
  runner.OnVector(0, Poses(t), At(t));
  ASSERT_EQ(runner.OnJointState(Joints(t), At(t)).size(), 1u);
  // Fresh, and quiet for less than half a period: nothing.
  EXPECT_TRUE(runner.Tick(At(t + 10 * kMs)).empty());
  EXPECT_TRUE(runner.Tick(At(t + 100 * kMs)).empty());  // 0.1 s < 0.25 s
  // The source stopped: zeros at the rate, stamped with the last answer
  // (a lockstep simulator waiting for a newer stamp ignores them).
  const RunnerCommands stale = runner.Tick(At(t + 400 * kMs));
  ASSERT_EQ(stale.size(), 1u);
  EXPECT_EQ(stale[0].stamp, t);
  EXPECT_EQ(stale[0].safe.reason, ZeroReason::kStale);
  EXPECT_EQ(stale[0].safe.velocity, std::vector<double>(kJoints.size(), 0.0));
  EXPECT_EQ(runner.Health().level, RunnerHealth::kWarn);
  EXPECT_EQ(runner.Tick(At(t + 450 * kMs)).size(), 1u);
  // A stale watchdog zero answers nothing: the next step still gets its own.
  const int64_t next = t + 500 * kMs;
  runner.OnVector(0, Poses(next), At(next));
  const RunnerCommands answer = runner.OnJointState(Joints(next), At(next));
  ASSERT_EQ(answer.size(), 1u);
  EXPECT_EQ(answer[0].safe.reason, ZeroReason::kNone);
}

TEST_F(PolicyRunnerTest, TimerModeActsOnTheNewestWholeObservation) {
  PolicyRunner runner = Runner(Trigger::kTimer);
  const int64_t t = 2000 * kMs;
  const RunnerCommands none = runner.Tick(At(t));
  ASSERT_EQ(none.size(), 1u);  // a command every tick, zero without data
  EXPECT_EQ(none[0].safe.reason, ZeroReason::kNoObservation);
  EXPECT_EQ(none[0].stamp, t);
  // Messages release nothing in timer mode.
  EXPECT_TRUE(runner.OnVector(0, Poses(t), At(t)).empty());
  EXPECT_TRUE(runner.OnJointState(Joints(t), At(t)).empty());
  // A newer joint_states whose poses are still in flight: the older step.
  const int64_t next = t + 50 * kMs;
  runner.OnJointState(Joints(next), At(next));
  const RunnerCommands out = runner.Tick(At(next + kMs));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].stamp, t);
  EXPECT_EQ(out[0].safe.reason, ZeroReason::kNone);
}

TEST_F(PolicyRunnerTest, AMismatchedTopicRefusesThePolicyForGood) {
  PolicyRunner runner = Runner(Trigger::kObservation);
  const int64_t t = 2000 * kMs;
  EXPECT_TRUE(runner.OnVector(0, Poses(t, 3), At(t)).empty());  // 3 poses
  EXPECT_TRUE(runner.status().refused);
  EXPECT_TRUE(fatal_);
  ASSERT_FALSE(logged_.empty());
  EXPECT_NE(logged_.back().find("object_poses"), std::string::npos);
  EXPECT_EQ(runner.Health().level, RunnerHealth::kError);
  // Every step is answered, with a zero.
  const RunnerCommands out = runner.OnJointState(Joints(t), At(t));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].safe.reason, ZeroReason::kRefused);
  const RunnerCommands tick = runner.Tick(At(t + 100 * kMs));
  ASSERT_EQ(tick.size(), 1u);  // the watchdog's zeros go on
  EXPECT_EQ(tick[0].safe.reason, ZeroReason::kRefused);
  bool accepted = true;
  runner.SetEnabled(true, &accepted);
  EXPECT_FALSE(accepted);
  runner.SetEnabled(false, &accepted);
  EXPECT_TRUE(accepted);
}

TEST_F(PolicyRunnerTest, DisabledGivesZerosAndEnablingResumes) {
  PolicyRunner runner = Runner(Trigger::kObservation);
  bool accepted = false;
  EXPECT_EQ(runner.SetEnabled(false, &accepted),
            "policy disabled: publishing zero velocity");
  EXPECT_TRUE(accepted);
  const int64_t t = 2000 * kMs;
  runner.OnVector(0, Poses(t), At(t));
  const RunnerCommands off = runner.OnJointState(Joints(t), At(t));
  ASSERT_EQ(off.size(), 1u);
  EXPECT_EQ(off[0].safe.reason, ZeroReason::kDisabled);
  EXPECT_EQ(runner.Health().message, "disabled: zero commands");
  runner.SetEnabled(true, &accepted);
  const int64_t next = t + 50 * kMs;
  runner.OnVector(0, Poses(next), At(next));
  const RunnerCommands on = runner.OnJointState(Joints(next), At(next));
  ASSERT_EQ(on.size(), 1u);
  EXPECT_EQ(on[0].safe.reason, ZeroReason::kNone);
  EXPECT_EQ(runner.Health().message, "running");
}

TEST_F(PolicyRunnerTest, NonFiniteObservationGivesAZeroForThatStepOnly) {
  PolicyRunner runner = Runner(Trigger::kObservation);
  const int64_t t = 2000 * kMs;
  runner.OnVector(0, Poses(t), At(t));
  const RunnerCommands bad = runner.OnJointState(Joints(t, NAN), At(t));
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0].safe.reason, ZeroReason::kNonFinite);
  EXPECT_FALSE(runner.status().refused);
  const int64_t next = t + 50 * kMs;
  runner.OnVector(0, Poses(next), At(next));
  const RunnerCommands good = runner.OnJointState(Joints(next), At(next));
  ASSERT_EQ(good.size(), 1u);
  EXPECT_EQ(good[0].safe.reason, ZeroReason::kNone);
}

TEST_F(PolicyRunnerTest, BadTriggerAndSafetyOptionsAreRefusedByName) {
  EXPECT_THROW(ParseTrigger("sometimes"), std::invalid_argument);
  EXPECT_EQ(ParseTrigger("observation"), Trigger::kObservation);
  PolicyRunnerOptions options;
  options.policy_dir = dir_;
  options.safety.max_velocity = {1.0};  // one limit for two joints
  options.origin = "parameters of /policy: ";
  try {
    PolicyRunner runner(options);
    FAIL() << "a wrong-sized max_velocity was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_EQ(std::string(error.what()).rfind("parameters of /policy: ", 0),
              0u);
  }
}

// A policy trained on fixed-period steps acts at that period only.
TEST_F(PolicyRunnerTest, ARateOtherThanTheDatasetsStepPeriodIsRefused) {
  char pattern[] = "/tmp/oril_runner_period_XXXXXX";
  ASSERT_NE(mkdtemp(pattern), nullptr);
  const std::string dir = pattern;
  WriteArtifact(dir, 0.05);
  PolicyRunnerOptions options;
  options.policy_dir = dir;
  options.rate = 10.0;
  try {
    PolicyRunner runner(options);
    FAIL() << "a 10 Hz policy node on 20 Hz steps was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("step_period"), std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find("set rate to 20"),
              std::string::npos)
        << error.what();
  }
  options.rate = 20.0;
  EXPECT_NO_THROW(PolicyRunner{options});
  fs::remove_all(dir);
}

}  // namespace
}  // namespace oril_learning
