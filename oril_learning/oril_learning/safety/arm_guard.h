// The last gate between a policy and a real arm: whether the Jaco driver
// bridge may pass a command now, and what it passes. ROS-free.
//
// Motion needs an explicit Enable(). Any fault (a stale command, joint state
// or tool pose, a non-finite command, a step that would leave the joint or
// Cartesian limits, the driver not listening, a lost deadman) latches: zeros
// until the next Enable(). Releasing a configured deadman is not a fault: it
// gives zeros while released (hold to run). Magnitudes are clamped per joint
// whatever reaches the bridge.
#ifndef ORIL_LEARNING_SAFETY_ARM_GUARD_H_
#define ORIL_LEARNING_SAFETY_ARM_GUARD_H_

#include <array>
#include <limits>
#include <optional>
#include <string>

#include "oril_learning/safety/jaco_driver_command.h"

namespace oril_learning {

enum class ArmFault {
  kNone,
  kStaleCommand,      // the commander went quiet after commanding
  kNonFiniteCommand,  // NaN or inf in a command
  kJointLimit,        // the step would leave a joint-position limit
  kWorkspace,         // the step would leave the tool's workspace box
  kTable,             // the step would take the tool below the table plane
  kDriverGone,        // nobody subscribes to the driver's velocity topic
  kJointStateStale,   // the driver's joint state stopped
  kToolPoseStale,     // the driver's tool pose stopped (workspace checks)
  kDeadmanLost,       // the deadman's joystick or heartbeat stopped
};
std::string ToString(ArmFault fault);

constexpr size_t kJacoArmJoints = 6;
using ArmJoints = std::array<double, kJacoArmJoints>;
using Point3 = std::array<double, 3>;

struct ArmLimits {
  // |velocity| per arm joint [deg/s], > 0: larger commands are clamped.
  // The kinova-ros driver's own defaults.
  ArmJoints max_velocity_deg = {10, 10, 10, 20, 20, 20};
  // Joint-position limits [rad]; -inf / +inf = none (continuous joint).
  ArmJoints position_min, position_max;
  // A command is judged by where it would take the arm in this time [s]:
  // at least one period of the driver's joint state and tool pose.
  double lookahead = 0.2;
  // Tool position in the driver's base frame [m]; the box is off while
  // `workspace` is false. `table_z`: the tool stays above it [m].
  bool workspace = false;
  Point3 workspace_min{}, workspace_max{};
  double table_z = -std::numeric_limits<double>::infinity();
  // Inputs older than this are a fault [s], > 0.
  double command_timeout = 0.15;
  double joint_state_timeout = 0.5;
  double tool_pose_timeout = 0.5;

  ArmLimits();
};

enum class Deadman {
  kNotConfigured,
  kHeld,
  kReleased,  // zeros while released; not a fault
  kLost,      // its input stopped: a fault
};

// What is measured at a tick. Ages are [s], +inf when never received.
struct ArmMeasurement {
  bool driver_listening = false;
  double joint_state_age = std::numeric_limits<double>::infinity();
  ArmJoints joint_position{};  // [rad]
  double tool_pose_age = std::numeric_limits<double>::infinity();
  Point3 tool_position{};  // [m]
  Point3 tool_velocity{};  // [m/s], from the last two tool poses
  Deadman deadman = Deadman::kNotConfigured;
};

struct GuardDecision {
  JointVelocityDeg velocity{};  // zeros unless `passing`
  bool passing = false;
  bool clamped = false;                // a magnitude limit changed it
  ArmFault latched = ArmFault::kNone;  // the fault that latched at this tick
};

class ArmGuard {
 public:
  // Throws std::invalid_argument naming the limit on a bad value.
  explicit ArmGuard(const ArmLimits& limits);

  // Clears a latched fault; motion once a fresh command arrives.
  void Enable();
  // Holds at zero; a latched fault is cleared too (last_fault() keeps it).
  void Disable();
  // A fault seen outside a tick (a non-finite command): latches now if
  // enabled. Returns true when it latched.
  bool Fault(ArmFault fault, const std::string& detail);

  // The velocity to send at `now`. `command`: the latest command [deg/s]
  // and its age [s] (nullopt before the first).
  GuardDecision Step(const std::optional<JointVelocityDeg>& command,
                     double command_age, const ArmMeasurement& arm);

  bool enabled() const { return enabled_; }
  ArmFault fault() const { return fault_; }
  const std::string& fault_detail() const { return fault_detail_; }
  // The most recent fault that latched, with its detail ("" = none yet).
  const std::string& last_fault() const { return last_fault_; }
  // Why the output is zero now, "" while passing: disabled, a fault,
  // waiting for a command, deadman released.
  const std::string& holding() const { return holding_; }
  const ArmLimits& limits() const { return limits_; }

 private:
  GuardDecision Hold(const std::string& why);
  GuardDecision Latch(ArmFault fault, const std::string& detail);
  // The first limit the step would cross, with its detail.
  ArmFault CrossedLimit(const JointVelocityDeg& velocity,
                        const ArmMeasurement& arm, std::string* detail) const;

  ArmLimits limits_;
  bool enabled_ = false;
  bool commanded_since_enable_ = false;
  ArmFault fault_ = ArmFault::kNone;
  std::string fault_detail_, last_fault_;
  std::string holding_ = "disabled";
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_SAFETY_ARM_GUARD_H_
