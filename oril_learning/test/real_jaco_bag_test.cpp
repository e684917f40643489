// A bag in the kinova-ros driver's own names, types and rates converts
// with the shipped real-Jaco template (oril_bringup/config/
// dataset_real_jaco.yaml) as it is: joint state at 10 Hz (finger
// velocities 0), kinova_msgs/JointVelocity commands at 100 Hz in deg/s (no
// kinova_msgs installed), a jpeg camera at 30 Hz, tf from the driver.
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <oril_msgs/EpisodeEvent.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/JointState.h>
#include <tf2_msgs/TFMessage.h>
#include <topic_tools/shape_shifter.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "oril_learning/core/data/dataset_config.h"
#include "oril_learning/ros/bag_converter.h"
#include "oril_learning/safety/jaco_driver_command.h"

namespace oril_learning {
namespace {

namespace fs = std::filesystem;

constexpr double kStart = 50.0;   // [s] START
constexpr double kSeconds = 2.0;  // episode length
constexpr double kCommandHz = 100.0;
constexpr double kJointHz = 10.0;
constexpr double kCameraHz = 30.0;

// Joint 1's commanded velocity at time t [rad/s], and the position it
// gives (its integral from START).
double Velocity(double t) { return 0.2 * std::sin(t); }
double Position(double t) { return 0.2 * (std::cos(kStart) - std::cos(t)); }
constexpr double kFingerSpeed = 0.3;  // finger 1 closes [rad/s]

void WriteDriverBag(const std::string& path) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  oril_msgs::EpisodeEvent event;
  event.header.stamp = ros::Time(kStart);
  event.event = oril_msgs::EpisodeEvent::START;
  event.episode_id = "jaco_0";
  event.task = "pick";
  event.source = "teleop";
  bag.write("/episode", event.header.stamp, event);
  std::vector<std::string> names;
  for (int i = 1; i <= 6; ++i) {
    names.push_back("j2n6s300_joint_" + std::to_string(i));
  }
  for (int i = 1; i <= 3; ++i) {
    names.push_back("j2n6s300_joint_finger_" + std::to_string(i));
  }
  for (int k = 0; k * (1.0 / kJointHz) < kSeconds; ++k) {
    const ros::Time t(kStart + k / kJointHz);
    sensor_msgs::JointState js;
    js.header.stamp = t;
    js.name = names;
    js.position.assign(9, 0.5);
    js.position[0] = Position(t.toSec());
    js.position[6] = kFingerSpeed * (t.toSec() - kStart);
    js.velocity.assign(9, 0.0);            // fingers: the driver reports 0
    js.velocity[0] = Velocity(t.toSec());  // the arm's, measured
    js.effort.assign(9, 0.0);
    bag.write("/j2n6s300_driver/out/joint_state", t, js);
    tf2_msgs::TFMessage tf;
    geometry_msgs::TransformStamped tool;
    tool.header.stamp = t;
    tool.header.frame_id = "j2n6s300_link_base";
    tool.child_frame_id = "j2n6s300_end_effector";
    tool.transform.translation.x = 0.3 + 0.001 * k;
    tool.transform.rotation.w = 1.0;
    tf.transforms.push_back(tool);
    bag.write("/tf", t, tf);
  }
  for (int k = 0; k * (1.0 / kCameraHz) < kSeconds; ++k) {
    const ros::Time t(kStart + k / kCameraHz);
    cv::Mat bgr(480, 640, CV_8UC3, cv::Scalar(k, 100, 200));
    sensor_msgs::CompressedImage image;
    image.header.stamp = t;
    image.format = "bgr8; jpeg compressed bgr8";
    cv::imencode(".jpg", bgr, image.data, {cv::IMWRITE_JPEG_QUALITY, 90});
    bag.write("/camera/color/image_raw/compressed", t, image);
  }
  for (int k = 0; k * (1.0 / kCommandHz) < kSeconds; ++k) {
    const double seconds = kStart + k / kCommandHz;
    JointVelocityDeg deg{};
    deg[0] = static_cast<float>(Velocity(seconds) * 180.0 / M_PI);
    std::vector<uint8_t> bytes = SerializeJointVelocity(deg);
    topic_tools::ShapeShifter shape;
    shape.morph(kJointVelocityMd5, kJointVelocityType, kJointVelocityDefinition,
                "");
    ros::serialization::IStream in(bytes.data(),
                                   static_cast<uint32_t>(bytes.size()));
    shape.read(in);
    bag.write("/j2n6s300_driver/in/joint_velocity", ros::Time(seconds), shape);
  }
  event.header.stamp = ros::Time(kStart + kSeconds);
  event.event = oril_msgs::EpisodeEvent::END;
  event.outcome = oril_msgs::EpisodeEvent::OUTCOME_SUCCESS;
  bag.write("/episode", event.header.stamp, event);
}

// A driver bag in a fresh folder and the shipped template, cached there.
class RealJacoBag : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/oril_real_jaco_XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir = pattern;
    WriteDriverBag(dir + "/jaco_0.bag");
    config = LoadDatasetConfig(ORIL_BRINGUP_SOURCE_DIR
                               "/config/dataset_real_jaco.yaml");
    config.cache_dir = dir + "/cache";
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string dir;
  DatasetConfig config;
};

