// `rosrun oril_learning jaco_driver_bridge`: drives a Jaco 2 through the
// kinova-ros driver with the policy node's commands, and is the last gate
// before the arm. Wiring only; the conversion and finger goals are
// JacoDriverCommand's, the enable latch, limits and faults ArmGuard's.
//   command (oril_msgs/ActionCommand, rad/s, only from ~commander)
//     -> <driver>/in/joint_velocity (kinova_msgs/JointVelocity, deg/s,
//        re-sent at ~rate; zeros unless enabled and no fault latched)
//   finger velocities (integrated)  ->  <driver>/fingers_action/
//     finger_positions (kinova_msgs/SetFingersPosition): actionlib's
//     client; a goal when the target moved enough, every goal cancelled
//     on disable and on a fault, the target re-synced to the measured
//     fingers
//   <driver>/out/joint_state: joint limits, where finger targets start
//   <driver>/out/tool_pose: the workspace box and the table plane
//   ~enable (std_srvs/SetBool): true calls <driver>/in/start, false
//     <driver>/in/stop; starts disabled.
// The joint velocity is published by name, md5sum and definition, the
// finger action through our copy of its types (kinova_msgs is not in
// Debian); a driver built from kinova-ros receives them as its own.
// Built where kinova_msgs is installed (ORIL_HAVE_KINOVA_MSGS), the
// bridge takes the definitions from the package and refuses to start if
// its md5sums differ from the driver's that the wire format here follows.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseStamped.h>
#include <oril_msgs/ActionCommand.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <ros/serialization.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Joy.h>
#include <std_srvs/SetBool.h>
#include <topic_tools/shape_shifter.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "oril_learning/ros/finger_action_client.h"
#include "oril_learning/ros/number_list_param.h"
#include "oril_learning/safety/arm_guard.h"
#include "oril_learning/safety/jaco_driver_command.h"
#include "oril_msgs/kinova_finger_action.h"
#include "oril_msgs/kinova_services.h"

#ifdef ORIL_HAVE_KINOVA_MSGS
#include <kinova_msgs/JointVelocity.h>
#include <kinova_msgs/SetFingersPositionAction.h>
#endif

namespace {

using oril_learning::ArmFault;
using oril_learning::Deadman;
using oril_learning::kJacoArmJoints;
using oril_learning::kJointVelocityDefinition;
using oril_learning::kJointVelocityMd5;
using oril_learning::kJointVelocityType;

double Steady() { return ros::SteadyTime::now().toSec(); }
constexpr double kInf = std::numeric_limits<double>::infinity();
// Refused commands keep the diagnostics at ERROR this long after the last
// [s], so that an operator sees a stray publisher.
constexpr double kRefusalMemory = 5.0;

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
#else
using InstalledJointVelocity = void;
#endif

// With kinova_msgs installed, its finger action's types must be the ones
// our client speaks (oril_msgs/kinova_finger_action.h).
void CheckInstalledFingerAction() {
#ifdef ORIL_HAVE_KINOVA_MSGS
  namespace k = oril_msgs::kinova;
  namespace traits = ros::message_traits;
  Checked<kinova_msgs::SetFingersPositionActionGoal>(
      traits::DataType<k::SetFingersPositionActionGoal>::value(),
      traits::MD5Sum<k::SetFingersPositionActionGoal>::value(), "");
  Checked<kinova_msgs::SetFingersPositionActionResult>(
      traits::DataType<k::SetFingersPositionActionResult>::value(),
      traits::MD5Sum<k::SetFingersPositionActionResult>::value(), "");
  Checked<kinova_msgs::SetFingersPositionActionFeedback>(
      traits::DataType<k::SetFingersPositionActionFeedback>::value(),
      traits::MD5Sum<k::SetFingersPositionActionFeedback>::value(), "");
#endif
}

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
    std::lock_guard<std::mutex> lock(mutex_);  // timer and service threads
    ros::serialization::IStream stream(bytes.data(),
                                       static_cast<uint32_t>(bytes.size()));
    shape_.read(stream);
    pub_.publish(shape_);  // serialised here: the buffer is ours again
  }
  std::string topic() const { return pub_.getTopic(); }
  uint32_t subscribers() const { return pub_.getNumSubscribers(); }

 private:
  std::mutex mutex_;
  topic_tools::ShapeShifter shape_;
  ros::Publisher pub_;
};

