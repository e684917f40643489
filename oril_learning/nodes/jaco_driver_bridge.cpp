// `rosrun oril_learning jaco_driver_bridge`: drives a Jaco 2 through the
// kinova-ros driver with the policy node's commands. Wiring only; the
// conversion, hold, timeout and finger goals are JacoDriverCommand's.
//   command (oril_msgs/ActionCommand, rad/s)  ->  <driver>/in/joint_velocity
//     (kinova_msgs/JointVelocity, deg/s, re-sent at ~rate, zeros when the
//     command is older than ~command_timeout or ~enable is false)
//   finger velocities (integrated)  ->  <driver>/fingers_action/
//     finger_positions/goal (kinova_msgs/SetFingersPositionActionGoal)
//   <driver>/out/joint_state: where the finger targets start.
// Types are published by name, md5sum and definition (kinova_msgs is not
// in Debian); a driver built from kinova-ros receives them as its own.
// Built where kinova_msgs is installed (ORIL_HAVE_KINOVA_MSGS), the
// bridge takes the definitions from the package and refuses to start if
// its md5sums differ from the driver's that the wire format here follows.
#include <diagnostic_updater/diagnostic_updater.h>
#include <oril_msgs/ActionCommand.h>
#include <ros/ros.h>
#include <ros/serialization.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/SetBool.h>
#include <topic_tools/shape_shifter.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <mutex>
#include <string>
#include <vector>

#include "oril_learning/safety/jaco_driver_command.h"

#ifdef ORIL_HAVE_KINOVA_MSGS
#include <kinova_msgs/JointVelocity.h>
#include <kinova_msgs/SetFingersPositionActionGoal.h>
#endif

namespace {

using oril_learning::kFingerGoalDefinition;
using oril_learning::kFingerGoalMd5;
using oril_learning::kFingerGoalType;
using oril_learning::kJointVelocityDefinition;
using oril_learning::kJointVelocityMd5;
using oril_learning::kJointVelocityType;

double Steady() { return ros::SteadyTime::now().toSec(); }

// The driver's type: our constants, or with kinova_msgs installed its own
// definition after checking its md5sum equals ours.
struct DriverType {
  std::string name, md5, definition;
};

template <typename Installed>
DriverType Checked(const char* name, const char* md5, const char* definition) {
#ifdef ORIL_HAVE_KINOVA_MSGS
  (void)definition;  // the package's own is used
  namespace traits = ros::message_traits;
  const std::string installed = traits::MD5Sum<Installed>::value();
  if (installed != md5) {
    throw std::runtime_error(std::string("the installed ") + name +
                             " has md5sum " + installed +
                             ", the kinova-ros driver's is " + md5 +
                             ": rebuild against the driver's kinova_msgs");
  }
  return {name, md5, traits::Definition<Installed>::value()};
#else
  return {name, md5, definition};
#endif
}

#ifdef ORIL_HAVE_KINOVA_MSGS
using InstalledJointVelocity = kinova_msgs::JointVelocity;
using InstalledFingerGoal = kinova_msgs::SetFingersPositionActionGoal;
#else
using InstalledJointVelocity = void;
using InstalledFingerGoal = void;
#endif

// A publisher of a type known by name, md5sum and definition only: the
// morphed message is kept and refilled with each message's bytes.
class RawPublisher {
 public:
  RawPublisher() = default;
  RawPublisher(ros::NodeHandle& nh, const std::string& topic,
               const std::string& type, const std::string& md5,
               const std::string& definition) {
    shape_.morph(md5, type, definition, "false");
    pub_ = shape_.advertise(nh, topic, 10);
  }
  void Publish(std::vector<uint8_t> bytes) {
    ros::serialization::IStream stream(bytes.data(),
                                       static_cast<uint32_t>(bytes.size()));
    shape_.read(stream);
    pub_.publish(shape_);  // serialised here: the buffer is ours again
  }
  std::string topic() const { return pub_.getTopic(); }

