#include "kinova_stand_in.h"

#include <actionlib_msgs/GoalID.h>
#include <geometry_msgs/PoseStamped.h>
#include <sensor_msgs/JointState.h>
#include <topic_tools/shape_shifter.h>

#include <chrono>
#include <cstring>

#include "oril_msgs/kinova_services.h"

namespace oril_learning {

namespace {

constexpr double kRadPerTurn = 1.4 / 6400.0;
constexpr double kRadPerDeg = M_PI / 180.0;

double Wall() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::vector<uint8_t> Bytes(const topic_tools::ShapeShifter& m) {
  std::vector<uint8_t> bytes(m.size());
  ros::serialization::OStream stream(bytes.data(), bytes.size());
  m.write(stream);
  return bytes;
}

}  // namespace

// kinova-ros's home of a j2n6s300 (about 275, 175, 78, 243, 83, 75 deg).
const std::array<double, 6> KinovaStandIn::kHome = {4.80, 3.05, 1.36,
                                                    4.24, 1.45, 1.31};

KinovaStandIn::KinovaStandIn(ros::NodeHandle& parent, const std::string& driver,
                             double state_rate)
    : joints_(kHome) {
  ros::NodeHandle nh(parent);
  nh.setCallbackQueue(&queue_);
  subs_.push_back(nh.subscribe<topic_tools::ShapeShifter>(
      driver + "/in/joint_velocity", 1000,
      [this](const topic_tools::ShapeShifter::ConstPtr& m) {
        const std::vector<uint8_t> bytes = Bytes(*m);
        const double now = Wall();
        std::lock_guard<std::mutex> lock(mutex_);
        velocity_types_.push_back(m->getDataType() + " " + m->getMD5Sum());
        if (bytes.size() != 7 * sizeof(float)) return;
        std::vector<float> deg(7);
        std::memcpy(deg.data(), bytes.data(), bytes.size());
        velocities_.push_back({now, deg});
        // Moves for the time since the previous message (at most 0.1 s:
        // the driver's buffer runs dry), unless stopped.
        if (last_velocity_wall_ > 0.0 && !stopped_) {
          const double dt = std::min(0.1, now - last_velocity_wall_);
          for (size_t j = 0; j < 6; ++j) joints_[j] += deg[j] * kRadPerDeg * dt;
        }
        last_velocity_wall_ = now;
      }));
  const std::string fingers = driver + "/fingers_action/finger_positions";
  // The goals' wire type, as a driver built from kinova_msgs sees it.
  subs_.push_back(nh.subscribe<topic_tools::ShapeShifter>(
      fingers + "/goal", 100,
      [this](const topic_tools::ShapeShifter::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        goal_types_.push_back(m->getDataType() + " " + m->getMD5Sum());
      }));
  // Every cancel message, also those that find no goal still running.
  subs_.push_back(nh.subscribe<actionlib_msgs::GoalID>(
      fingers + "/cancel", 100,
      [this](const actionlib_msgs::GoalID::ConstPtr&) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++calls_.cancel;
      }));
  services_.push_back(nh.advertiseService<oril_msgs::kinova::Stop::Request,
                                          oril_msgs::kinova::Stop::Response>(
      driver + "/in/stop", [this](oril_msgs::kinova::Stop::Request&,
                                  oril_msgs::kinova::Stop::Response& res) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++calls_.stop;
        stopped_ = true;
        res.result = "Arm stopped";
        return true;
      }));
  services_.push_back(nh.advertiseService<oril_msgs::kinova::Start::Request,
                                          oril_msgs::kinova::Start::Response>(
      driver + "/in/start", [this](oril_msgs::kinova::Start::Request&,
                                   oril_msgs::kinova::Start::Response& res) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++calls_.start;
        stopped_ = false;
        res.result = "Arm started";
        return true;
      }));
  services_.push_back(nh.advertiseService<oril_msgs::kinova::HomeArm::Request,
                                          oril_msgs::kinova::HomeArm::Response>(
      driver + "/in/home_arm",
      [this](oril_msgs::kinova::HomeArm::Request&,
             oril_msgs::kinova::HomeArm::Response& res) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++calls_.home;
        // As the driver's motion calls: nothing moves while stopped.
        if (stopped_) {
          res.result = "arm stopped: not homed";
          return true;
        }
        ++calls_.homed;
        joints_ = kHome;
        res.result = "KINOVA ARM HAS BEEN RETURNED HOME";
        return true;
      }));
  joint_state_pub_ =
      nh.advertise<sensor_msgs::JointState>(driver + "/out/joint_state", 10);
  tool_pose_pub_ =
      nh.advertise<geometry_msgs::PoseStamped>(driver + "/out/tool_pose", 10);
  // The driver's finger action is a SimpleActionServer that moves the
  // fingers and succeeds; here they jump to the goal at once (rejected
  // while stopped).
  finger_server_ = std::make_unique<FingerServer>(
      nh, fingers,
      [this](FingerServer::GoalHandle goal) {
        const auto& f = goal.getGoal()->fingers;
        const std::array<float, 3> turns = {f.finger1, f.finger2, f.finger3};
        bool stopped = false;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          goals_.push_back(turns);
          stopped = stopped_;
          if (!stopped) {
            for (size_t i = 0; i < 3; ++i) finger_turns_[i] = turns[i];
          }
        }
        if (stopped) {
          goal.setRejected(FingerServer::Result(), "arm stopped");
          return;
        }
        goal.setAccepted();
        FingerServer::Result result;
        result.fingers = goal.getGoal()->fingers;
        goal.setSucceeded(result);
      },
      [](FingerServer::GoalHandle goal) { goal.setCanceled(); }, false);
  finger_server_->start();
  timer_ = nh.createSteadyTimer(ros::WallDuration(1.0 / state_rate),
                                &KinovaStandIn::OnTimer, this);
  spinner_.start();
}

