#include "oril_learning/safety/arm_guard.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace oril_learning {

namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kAxes[] = {"x", "y", "z"};

std::string Fixed(double value, int digits = 3) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << value;
  return out.str();
}

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

std::string ToString(ArmFault fault) {
  switch (fault) {
    case ArmFault::kNone:
      return "none";
    case ArmFault::kStaleCommand:
      return "stale command";
    case ArmFault::kNonFiniteCommand:
      return "non-finite command";
    case ArmFault::kJointLimit:
      return "joint-position limit";
    case ArmFault::kWorkspace:
      return "workspace box";
    case ArmFault::kTable:
      return "table plane";
    case ArmFault::kDriverGone:
      return "driver not subscribed";
    case ArmFault::kJointStateStale:
      return "stale joint state";
    case ArmFault::kToolPoseStale:
      return "stale tool pose";
    case ArmFault::kDeadmanLost:
      return "deadman lost";
  }
  return "unknown";
}

ArmLimits::ArmLimits() {
  position_min.fill(-kInf);
  position_max.fill(kInf);
}

ArmGuard::ArmGuard(const ArmLimits& limits) : limits_(limits) {
  for (size_t j = 0; j < kJacoArmJoints; ++j) {
    const std::string joint = " of joint " + std::to_string(j + 1);
    Require(limits_.max_velocity_deg[j] > 0.0 &&
                std::isfinite(limits_.max_velocity_deg[j]),
            "max_velocity" + joint + " must be finite and > 0 [deg/s]");
    Require(!std::isnan(limits_.position_min[j]) &&
                !std::isnan(limits_.position_max[j]) &&
                limits_.position_min[j] < limits_.position_max[j],
            "position_min" + joint + " must be below position_max [rad]");
  }
  Require(limits_.lookahead >= 0.0 && std::isfinite(limits_.lookahead),
          "lookahead must be finite and >= 0 [s]");
  Require(limits_.command_timeout > 0.0 && limits_.joint_state_timeout > 0.0 &&
              limits_.tool_pose_timeout > 0.0,
          "command_timeout, joint_state_timeout and tool_pose_timeout must "
          "be > 0 [s]");
  Require(!std::isnan(limits_.table_z), "table_z must not be NaN [m]");
  if (limits_.workspace) {
    for (size_t a = 0; a < 3; ++a) {
      Require(std::isfinite(limits_.workspace_min[a]) &&
                  std::isfinite(limits_.workspace_max[a]) &&
                  limits_.workspace_min[a] < limits_.workspace_max[a],
              std::string("workspace min ") + kAxes[a] +
                  " must be finite and below max [m]");
    }
  }
}

void ArmGuard::Enable() {
  enabled_ = true;
  commanded_since_enable_ = false;
  fault_ = ArmFault::kNone;
  fault_detail_.clear();
  holding_ = "waiting for a command";
}

void ArmGuard::Disable() {
  enabled_ = false;
  fault_ = ArmFault::kNone;
  fault_detail_.clear();
  holding_ = "disabled";
}

bool ArmGuard::Fault(ArmFault fault, const std::string& detail) {
  if (!enabled_ || fault_ != ArmFault::kNone) return false;
  Latch(fault, detail);
  return true;
}

GuardDecision ArmGuard::Hold(const std::string& why) {
  holding_ = why;
  return GuardDecision{};
}

GuardDecision ArmGuard::Latch(ArmFault fault, const std::string& detail) {
  fault_ = fault;
  fault_detail_ = detail;
  last_fault_ = ToString(fault) + " (" + detail + ")";
  GuardDecision decision = Hold("fault: " + ToString(fault) + " (" + detail +
                                "); enable again to move");
  decision.latched = fault;
  return decision;
}

