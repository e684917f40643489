// Actions inferred from measured joint positions (a joystick bag has no
// command topic) against the true commands, on the simulator where both are
// known: the scripted agents' episodes are written to a bag as the bridge
// publishes them and converted twice, once with the commands and once with
// `joint_state_field: inferred_velocity`. Prints the lag and the error the
// README quotes; asserts the lag is 0 steps and the error small.
#include <gtest/gtest.h>
#include <oril_msgs/ActionCommand.h>
#include <oril_msgs/EpisodeEvent.h>
#include <rosbag/bag.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "oril_learning/core/data/dataset_config.h"
#include "oril_learning/ros/bag_converter.h"
#include "oril_sim_bridge/msg_conversion.h"
#include "oril_sim_bridge/scripted_agents.h"
#include "oril_sim_bridge/simulator.h"

namespace oril_study {
namespace {

namespace fs = std::filesystem;
namespace sim = oril_sim_bridge;
namespace ol = oril_learning;

constexpr double kPeriod = 0.05;  // the bridge's control period [s]

// One episode per source, stamped as the lockstep bridge stamps them.
void WriteSimBag(const std::string& path, sim::Task task,
                 const std::vector<std::string>& sources, int length) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  sim::SimOptions options;
  options.episode_length = length;
  sim::Simulator simulator(options);
  double now = 1.0;
  for (size_t e = 0; e < sources.size(); ++e) {
    simulator.Reset(task, static_cast<std::uint32_t>(7 + e));
    auto agent = sim::MakeScriptedAgent(sources[e]);
    agent->Reset(task, static_cast<std::uint32_t>(7 + e));
    oril_msgs::EpisodeEvent event;
    event.header.stamp = ros::Time(now);
    event.event = oril_msgs::EpisodeEvent::START;
    event.episode_id = "e" + std::to_string(e);
    event.source = sources[e];
    bag.write("/episode", event.header.stamp, event);
    while (!simulator.Done()) {
      const ros::Time stamp(now);
      const sim::AgentObservation obs = simulator.Observe();
      bag.write("/joint_states", stamp, sim::ToJointState(obs, stamp));
      const sim::JointVector velocity = agent->Act(obs);
      oril_msgs::ActionCommand command;
      command.header.stamp = stamp;
      command.name.assign(sim::kJointNames.begin(), sim::kJointNames.end());
      // What the simulator applies: the command within the joint limits.
      for (int j = 0; j < sim::kNumJoints; ++j) {
        command.velocity.push_back(std::clamp(
            velocity[j], -sim::kVelocityLimits[j], sim::kVelocityLimits[j]));
      }
      bag.write("/command", stamp, command);
      simulator.Step(velocity);
      now += kPeriod;
    }
    // The arm's state after the last command, as the next episode's first
    // joint_states would show it (and the post-roll records).
    const ros::Time stamp(now);
    bag.write("/joint_states", stamp,
              sim::ToJointState(simulator.Observe(), stamp));
    event.header.stamp = stamp;
    event.event = oril_msgs::EpisodeEvent::END;
    bag.write("/episode", stamp, event);
    now += kPeriod;
  }
}

ol::DatasetConfig Config(bool inferred, bool position_rate = false) {
  ol::DatasetConfig config;
  config.proprio.topic = "joint_states";
  config.proprio.joints.assign(sim::kJointNames.begin(),
                               sim::kJointNames.end());
  config.proprio.fields = {"position"};
  config.action.joints = config.proprio.joints;
  if (inferred) {
    config.action.topic = "joint_states";
    config.action.type = "sensor_msgs/JointState";
    config.action.joint_state_field = ol::kInferredVelocityField;
    if (position_rate) {
      config.action.position_rate_joints = config.action.joints;
    } else {  // as on the Jaco: fingers from positions, the arm measured
      config.action.position_rate_joints.assign(
          sim::kJointNames.begin() + sim::kNumArmJoints,
          sim::kJointNames.end());
    }
  }
  return config;
}

struct Agreement {
  int best_arm_lag = 0, best_finger_lag = 0;
  double arm_error = 0, arm_mean = 0;        // mean |.| at lag 0 [rad/s]
  double finger_error = 0, finger_mean = 0;  // mean |.| at lag 0 [rad/s]
  int64_t steps = 0;
};

// inferred[t + lag] against command[t], per episode, lags -2..2.
Agreement Compare(const std::vector<ol::ConvertedEpisode>& commanded,
                  const std::vector<ol::ConvertedEpisode>& inferred) {
  std::map<int, double> arm, finger;
  Agreement a;
  for (size_t e = 0; e < commanded.size(); ++e) {
    const auto& truth = commanded[e].steps;
    const auto& guess = inferred[e].steps;
    EXPECT_EQ(guess.size(), truth.size()) << commanded[e].id;
    for (size_t t = 0; t < truth.size() && t < guess.size(); ++t) {
      EXPECT_EQ(guess[t].stamp, truth[t].stamp);
      for (int lag = -2; lag <= 2; ++lag) {
        const int64_t k = static_cast<int64_t>(t) + lag;
        if (k < 0 || k >= static_cast<int64_t>(guess.size())) continue;
        for (int j = 0; j < sim::kNumJoints; ++j) {
          const double d = std::abs(guess[k].action[j] - truth[t].action[j]);
          (j < sim::kNumArmJoints ? arm : finger)[lag] += d;
        }
      }
      for (int j = 0; j < sim::kNumJoints; ++j) {
        (j < sim::kNumArmJoints ? a.arm_mean : a.finger_mean) +=
            std::abs(truth[t].action[j]);
      }
      ++a.steps;
    }
  }
  for (const auto& [lag, error] : arm) {
    if (error < arm[a.best_arm_lag]) a.best_arm_lag = lag;
  }
  for (const auto& [lag, error] : finger) {
    if (error < finger[a.best_finger_lag]) a.best_finger_lag = lag;
  }
  const double arm_n = static_cast<double>(a.steps) * sim::kNumArmJoints;
  const double finger_n =
      static_cast<double>(a.steps) * (sim::kNumJoints - sim::kNumArmJoints);
  a.arm_error = arm[0] / arm_n;
  a.arm_mean /= arm_n;
  a.finger_error = finger[0] / finger_n;
  a.finger_mean /= finger_n;
  return a;
}

void Print(const char* how, const Agreement& a) {
  std::printf(
      "inferred (%s) vs commanded, lift, expert + noisy_0.3 + random, %ld "
      "steps: best lag arm %d, fingers %d steps; at lag 0 mean |error| arm "
      "%.4f rad/s (mean |command| %.4f), fingers %.4f (mean |command| "
      "%.4f)\n",
      how, static_cast<long>(a.steps), a.best_arm_lag, a.best_finger_lag,
      a.arm_error, a.arm_mean, a.finger_error, a.finger_mean);
}

TEST(InferredActions, MatchTheSimulatorsCommandsAtLagZero) {
  char pattern[] = "/tmp/oril_inferred_XXXXXX";
  ASSERT_NE(mkdtemp(pattern), nullptr);
  const std::string bag = std::string(pattern) + "/sim.bag";
  WriteSimBag(bag, sim::Task::kLift,
              {"scripted/expert", "scripted/noisy_0.3", "scripted/random"},
              120);
  std::vector<int64_t> sizes;
  const auto commanded = ol::ConvertBag(bag, Config(false), &sizes);
  ASSERT_EQ(commanded.size(), 3u);
  // As on the Jaco: the arm's velocity measured at the next joint state,
  // the fingers' from position differences.
  const Agreement measured =
      Compare(commanded, ol::ConvertBag(bag, Config(true), &sizes));
  // Every joint from position differences (the mean over the period).
  const Agreement rates =
      Compare(commanded, ol::ConvertBag(bag, Config(true, true), &sizes));
  Print("arm measured, fingers position rate", measured);
  Print("all position rate", rates);
  EXPECT_EQ(measured.best_arm_lag, 0);
  EXPECT_EQ(rates.best_arm_lag, 0);
  EXPECT_LT(measured.arm_error, 0.25 * measured.arm_mean);
  fs::remove_all(pattern);
}

}  // namespace
}  // namespace oril_study