void KinovaStandIn::OnTimer(const ros::SteadyTimerEvent&) {
  sensor_msgs::JointState state;
  geometry_msgs::PoseStamped tool;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!publishing_) return;
    state.header.stamp = ros::Time::now();
    for (int i = 1; i <= 6; ++i) {
      state.name.push_back(prefix_ + "_joint_" + std::to_string(i));
      state.position.push_back(joints_[static_cast<size_t>(i - 1)]);
    }
    for (int i = 1; i <= 3; ++i) {
      state.name.push_back(prefix_ + "_joint_finger_" + std::to_string(i));
      state.position.push_back(finger_turns_[static_cast<size_t>(i - 1)] *
                               kRadPerTurn);
    }
    state.velocity.assign(9, 0.0);  // the driver sends 0
    state.effort.assign(9, 0.0);
    tool.header.stamp = state.header.stamp;
    tool.header.frame_id = prefix_ + "_link_base";
    tool.pose.position.x = tool_[0];
    tool.pose.position.y = tool_[1];
    tool.pose.position.z = tool_[2];
    tool.pose.orientation.w = 1.0;
  }
  joint_state_pub_.publish(state);
  tool_pose_pub_.publish(tool);
}

std::vector<KinovaStandIn::Velocity> KinovaStandIn::velocities() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return velocities_;
}
std::vector<std::string> KinovaStandIn::velocity_types() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return velocity_types_;
}
std::vector<std::array<float, 3>> KinovaStandIn::finger_goals() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return goals_;
}
std::vector<std::string> KinovaStandIn::finger_goal_types() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return goal_types_;
}
KinovaStandIn::Calls KinovaStandIn::calls() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return calls_;
}
bool KinovaStandIn::stopped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stopped_;
}
void KinovaStandIn::SetJointPositions(const std::array<double, 6>& radians) {
  std::lock_guard<std::mutex> lock(mutex_);
  joints_ = radians;
}
std::array<double, 6> KinovaStandIn::joint_positions() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return joints_;
}
void KinovaStandIn::SetFingerTurns(const std::array<double, 3>& turns) {
  std::lock_guard<std::mutex> lock(mutex_);
  finger_turns_ = turns;
}
void KinovaStandIn::SetToolPosition(const std::array<double, 3>& metres) {
  std::lock_guard<std::mutex> lock(mutex_);
  tool_ = metres;
}
void KinovaStandIn::SetPublishing(bool on) {
  std::lock_guard<std::mutex> lock(mutex_);
  publishing_ = on;
}

}  // namespace oril_learning
