// A stand-in for the kinova-ros driver of a j2n6s300, for tests of what
// drives it (the bridge, the episode tools): its topics, its in/stop,
// in/start and in/home_arm services and its finger action (actionlib's
// server), with the driver's names, types and units. Finger goals succeed
// at once. It moves nothing physical:
// joints integrate the commanded deg/s (ignored after in/stop until
// in/start, as the driver does), fingers jump to their goals, the tool pose
// is whatever the test sets.
#ifndef ORIL_LEARNING_TEST_KINOVA_STAND_IN_H_
#define ORIL_LEARNING_TEST_KINOVA_STAND_IN_H_

#include <actionlib/server/action_server.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <array>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "oril_msgs/kinova_finger_action.h"

namespace oril_learning {

class KinovaStandIn {
 public:
  struct Velocity {
    double wall;             // steady clock [s] when received
    std::vector<float> deg;  // joint1..joint7 [deg/s]
  };
  struct Calls {
    int stop = 0, start = 0, home = 0, cancel = 0;
    int homed = 0;  // in/home_arm calls that moved (not while stopped)
  };

  // `driver`: the driver's namespace, e.g. "j2n6s300_driver";
  // `state_rate`: out/joint_state and out/tool_pose [Hz]. Its callbacks run
  // on a thread of its own, joined before anything else is destroyed.
  KinovaStandIn(ros::NodeHandle& nh, const std::string& driver,
                double state_rate = 50.0);
  KinovaStandIn(const KinovaStandIn&) = delete;
  KinovaStandIn& operator=(const KinovaStandIn&) = delete;

  std::vector<Velocity> velocities() const;
  std::vector<std::string> velocity_types() const;  // "type md5"
  std::vector<std::array<float, 3>> finger_goals() const;
  std::vector<std::string> finger_goal_types() const;
  Calls calls() const;
  bool stopped() const;  // after in/stop, before in/start

  // [rad], joints 1..6; finger positions in turns.
  void SetJointPositions(const std::array<double, 6>& radians);
  std::array<double, 6> joint_positions() const;
  void SetFingerTurns(const std::array<double, 3>& turns);
  void SetToolPosition(const std::array<double, 3>& metres);
  // false: out/joint_state and out/tool_pose stop (a hung driver).
  void SetPublishing(bool on);

  static const std::array<double, 6> kHome;  // the j2n6s300's home [rad]

 private:
  using FingerServer =
      actionlib::ActionServer<oril_msgs::kinova::SetFingersPositionAction>;
  void OnTimer(const ros::SteadyTimerEvent&);

  ros::CallbackQueue queue_;
  mutable std::mutex mutex_;
  std::string prefix_ = "j2n6s300";
  std::vector<Velocity> velocities_;
  std::vector<std::string> velocity_types_, goal_types_;
  std::vector<std::array<float, 3>> goals_;
  Calls calls_;
  bool stopped_ = false, publishing_ = true;
  std::array<double, 6> joints_;
  std::array<double, 3> finger_turns_{0, 0, 0}, tool_{0.2, -0.3, 0.4};
  double last_velocity_wall_ = -1.0;
  std::vector<ros::Subscriber> subs_;
  std::vector<ros::ServiceServer> services_;
  ros::Publisher joint_state_pub_, tool_pose_pub_;
  std::unique_ptr<FingerServer> finger_server_;
  ros::SteadyTimer timer_;
  ros::AsyncSpinner spinner_{1, &queue_};  // last: stopped first
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_TEST_KINOVA_STAND_IN_H_