TEST_F(RealJacoBag, DriverFormatsConvertWithTheShippedTemplate) {
  config.step_period = 0.0;  // one step per command (the template has 0.05)
  std::vector<int64_t> sizes;
  const auto episodes = ConvertBag(dir + "/jaco_0.bag", config, &sizes);
  ASSERT_EQ(episodes.size(), 1u);
  const ConvertedEpisode& e = episodes[0];
  // One step per 100 Hz command, but for the commands after the last 10 Hz
  // joint state and transform: the fingers' velocity needs the joint state
  // period holding the step, and tf is interpolated, never extrapolated, so
  // up to one period (10 commands) at the end is dropped, and the reason
  // says so. (A known limit with a slow joint state.)
  const size_t commands = static_cast<size_t>(kSeconds * kCommandHz);
  EXPECT_LE(e.dropped_steps, 10) << e.drop_reason;
  EXPECT_EQ(e.steps.size() + static_cast<size_t>(e.dropped_steps), commands);
  if (e.dropped_steps > 0) {
    EXPECT_TRUE(e.drop_reason.find("extrapolation") != std::string::npos ||
                e.drop_reason.find("inferred_joints") != std::string::npos)
        << e.drop_reason;
  }
  for (const ConvertedStep& step : e.steps) {
    ASSERT_EQ(step.action.size(), 9u);  // 6 commanded, 3 fingers inferred
    EXPECT_NEAR(step.action[0], Velocity(step.stamp * 1e-9), 1e-5)
        << "deg/s -> rad/s at " << step.stamp;
    EXPECT_NEAR(step.action[6], kFingerSpeed, 1e-4) << "finger 1";
    EXPECT_NEAR(step.action[7], 0.0, 1e-6) << "finger 2 holds";
    EXPECT_EQ(step.observation.image.size(), 64u * 64u * 3u);
  }
}

// step_period: the 100 Hz commands give steps at the deploy rate (20 Hz),
// each holding the latest command, not one step per command message.
TEST_F(RealJacoBag, AStepPeriodGivesStepsAtTheDeployRate) {
  ASSERT_EQ(config.step_period, 0.05) << "the shipped template's";
  std::vector<int64_t> sizes;
  const auto episodes = ConvertBag(dir + "/jaco_0.bag", config, &sizes);
  ASSERT_EQ(episodes.size(), 1u);
  const ConvertedEpisode& e = episodes[0];
  const size_t steps = static_cast<size_t>(kSeconds / config.step_period);
  // As above, up to one joint-state period at the end (2 steps) is dropped.
  EXPECT_EQ(e.steps.size() + static_cast<size_t>(e.dropped_steps), steps);
  EXPECT_LE(e.dropped_steps, 2) << e.drop_reason;
  for (size_t k = 1; k < e.steps.size(); ++k) {
    EXPECT_EQ(e.steps[k].stamp - e.steps[k - 1].stamp, 50000000)
        << "one step per 50 ms";
  }
  for (const ConvertedStep& step : e.steps) {
    EXPECT_NEAR(step.action[0], Velocity(step.stamp * 1e-9), 1e-5)
        << "the command at the step, at " << step.stamp;
  }
}

// A joystick bag: no command topic, only what the driver measured. With
// `joint_state_field: inferred_velocity` the action at each joint state is
// the velocity reached over the next one: measured there for the arm, from
// position differences for the fingers (whose reported velocity is 0).
TEST_F(RealJacoBag, JoystickBagInfersActionsFromTheNextJointPositions) {
  config.step_period = 0.0;  // one step per joint state
  config.action.topic = config.proprio.topic;
  config.action.type = "sensor_msgs/JointState";
  config.action.joint_state_field = kInferredVelocityField;
  config.action.joints = config.proprio.joints;
  config.action.inferred_joints.clear();
  // The fingers' velocities are not measured: from their positions.
  config.action.position_rate_joints = {"j2n6s300_joint_finger_1",
                                        "j2n6s300_joint_finger_2",
                                        "j2n6s300_joint_finger_3"};
  // The field survives the artifact's dataset.yaml round trip.
  EXPECT_TRUE(ParseDatasetConfig(DatasetConfigToYaml(config), "round trip")
                  .action.inferred());
  std::vector<int64_t> sizes;
  const auto episodes = ConvertBag(dir + "/jaco_0.bag", config, &sizes);
  ASSERT_EQ(episodes.size(), 1u);
  const ConvertedEpisode& e = episodes[0];
  // One step per 10 Hz joint state but the last (no next one).
  EXPECT_EQ(e.steps.size(), static_cast<size_t>(kSeconds * kJointHz) - 1);
  EXPECT_EQ(e.dropped_steps, 0) << e.drop_reason;
  for (const ConvertedStep& step : e.steps) {
    ASSERT_EQ(step.action.size(), 9u);
    const double t = step.stamp * 1e-9, dt = 1.0 / kJointHz;
    // The arm: the velocity measured at the next joint state.
    EXPECT_NEAR(step.action[0], Velocity(t + dt), 1e-5) << "at " << t;
    EXPECT_NEAR(step.action[6], kFingerSpeed, 1e-5) << "finger 1 at " << t;
    EXPECT_NEAR(step.action[1], 0.0, 1e-6);
  }
}

}  // namespace
}  // namespace oril_learning
