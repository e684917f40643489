// rostest: the rollout runner of a deployed policy on a real arm
// (episode_operator with ~motion_services, ~driver and ~report_dir; see
// rollout_runner.test) with the real jaco_driver_bridge and a stand-in for
// the kinova-ros driver. This test plays the policy and the operator's
// joystick. What the operator relies on: nothing moves before START; a
// START switches the bridge on, an END switches it off and sends the arm
// home; each outcome lands in episodes.csv / summary.json; a discarded
// episode is labelled in labels.yaml and left out of the report. Condition
// waits, not wall-clock rates.
#include <gtest/gtest.h>
#include <oril_msgs/ActionCommand.h>
#include <oril_msgs/EpisodeEvent.h>
#include <ros/ros.h>
#include <sensor_msgs/Joy.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "jaco_test_support.h"
#include "kinova_stand_in.h"
#include "oril_recorder/episode_labels.h"

namespace {

using oril_learning::KinovaStandIn;
using oril_learning::jaco_test::kJoints;
using oril_learning::jaco_test::SpinUntil;
namespace fs = std::filesystem;

constexpr int kStart = 0, kSuccess = 1, kFailure = 2, kDiscard = 3;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

double Distance(const std::array<double, 6>& a,
                const std::array<double, 6>& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sum);
}

class RolloutRunner : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle("~").getParam("dir", dir_);
    ASSERT_FALSE(dir_.empty());
    command_pub_ = nh_.advertise<oril_msgs::ActionCommand>("command", 10);
    joy_pub_ = nh_.advertise<sensor_msgs::Joy>("joy", 10);
    episode_sub_ = nh_.subscribe<oril_msgs::EpisodeEvent>(
        "episode", 10, [this](const oril_msgs::EpisodeEvent::ConstPtr& e) {
          std::lock_guard<std::mutex> lock(mutex_);
          events_.push_back(*e);
        });
    spinner_.start();
    commander_ = std::thread([this] {
      while (!quit_) {
        if (commanding_) {
          oril_msgs::ActionCommand c;
          c.header.stamp = ros::Time::now();
          c.name = kJoints;
          c.velocity.assign(kJoints.size(), 0.0);
          c.velocity[0] = 0.1;  // [rad/s], under the bridge's clamp
          command_pub_.publish(c);
        }
        ros::WallDuration(0.05).sleep();
      }
    });
    ASSERT_TRUE(SpinUntil(
        [&] {
          return command_pub_.getNumSubscribers() >= 2 &&
                 joy_pub_.getNumSubscribers() >= 1 &&
                 episode_sub_.getNumPublishers() >= 1;
        },
        30.0))
        << "the bridge and the rollout runner are not connected";
    ASSERT_TRUE(SpinUntil([&] { return !driver_.velocities().empty(); }, 20.0))
        << "the bridge sends nothing to the driver";
  }
  void TearDown() override {
    quit_ = true;
    if (commander_.joinable()) commander_.join();
    spinner_.stop();
  }

  // The operator presses `button` and lets go once `done` holds.
  bool Press(int button, const std::function<bool()>& done) {
    sensor_msgs::Joy joy;
    joy.buttons.assign(4, 0);
    joy.header.stamp = ros::Time::now();
    joy.buttons[button] = 1;
    joy_pub_.publish(joy);
    const bool ok = SpinUntil(done, 30.0);
    joy.buttons[button] = 0;
    joy.header.stamp = ros::Time::now();
    joy_pub_.publish(joy);
    return ok;
  }
  size_t Events() {
    std::lock_guard<std::mutex> lock(mutex_);
    return events_.size();
  }
  oril_msgs::EpisodeEvent Event(size_t i) {
    std::lock_guard<std::mutex> lock(mutex_);
    return events_.at(i);
  }

  // One rollout: START, the policy moves the arm, the operator's `end`
  // button; returns once the arm is home again.
  void Rollout(int end, int homed_before) {
    const size_t events = Events();
    const int starts = driver_.calls().start;
    ASSERT_TRUE(Press(kStart, [&] {
      return Events() > events && driver_.calls().start > starts;
    })) << "START did not switch the bridge on (in/start)";
    EXPECT_EQ(Event(events).event, oril_msgs::EpisodeEvent::START);
    commanding_ = true;
    EXPECT_TRUE(SpinUntil(
        [&] {
          return Distance(driver_.joint_positions(), KinovaStandIn::kHome) >
                 0.01;
        },
        20.0))
        << "the policy's commands did not move the arm during the episode";
    ASSERT_TRUE(Press(end, [&] {
      return driver_.calls().homed > homed_before;
    })) << "the arm did not go home after the END";
    commanding_ = false;
    ASSERT_GT(Events(), events + 1);
    EXPECT_EQ(Event(events + 1).event, oril_msgs::EpisodeEvent::END);
    EXPECT_GE(driver_.calls().stop, homed_before + 1)
        << "the bridge was not switched off (in/stop) before homing";
    EXPECT_LT(Distance(driver_.joint_positions(), KinovaStandIn::kHome), 1e-9);
  }

  ros::NodeHandle nh_;
  KinovaStandIn driver_{nh_, "j2n6s300_driver"};
  ros::Publisher command_pub_, joy_pub_;
  ros::Subscriber episode_sub_;
  ros::AsyncSpinner spinner_{1};
  std::mutex mutex_;
  std::vector<oril_msgs::EpisodeEvent> events_;
  std::atomic<bool> commanding_{false}, quit_{false};
  std::thread commander_;
  std::string dir_;
};

TEST_F(RolloutRunner, HomesTheArmBetweenEpisodesAndReportsOutcomes) {
  // Before START the bridge is off: the policy's commands move nothing.
  commanding_ = true;
  ros::WallDuration(1.0).sleep();
  commanding_ = false;
  EXPECT_LT(Distance(driver_.joint_positions(), KinovaStandIn::kHome), 1e-9);
  EXPECT_EQ(Events(), 0u);

  Rollout(kSuccess, 0);
  Rollout(kFailure, 1);
  Rollout(kDiscard, 2);
  EXPECT_EQ(driver_.calls().homed, 3);
  ASSERT_EQ(Events(), 6u);
  EXPECT_EQ(Event(1).outcome, oril_msgs::EpisodeEvent::OUTCOME_SUCCESS);
  EXPECT_EQ(Event(3).outcome, oril_msgs::EpisodeEvent::OUTCOME_FAILURE);
  EXPECT_EQ(Event(5).outcome, oril_msgs::EpisodeEvent::OUTCOME_UNKNOWN);

  // The discarded third episode is labelled, not reported.
  const oril_recorder::EpisodeLabels labels =
      oril_recorder::EpisodeLabels::Load(dir_);
  const oril_recorder::EpisodeLabel* third = labels.Find(Event(4).episode_id);
  ASSERT_NE(third, nullptr) << oril_recorder::LabelsPath(dir_);
  EXPECT_TRUE(third->discarded());
  const std::string csv = ReadFile(fs::path(dir_) / "report" / "episodes.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  EXPECT_NE(csv.find(Event(0).episode_id + ",reach,policy/test,0,"),
            std::string::npos)
      << csv;
  EXPECT_EQ(csv.find(Event(4).episode_id), std::string::npos) << csv;
  const std::string summary =
      ReadFile(fs::path(dir_) / "report" / "summary.json");
  EXPECT_NE(summary.find("\"episodes\": 2"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"successes\": 1"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"return_mean\": null"), std::string::npos)
      << summary;
  fs::remove_all(dir_);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "rollout_runner_test");
  return RUN_ALL_TESTS();
}
