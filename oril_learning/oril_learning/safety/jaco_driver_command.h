// What the kinova-ros driver of a Jaco 2 is sent, made from the policy's
// velocity commands. ROS-free. The driver takes joint velocities in deg/s
// (joint1..joint7; the j2n6s300 has 6 arm joints, joint7 stays 0) that must
// be re-sent at 100 Hz, and moves the fingers only through finger-position
// goals (turns, 0 = open). The arm keeps moving on buffered commands unless
// it is actively sent zeros, so staleness and disable give zeros, never
// silence. kinova_msgs is not in Debian: the joint velocity's wire format,
// md5sum and definition live here, so the node can publish the driver's
// exact type without the package (the finger action's types are in
// oril_msgs/kinova_finger_action.h).
#ifndef ORIL_LEARNING_SAFETY_JACO_DRIVER_COMMAND_H_
#define ORIL_LEARNING_SAFETY_JACO_DRIVER_COMMAND_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace oril_learning {

// kinova_msgs/JointVelocity: float32 joint1..joint7 [deg/s].
constexpr char kJointVelocityType[] = "kinova_msgs/JointVelocity";
constexpr char kJointVelocityMd5[] = "bf16c4e5154848a0767d1aaab0a4796b";
extern const char kJointVelocityDefinition[];

using JointVelocityDeg = std::array<float, 7>;  // joint1..joint7 [deg/s]
using FingerTurns = std::array<float, 3>;       // finger1..finger3 [turns]

struct JacoCommandOptions {
  // The policy's joint names, in the driver's order: 6 arm joints, then
  // the 3 fingers (j2n6s300_joint_1.._6, j2n6s300_joint_finger_1.._3).
  std::vector<std::string> arm_joints;
  std::vector<std::string> finger_joints;
  // A policy command older than this gives zeros [s] (> 0).
  double command_timeout = 0.15;
  // Finger angle [rad] per turn: the driver reports turns x 1.4 / 6400.
  double finger_rad_per_turn = 1.4 / 6400.0;
  double finger_max_turns = 6400.0;  // closed
  // A new finger goal only when the target moved at least this much
  // [turns], and at most one per `finger_goal_period` [s].
  double finger_goal_min_change = 50.0;
  double finger_goal_period = 0.1;
};

// Builds the driver's commands. Times are any monotonic clock [s].
class JacoDriverCommand {
 public:
  // Throws std::invalid_argument on empty or duplicate joint names or
  // non-positive timeout / scale / range / period.
  explicit JacoDriverCommand(const JacoCommandOptions& options);

  // A policy command (names and velocities [rad/s]). Returns an empty
  // string when taken, else why it was refused (names missing, a size
  // mismatch, a non-finite value); a refused command counts as none.
  // `non_finite`, when given: set to whether it was refused for a NaN or
  // inf (a fault for the bridge, unlike a malformed message).
  std::string SetCommand(const std::vector<std::string>& names,
                         const std::vector<double>& velocity, double now,
                         bool* non_finite = nullptr);
  // The fingers' measured positions [rad] (the driver's joint_state):
  // where finger goals start from, and where the target is re-synced to
  // while the fingers are told to hold (zero finger velocity). Until the
  // first no goal is sent.
  void SetFingerPositions(const std::array<double, 3>& radians);

  // The joint velocity to send now: the latest command in deg/s while it
  // is fresh and `enabled`, else zeros. Advances the finger target by the
  // finger velocities over the time since the previous call.
  JointVelocityDeg Tick(double now, bool enabled);
  // The latest command in deg/s however old (nullopt before the first).
  std::optional<JointVelocityDeg> Latest() const;
  // Moves the finger target by the finger velocities over the time since
  // the previous call, when `moving` (Tick calls it).
  void AdvanceFingers(double now, bool moving);
  // Forget the latest command (on enable: only a command received after it
  // moves the arm, never one sent while it was disabled).
  void ForgetCommand();
  // Forget the finger target: the next measured finger positions become
  // it (after a stop, so that a goal never starts from a stale target).
  void ResyncFingers();
  // A finger goal to send now, if the target moved enough since the last.
  std::optional<FingerTurns> FingerGoal(double now);

  // Seconds since the latest command; +inf before the first.
  double CommandAge(double now) const;
  bool has_finger_positions() const { return finger_target_.has_value(); }

 private:
  JacoCommandOptions options_;
  std::vector<double> arm_;     // [rad/s]
  std::vector<double> finger_;  // [rad/s]
  std::optional<double> command_time_;
  std::optional<double> last_finger_time_;
  std::optional<FingerTurns> finger_target_, finger_measured_;
  std::optional<FingerTurns> finger_sent_;
  std::optional<double> finger_sent_time_;
};

// The joint velocity serialised (ROS 1 wire format, little-endian), for
// publishing by type name, md5sum and definition.
std::vector<uint8_t> SerializeJointVelocity(const JointVelocityDeg& v);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_SAFETY_JACO_DRIVER_COMMAND_H_