ArmFault ArmGuard::CrossedLimit(const JointVelocityDeg& velocity,
                                const ArmMeasurement& arm,
                                std::string* detail) const {
  const double t = limits_.lookahead;
  for (size_t j = 0; j < kJacoArmJoints; ++j) {
    const double v = velocity[j] / kDegPerRad;
    const double next = arm.joint_position[j] + v * t;
    const bool over = v > 0.0 && next > limits_.position_max[j];
    const bool under = v < 0.0 && next < limits_.position_min[j];
    if (over || under) {
      *detail =
          "joint " + std::to_string(j + 1) + " at " +
          Fixed(arm.joint_position[j]) + " rad would pass " +
          Fixed(over ? limits_.position_max[j] : limits_.position_min[j]) +
          " rad";
      return ArmFault::kJointLimit;
    }
  }
  // The tool moves as measured (its commanded Cartesian velocity needs the
  // arm's Jacobian): a step that keeps carrying it out is stopped.
  for (size_t a = 0; a < 3; ++a) {
    const double p = arm.tool_position[a];
    const double v = arm.tool_velocity[a];
    const double next = p + v * t;
    if (a == 2 && v < 0.0 && next < limits_.table_z) {
      *detail = "tool z " + Fixed(p) + " m would pass the table at " +
                Fixed(limits_.table_z) + " m";
      return ArmFault::kTable;
    }
    if (!limits_.workspace) continue;
    const bool over = v > 0.0 && next > limits_.workspace_max[a];
    const bool under = v < 0.0 && next < limits_.workspace_min[a];
    if (over || under) {
      *detail =
          std::string("tool ") + kAxes[a] + " " + Fixed(p) + " m would pass " +
          Fixed(over ? limits_.workspace_max[a] : limits_.workspace_min[a]) +
          " m";
      return ArmFault::kWorkspace;
    }
  }
  return ArmFault::kNone;
}

GuardDecision ArmGuard::Step(const std::optional<JointVelocityDeg>& command,
                             double command_age, const ArmMeasurement& arm) {
  if (!enabled_) return Hold("disabled");
  if (fault_ != ArmFault::kNone) return Hold(holding_);
  if (!arm.driver_listening) {
    return Latch(ArmFault::kDriverGone, "no subscriber on in/joint_velocity");
  }
  if (!(arm.joint_state_age <= limits_.joint_state_timeout)) {
    return Latch(ArmFault::kJointStateStale,
                 std::isfinite(arm.joint_state_age)
                     ? "last one " + Fixed(arm.joint_state_age, 2) + " s ago"
                     : "none received");
  }
  const bool cartesian = limits_.workspace || std::isfinite(limits_.table_z);
  if (cartesian && !(arm.tool_pose_age <= limits_.tool_pose_timeout)) {
    return Latch(ArmFault::kToolPoseStale,
                 std::isfinite(arm.tool_pose_age)
                     ? "last one " + Fixed(arm.tool_pose_age, 2) + " s ago"
                     : "none received");
  }
  if (arm.deadman == Deadman::kLost) {
    return Latch(ArmFault::kDeadmanLost, "its input stopped");
  }
  const bool fresh = command && command_age <= limits_.command_timeout;
  if (!fresh) {
    if (commanded_since_enable_) {
      return Latch(ArmFault::kStaleCommand,
                   "none for " + Fixed(command_age, 2) + " s");
    }
    return Hold("waiting for a command");
  }
  commanded_since_enable_ = true;
  if (arm.deadman == Deadman::kReleased) return Hold("deadman released");
  GuardDecision decision;
  for (size_t j = 0; j < kJacoArmJoints; ++j) {
    const double v = (*command)[j];
    if (!std::isfinite(v)) {
      return Latch(ArmFault::kNonFiniteCommand,
                   "joint " + std::to_string(j + 1));
    }
    const double limit = limits_.max_velocity_deg[j];
    const double clamped = std::clamp(v, -limit, limit);
    decision.clamped |= clamped != v;
    decision.velocity[j] = static_cast<float>(clamped);
  }
  std::string detail;
  const ArmFault crossed = CrossedLimit(decision.velocity, arm, &detail);
  if (crossed != ArmFault::kNone) return Latch(crossed, detail);
  decision.passing = true;
  holding_.clear();
  return decision;
}

}  // namespace oril_learning