// Calls the driver's in/stop off the timer's thread: a fault must not wait
// for the driver to answer before the next zeros go out.
class StopCaller {
 public:
  explicit StopCaller(ros::ServiceClient client)
      : client_(std::move(client)), thread_([this] { Run(); }) {}
  ~StopCaller() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  void Request() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = true;
    }
    wake_.notify_one();
  }

 private:
  void Run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      wake_.wait(lock, [this] { return pending_ || done_; });
      if (done_) return;
      pending_ = false;
      lock.unlock();
      oril_msgs::kinova::Stop stop;
      if (!client_.call(stop)) {
        ROS_ERROR("jaco_driver_bridge: %s failed after a fault",
                  client_.getService().c_str());
      }
      lock.lock();
    }
  }

  ros::ServiceClient client_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool pending_ = false, done_ = false;
  std::thread thread_;
};

// ~deadman: none | joy (hold ~deadman/button of sensor_msgs/Joy on
// ~deadman/topic) | heartbeat (any message on ~deadman/topic). Its input
// older than ~deadman/timeout is lost (a fault); a released button holds.
struct DeadmanInput {
  enum class Kind { kNone, kJoy, kHeartbeat } kind = Kind::kNone;
  std::string topic;
  int button = 0;
  double timeout = 0.5;
  double last = -kInf;  // steady time of the last message
  bool pressed = false;

  Deadman State(double now) const {
    if (kind == Kind::kNone) return Deadman::kNotConfigured;
    if (!(now - last <= timeout)) {
      // Never seen since start: released (waiting), not lost.
      return std::isfinite(last) ? Deadman::kLost : Deadman::kReleased;
    }
    return kind == Kind::kHeartbeat || pressed ? Deadman::kHeld
                                               : Deadman::kReleased;
  }
};

std::string ToString(Deadman d) {
  switch (d) {
    case Deadman::kNotConfigured:
      return "not configured";
    case Deadman::kHeld:
      return "held";
    case Deadman::kReleased:
      return "released";
    case Deadman::kLost:
      return "lost";
  }
  return "unknown";
}