 private:
  topic_tools::ShapeShifter shape_;
  ros::Publisher pub_;
};

class JacoDriverBridge {
 public:
  JacoDriverBridge(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : command_(LoadOptions(pnh)) {
    std::string driver = "j2n6s300_driver";
    pnh.param("driver", driver, driver);
    double rate = 100.0;
    pnh.param("rate", rate, rate);
    if (!(rate > 0.0)) {
      throw std::invalid_argument("parameter " + pnh.resolveName("rate") +
                                  " must be > 0 [Hz]");
    }
    const DriverType velocity = Checked<InstalledJointVelocity>(
        kJointVelocityType, kJointVelocityMd5, kJointVelocityDefinition);
    const DriverType finger = Checked<InstalledFingerGoal>(
        kFingerGoalType, kFingerGoalMd5, kFingerGoalDefinition);
    velocity_pub_ =
        RawPublisher(nh, driver + "/in/joint_velocity", velocity.name,
                     velocity.md5, velocity.definition);
    finger_pub_ =
        RawPublisher(nh, driver + "/fingers_action/finger_positions/goal",
                     finger.name, finger.md5, finger.definition);
    command_sub_ =
        nh.subscribe("command", 10, &JacoDriverBridge::OnCommand, this);
    joint_state_sub_ = nh.subscribe(driver + "/out/joint_state", 10,
                                    &JacoDriverBridge::OnJointState, this);
    enable_srv_ =
        pnh.advertiseService("enable", &JacoDriverBridge::OnEnable, this);
    timer_ = nh.createSteadyTimer(ros::WallDuration(1.0 / rate),
                                  &JacoDriverBridge::OnTimer, this);
    updater_.setHardwareID(driver);
    updater_.add("jaco_driver_bridge", this, &JacoDriverBridge::Diagnose);
    diagnostics_timer_ = nh.createSteadyTimer(
        ros::WallDuration(1.0),
        [this](const ros::SteadyTimerEvent&) { updater_.force_update(); });
    ROS_INFO(
        "jaco_driver_bridge: %s -> %s at %.0f Hz (deg/s; zeros after %.2f s "
        "without a command), fingers -> %s",
        command_sub_.getTopic().c_str(), velocity_pub_.topic().c_str(), rate,
        options_.command_timeout, finger_pub_.topic().c_str());
  }

  // On shutdown: zeros for a few driver periods, so that neither a last
  // command nor the arm's buffer keeps it moving.
  void StopArm() {
    timer_.stop();
    for (int i = 0; i < kStopRepeats; ++i) {
      velocity_pub_.Publish(oril_learning::SerializeJointVelocity({}));
      ros::WallDuration(0.01).sleep();
    }
    ROS_INFO("jaco_driver_bridge: stopped; zero velocity sent");
  }

 private:
  static constexpr int kStopRepeats = 10;

  oril_learning::JacoCommandOptions LoadOptions(ros::NodeHandle& pnh) {
    std::string prefix = "j2n6s300";
    pnh.param("joint_prefix", prefix, prefix);
    for (int i = 1; i <= 6; ++i) {
      options_.arm_joints.push_back(prefix + "_joint_" + std::to_string(i));
    }
    for (int i = 1; i <= 3; ++i) {
      options_.finger_joints.push_back(prefix + "_joint_finger_" +
                                       std::to_string(i));
    }
    pnh.param("command_timeout", options_.command_timeout,
              options_.command_timeout);
    pnh.param("finger_max_turns", options_.finger_max_turns,
              options_.finger_max_turns);
    pnh.param("finger_goal_min_change", options_.finger_goal_min_change,
              options_.finger_goal_min_change);
    pnh.param("finger_goal_period", options_.finger_goal_period,
              options_.finger_goal_period);
    return options_;
  }

  void OnCommand(const oril_msgs::ActionCommand& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string problem =
        command_.SetCommand(msg.name, msg.velocity, Steady());
    if (!problem.empty()) {
      ROS_ERROR_THROTTLE(1.0,
                         "jaco_driver_bridge: command on %s refused (%s); "
                         "the arm gets zeros once the last one is stale",
                         command_sub_.getTopic().c_str(), problem.c_str());
    }
  }

  void OnJointState(const sensor_msgs::JointState& msg) {
    std::array<double, 3> fingers{};
    for (size_t i = 0; i < 3; ++i) {
      const auto it = std::find(msg.name.begin(), msg.name.end(),
                                options_.finger_joints[i]);
      const size_t index = static_cast<size_t>(it - msg.name.begin());
      if (it == msg.name.end() || index >= msg.position.size()) return;
      fingers[i] = msg.position[index];
    }
    std::lock_guard<std::mutex> lock(mutex_);
    command_.SetFingerPositions(fingers);
  }

  bool OnEnable(std_srvs::SetBool::Request& request,
                std_srvs::SetBool::Response& response) {
    enabled_ = request.data;
    response.success = true;
    response.message = enabled_ ? "commands pass to the driver"
                                : "disabled: sending zero velocity";
    ROS_INFO("jaco_driver_bridge: %s", response.message.c_str());
    return true;
  }

  // /diagnostics (rqt_runtime_monitor): OK while commands pass, WARN when
  // the arm is held at zero (stale policy, disabled).
  void Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double age = command_.CommandAge(Steady());
    const bool fresh = age <= options_.command_timeout;
    if (!enabled_) {
      status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                     "disabled: sending zero velocity");
    } else if (!fresh) {
      status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                     "no fresh command: sending zero velocity");
    } else {
      status.summary(diagnostic_msgs::DiagnosticStatus::OK,
                     "commands pass to the driver");
    }
    status.add("enabled", enabled_ ? "true" : "false");
    status.add("command age [s]", std::isfinite(age) ? age : -1.0);
    status.add("messages sent", sent_);
    status.add("finger goals sent", goals_);
    status.add("finger positions known",
               command_.has_finger_positions() ? "true" : "false");
  }

  void OnTimer(const ros::SteadyTimerEvent&) {
    oril_learning::JointVelocityDeg velocity;
    std::optional<oril_learning::FingerTurns> goal;
    const double now = Steady();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const bool fresh = command_.CommandAge(now) <= options_.command_timeout;
      if (was_fresh_ && !fresh) {
        ROS_WARN("jaco_driver_bridge: no command for %.2f s: sending zeros",
                 options_.command_timeout);
      }
      was_fresh_ = fresh;
      velocity = command_.Tick(now, enabled_);
      if (enabled_) goal = command_.FingerGoal(now);
    }
    velocity_pub_.Publish(oril_learning::SerializeJointVelocity(velocity));
    ++sent_;
    if (goal) {
      const ros::Time stamp = ros::Time::now();
      const std::string id = ros::this_node::getName() + "-fingers-" +
                             std::to_string(++goals_) + "-" +
                             std::to_string(stamp.toSec());
      finger_pub_.Publish(oril_learning::SerializeFingerGoal(
          *goal, static_cast<int64_t>(stamp.toNSec()), "", id));
    }
  }

  oril_learning::JacoCommandOptions options_;
  std::mutex mutex_;
  oril_learning::JacoDriverCommand command_;
  std::atomic<bool> enabled_{true};
  bool was_fresh_ = false;
  uint64_t goals_ = 0, sent_ = 0;  // ros::spin: one thread
  diagnostic_updater::Updater updater_;
  ros::SteadyTimer diagnostics_timer_;
  RawPublisher velocity_pub_, finger_pub_;
  ros::Subscriber command_sub_, joint_state_sub_;
  ros::ServiceServer enable_srv_;
  ros::SteadyTimer timer_;
};

}  // namespace

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

int main(int argc, char** argv) {
  // Our own SIGINT/SIGTERM handling: the last word to the driver is zero.
  ros::init(argc, argv, "jaco_driver_bridge",
            ros::init_options::NoSigintHandler);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    JacoDriverBridge bridge(nh, pnh);
    ros::AsyncSpinner spinner(1);
    spinner.start();
    while (!g_stop && ros::ok()) ros::WallDuration(0.01).sleep();
    spinner.stop();
    bridge.StopArm();
  } catch (const std::exception& error) {
    ROS_FATAL("jaco_driver_bridge: %s", error.what());
    return 1;
  }
  ros::shutdown();
  return 0;
}