class JacoDriverBridge {
 public:
  JacoDriverBridge(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : command_(LoadOptions(pnh)),
        guard_(LoadLimits(pnh)),
        fingers_(nh, Driver(pnh) + "/fingers_action/finger_positions"),
        stop_caller_(nh.serviceClient<oril_msgs::kinova::Stop>(Driver(pnh) +
                                                               "/in/stop")) {
    const std::string driver = Driver(pnh);
    double rate = 100.0;
    pnh.param("rate", rate, rate);
    if (!(rate > 0.0)) {
      throw std::invalid_argument("parameter " + pnh.resolveName("rate") +
                                  " must be > 0 [Hz]");
    }
    pnh.param("commander", commander_, std::string("/policy_node"));
    if (!commander_.empty()) commander_ = nh.resolveName(commander_);
    pnh.param("driver_services", driver_services_, true);
    LoadDeadman(pnh);
    const DriverType velocity = Checked<InstalledJointVelocity>(
        kJointVelocityType, kJointVelocityMd5, kJointVelocityDefinition);
    CheckInstalledFingerAction();
    velocity_pub_ = std::make_unique<RawPublisher>(
        nh, driver + "/in/joint_velocity", velocity.name, velocity.md5,
        velocity.definition);
    start_client_ =
        nh.serviceClient<oril_msgs::kinova::Start>(driver + "/in/start");
    stop_client_ =
        nh.serviceClient<oril_msgs::kinova::Stop>(driver + "/in/stop");
    command_sub_ =
        nh.subscribe("command", 10, &JacoDriverBridge::OnCommand, this);
    joint_state_sub_ = nh.subscribe(driver + "/out/joint_state", 10,
                                    &JacoDriverBridge::OnJointState, this);
    std::string tool_pose = driver + "/out/tool_pose";
    pnh.param("tool_pose_topic", tool_pose, tool_pose);
    tool_pose_sub_ =
        nh.subscribe(tool_pose, 10, &JacoDriverBridge::OnToolPose, this);
    if (deadman_.kind == DeadmanInput::Kind::kJoy) {
      deadman_sub_ =
          nh.subscribe(deadman_.topic, 10, &JacoDriverBridge::OnJoy, this);
    } else if (deadman_.kind == DeadmanInput::Kind::kHeartbeat) {
      deadman_sub_ = nh.subscribe<topic_tools::ShapeShifter>(
          deadman_.topic, 10,
          [this](const topic_tools::ShapeShifter::ConstPtr&) {
            std::lock_guard<std::mutex> lock(mutex_);
            deadman_.last = Steady();
          });
    }
    enable_srv_ =
        pnh.advertiseService("enable", &JacoDriverBridge::OnEnable, this);
    // The zeros must go out whatever the other callbacks wait for (a
    // driver service call): the timer has a queue and a thread of its own.
    ros::NodeHandle timer_nh(nh);
    timer_nh.setCallbackQueue(&timer_queue_);
    timer_ = timer_nh.createSteadyTimer(ros::WallDuration(1.0 / rate),
                                        &JacoDriverBridge::OnTimer, this);
    timer_spinner_.start();
    updater_.setHardwareID(driver);
    updater_.add("jaco_driver_bridge", this, &JacoDriverBridge::Diagnose);
    diagnostics_timer_ = nh.createSteadyTimer(
        ros::WallDuration(1.0),
        [this](const ros::SteadyTimerEvent&) { updater_.force_update(); });
    ROS_INFO(
        "jaco_driver_bridge: DISABLED until %s true. %s (from %s) -> %s at "
        "%.0f Hz (deg/s, clamped; a fault latches zeros), fingers -> %s",
        enable_srv_.getService().c_str(), command_sub_.getTopic().c_str(),
        commander_.empty() ? "anyone" : commander_.c_str(),
        velocity_pub_->topic().c_str(), rate, fingers_.action().c_str());
    if (commander_.empty()) {
      ROS_WARN(
          "jaco_driver_bridge: ~commander is empty: commands from any "
          "publisher reach the arm");
    }
  }

  // On shutdown: zeros for a few driver periods, so that neither a last
  // command nor the arm's buffer keeps it moving.
  void StopArm() {
    timer_.stop();
    timer_spinner_.stop();
    for (int i = 0; i < kStopRepeats; ++i) {
      velocity_pub_->Publish(oril_learning::SerializeJointVelocity({}));
      ros::WallDuration(0.01).sleep();
    }
    ROS_INFO("jaco_driver_bridge: stopped; zero velocity sent");
  }

 private:
  static constexpr int kStopRepeats = 10;

  static std::string Driver(ros::NodeHandle& pnh) {
    std::string driver = "j2n6s300_driver";
    pnh.param("driver", driver, driver);
    return driver;
  }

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

  static void CopySix(const std::vector<double>& from,
                      oril_learning::ArmJoints* to) {
    std::copy(from.begin(), from.end(), to->begin());
  }

  oril_learning::ArmLimits LoadLimits(ros::NodeHandle& pnh) {
    oril_learning::ArmLimits l;
    const auto six = [](const oril_learning::ArmJoints& a) {
      return std::vector<double>(a.begin(), a.end());
    };
    CopySix(oril_learning::NumberListParam(pnh, "max_velocity",
                                           six(l.max_velocity_deg), "[deg/s]",
                                           kJacoArmJoints),
            &l.max_velocity_deg);
    CopySix(
        oril_learning::NumberListParam(pnh, "position_min", six(l.position_min),
                                       "[rad]", kJacoArmJoints),
        &l.position_min);
    CopySix(
        oril_learning::NumberListParam(pnh, "position_max", six(l.position_max),
                                       "[rad]", kJacoArmJoints),
        &l.position_max);
    pnh.param("lookahead", l.lookahead, l.lookahead);
    l.command_timeout = options_.command_timeout;
    pnh.param("joint_state_timeout", l.joint_state_timeout,
              l.joint_state_timeout);
    pnh.param("tool_pose_timeout", l.tool_pose_timeout, l.tool_pose_timeout);
    pnh.param("table_z", l.table_z, l.table_z);
    l.workspace =
        pnh.hasParam("workspace_min") || pnh.hasParam("workspace_max");
    if (l.workspace) {
      const auto three = [&](const std::string& key) {
        const std::vector<double> v =
            oril_learning::NumberListParam(pnh, key, {}, "[m]", 3);
        if (v.empty()) {
          throw std::invalid_argument("parameter '" + pnh.resolveName(key) +
                                      "' is needed beside the other "
                                      "workspace bound [m]");
        }
        return oril_learning::Point3{v[0], v[1], v[2]};
      };
      l.workspace_min = three("workspace_min");
      l.workspace_max = three("workspace_max");
    }
    return l;
  }

  void LoadDeadman(ros::NodeHandle& pnh) {
    std::string kind = "none";
    pnh.param("deadman/type", kind, kind);
    pnh.param("deadman/topic", deadman_.topic, std::string("joy"));
    pnh.param("deadman/button", deadman_.button, 0);
    pnh.param("deadman/timeout", deadman_.timeout, deadman_.timeout);
    if (kind == "joy") {
      deadman_.kind = DeadmanInput::Kind::kJoy;
    } else if (kind == "heartbeat") {
      deadman_.kind = DeadmanInput::Kind::kHeartbeat;
    } else if (kind != "none") {
      throw std::invalid_argument("parameter '" +
                                  pnh.resolveName("deadman/type") + "' is '" +
                                  kind + "' (expected none, joy or heartbeat)");
    }
    if (!(deadman_.timeout > 0.0) || deadman_.button < 0) {
      throw std::invalid_argument(
          "parameters '" + pnh.resolveName("deadman") +
          "/timeout' must be > 0 [s] and '/button' >= 0");
    }
  }

  void OnCommand(const ros::MessageEvent<const oril_msgs::ActionCommand>& e) {
    const std::string publisher = e.getPublisherName();
    std::lock_guard<std::mutex> lock(mutex_);
    if (!commander_.empty() && publisher != commander_) {
      ++refused_;
      refused_from_ = publisher;
      refused_time_ = Steady();
      ROS_ERROR_THROTTLE(1.0,
                         "jaco_driver_bridge: command on %s from %s refused: "
                         "only %s commands the arm (~commander)",
                         command_sub_.getTopic().c_str(), publisher.c_str(),
                         commander_.c_str());
      return;
    }
    const oril_msgs::ActionCommand& msg = *e.getConstMessage();
    bool non_finite = false;
    const std::string problem =
        command_.SetCommand(msg.name, msg.velocity, Steady(), &non_finite);
    if (problem.empty()) return;
    ++invalid_;
    if (non_finite && guard_.Fault(ArmFault::kNonFiniteCommand, problem)) {
      OnLatched();
    }
    ROS_ERROR_THROTTLE(1.0, "jaco_driver_bridge: command on %s refused (%s)",
                       command_sub_.getTopic().c_str(), problem.c_str());
  }

  void OnJointState(const sensor_msgs::JointState& msg) {
    std::array<double, 3> fingers{};
    oril_learning::ArmJoints arm{};
    const auto position = [&](const std::string& name, double* out) {
      const auto it = std::find(msg.name.begin(), msg.name.end(), name);
      const size_t index = static_cast<size_t>(it - msg.name.begin());
      if (it == msg.name.end() || index >= msg.position.size()) return false;
      *out = msg.position[index];
      return std::isfinite(*out);
    };
    for (size_t i = 0; i < kJacoArmJoints; ++i) {
      if (!position(options_.arm_joints[i], &arm[i])) return;
    }
    for (size_t i = 0; i < 3; ++i) {
      if (!position(options_.finger_joints[i], &fingers[i])) return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    arm_.joint_position = arm;
    joint_state_time_ = Steady();
    command_.SetFingerPositions(fingers);
  }

  void OnToolPose(const geometry_msgs::PoseStamped& msg) {
    const oril_learning::Point3 p = {msg.pose.position.x, msg.pose.position.y,
                                     msg.pose.position.z};
    if (!std::isfinite(p[0] + p[1] + p[2])) return;  // counts as stale
    std::lock_guard<std::mutex> lock(mutex_);
    const double now = Steady();
    // The tool's velocity from consecutive poses, by their stamps when the
    // driver stamps them, else by arrival.
    const double stamp = msg.header.stamp.toSec();
    const double t = stamp > 0.0 ? stamp : now;
    if (std::isfinite(tool_pose_time_) && t > tool_stamp_) {
      for (size_t a = 0; a < 3; ++a) {
        arm_.tool_velocity[a] =
            (p[a] - arm_.tool_position[a]) / (t - tool_stamp_);
      }
    }
    arm_.tool_position = p;
    tool_stamp_ = t;
    tool_pose_time_ = now;
  }

  void OnJoy(const sensor_msgs::Joy& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    deadman_.last = Steady();
    const size_t b = static_cast<size_t>(deadman_.button);
    deadman_.pressed = b < msg.buttons.size() && msg.buttons[b] != 0;
  }

  // Stops the fingers' motion and forgets their target (after a latch or
  // a disable). Called with mutex_ held.
  void StopFingers() {
    command_.ResyncFingers();
    fingers_.CancelAll();
  }

  void OnLatched() {  // mutex_ held
    ROS_ERROR("jaco_driver_bridge: %s", guard_.holding().c_str());
    StopFingers();
    if (driver_services_) stop_caller_.Request();
  }

  bool OnEnable(std_srvs::SetBool::Request& request,
                std_srvs::SetBool::Response& response) {
    if (request.data && driver_services_) {
      oril_msgs::kinova::Start start;
      if (!start_client_.call(start)) {
        response.success = false;
        response.message = "still disabled: " + start_client_.getService() +
                           " failed (is the driver running?)";
        ROS_ERROR("jaco_driver_bridge: %s", response.message.c_str());
        return true;
      }
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (request.data) {
        guard_.Enable();
        command_.ForgetCommand();
        command_.ResyncFingers();
      } else {
        guard_.Disable();
        StopFingers();
      }
    }
    response.success = true;
    response.message = request.data
                           ? "enabled: commands from " +
                                 (commander_.empty() ? "anyone" : commander_) +
                                 " pass to the driver"
                           : "disabled: sending zero velocity";
    if (!request.data && driver_services_) {
      oril_msgs::kinova::Stop stop;
      if (!stop_client_.call(stop)) {
        response.message += "; " + stop_client_.getService() +
                            " failed (zeros are sent all the same)";
      }
    }
    ROS_INFO("jaco_driver_bridge: %s", response.message.c_str());
    return true;
  }

  oril_learning::ArmMeasurement Measure(double now) {  // mutex_ held
    arm_.driver_listening = velocity_pub_->subscribers() > 0;
    arm_.joint_state_age = now - joint_state_time_;
    arm_.tool_pose_age = now - tool_pose_time_;
    arm_.deadman = deadman_.State(now);
    return arm_;
  }

  // /diagnostics (rqt_runtime_monitor): OK while commands pass; WARN while
  // the arm is held at zero by choice (disabled, waiting, deadman
  // released); ERROR with the reason for a latched fault, no driver, a
  // stale joint state or refused commands.
  void Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double now = Steady();
    const oril_learning::ArmMeasurement arm = Measure(now);
    const double age = command_.CommandAge(now);
    std::vector<std::string> errors;
    if (guard_.fault() != ArmFault::kNone) errors.push_back(guard_.holding());
    if (!arm.driver_listening) {
      errors.push_back("driver not subscribed to " + velocity_pub_->topic());
    }
    if (!(arm.joint_state_age <= guard_.limits().joint_state_timeout)) {
      errors.push_back("joint state stale on " + joint_state_sub_.getTopic());
    }
    if (!fingers_.ServerConnected()) {
      errors.push_back("finger action server not connected on " +
                       fingers_.action());
    }
    if (now - refused_time_ <= kRefusalMemory) {
      errors.push_back("commands from " + refused_from_ + " refused (only " +
                       commander_ + " commands)");
    }
    if (!errors.empty()) {
      std::string text = errors[0];
      for (size_t i = 1; i < errors.size(); ++i) text += "; " + errors[i];
      status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, text);
    } else if (!guard_.holding().empty()) {
      status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                     guard_.holding() + ": sending zero velocity");
    } else {
      status.summary(diagnostic_msgs::DiagnosticStatus::OK,
                     "commands pass to the driver");
    }
    status.add("enabled", guard_.enabled() ? "true" : "false");
    status.add("fault", oril_learning::ToString(guard_.fault()));
    status.add("last fault", guard_.last_fault());
    status.add("commander", commander_.empty() ? "anyone" : commander_);
    status.add("command age [s]", std::isfinite(age) ? age : -1.0);
    status.add("commands refused (other publisher)", refused_);
    status.add("commands refused (invalid)", invalid_);
    status.add("clamped messages", clamped_);
    status.add("deadman", ToString(arm.deadman));
    status.add("driver subscribers", velocity_pub_->subscribers());
    status.add("joint state age [s]",
               std::isfinite(arm.joint_state_age) ? arm.joint_state_age : -1.0);
    status.add("messages sent", sent_.load());
    status.add("finger action server",
               fingers_.ServerConnected() ? "connected" : "not connected");
    status.add("finger goals sent", fingers_.goals_sent());
    status.add("finger goal status", fingers_.LatestState());
    status.add("finger positions known",
               command_.has_finger_positions() ? "true" : "false");
  }

  void OnTimer(const ros::SteadyTimerEvent&) {
    oril_learning::GuardDecision decision;
    const double now = Steady();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      decision = guard_.Step(command_.Latest(), command_.CommandAge(now),
                             Measure(now));
      if (decision.latched != ArmFault::kNone) OnLatched();
      clamped_ += decision.clamped;
      command_.AdvanceFingers(now, decision.passing);
      // Sent under the lock: a disable or a fault (which cancel every goal
      // under it) cannot fall between this decision and the goal.
      if (decision.passing) {
        if (const auto goal = command_.FingerGoal(now)) fingers_.Send(*goal);
      }
    }
    velocity_pub_->Publish(
        oril_learning::SerializeJointVelocity(decision.velocity));
    ++sent_;
  }

  oril_learning::JacoCommandOptions options_;
  std::mutex mutex_;  // everything below that callbacks share
  oril_learning::JacoDriverCommand command_;
  oril_learning::ArmGuard guard_;
  oril_learning::FingerActionClient fingers_;  // thread-safe on its own
  oril_learning::ArmMeasurement arm_;
  double joint_state_time_ = -kInf, tool_pose_time_ = -kInf;
  double tool_stamp_ = -kInf;
  DeadmanInput deadman_;
  std::string commander_;
  bool driver_services_ = true;
  uint64_t refused_ = 0, invalid_ = 0, clamped_ = 0;
  std::string refused_from_;
  double refused_time_ = -kInf;
  std::atomic<uint64_t> sent_{0};
  StopCaller stop_caller_;
  diagnostic_updater::Updater updater_;
  ros::SteadyTimer diagnostics_timer_;
  std::unique_ptr<RawPublisher> velocity_pub_;
  ros::ServiceClient start_client_, stop_client_;
  ros::Subscriber command_sub_, joint_state_sub_, tool_pose_sub_, deadman_sub_;
  ros::ServiceServer enable_srv_;
  ros::CallbackQueue timer_queue_;
  ros::AsyncSpinner timer_spinner_{1, &timer_queue_};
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
