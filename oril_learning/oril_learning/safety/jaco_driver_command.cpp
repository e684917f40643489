#include "oril_learning/safety/jaco_driver_command.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>

namespace oril_learning {

const char kJointVelocityDefinition[] =
    "float32 joint1\nfloat32 joint2\nfloat32 joint3\nfloat32 joint4\n"
    "float32 joint5\nfloat32 joint6\nfloat32 joint7\n";

namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
constexpr size_t kArmJoints = 6;
constexpr size_t kFingers = 3;

void CheckNames(const std::vector<std::string>& names, size_t count,
                const std::string& what) {
  if (names.size() != count) {
    throw std::invalid_argument(what + ": " + std::to_string(count) +
                                " joint names expected, got " +
                                std::to_string(names.size()));
  }
}

template <typename T>
void Append(std::vector<uint8_t>* out, T value) {
  uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // ROS 1 is little-endian
  out->insert(out->end(), bytes, bytes + sizeof(T));
}

}  // namespace

JacoDriverCommand::JacoDriverCommand(const JacoCommandOptions& options)
    : options_(options), arm_(kArmJoints, 0.0), finger_(kFingers, 0.0) {
  CheckNames(options_.arm_joints, kArmJoints, "arm_joints");
  CheckNames(options_.finger_joints, kFingers, "finger_joints");
  std::set<std::string> unique(options_.arm_joints.begin(),
                               options_.arm_joints.end());
  unique.insert(options_.finger_joints.begin(), options_.finger_joints.end());
  if (unique.size() != kArmJoints + kFingers || unique.count("")) {
    throw std::invalid_argument("joint names must be distinct and non-empty");
  }
  if (!(options_.command_timeout > 0.0) ||
      !(options_.finger_rad_per_turn > 0.0) ||
      !(options_.finger_max_turns > 0.0) ||
      !(options_.finger_goal_period > 0.0) ||
      !(options_.finger_goal_min_change >= 0.0)) {
    throw std::invalid_argument(
        "command_timeout, finger_rad_per_turn, finger_max_turns and "
        "finger_goal_period must be > 0, finger_goal_min_change >= 0");
  }
}

std::string JacoDriverCommand::SetCommand(const std::vector<std::string>& names,
                                          const std::vector<double>& velocity,
                                          double now, bool* non_finite) {
  if (non_finite) *non_finite = false;
  if (names.size() != velocity.size()) {
    return std::to_string(names.size()) + " names but " +
           std::to_string(velocity.size()) + " velocities";
  }
  const auto find = [&](const std::string& joint, double* out) {
    const auto it = std::find(names.begin(), names.end(), joint);
    if (it == names.end()) return "no joint '" + joint + "'";
    const double v = velocity[static_cast<size_t>(it - names.begin())];
    if (!std::isfinite(v)) {
      if (non_finite) *non_finite = true;
      return "a non-finite velocity for '" + joint + "'";
    }
    *out = v;
    return std::string();
  };
  std::vector<double> arm(kArmJoints), finger(kFingers);
  for (size_t i = 0; i < kArmJoints; ++i) {
    const std::string problem = find(options_.arm_joints[i], &arm[i]);
    if (!problem.empty()) return problem;
  }
  for (size_t i = 0; i < kFingers; ++i) {
    const std::string problem = find(options_.finger_joints[i], &finger[i]);
    if (!problem.empty()) return problem;
  }
  arm_ = arm;
  finger_ = finger;
  command_time_ = now;
  return "";
}

void JacoDriverCommand::SetFingerPositions(
    const std::array<double, 3>& radians) {
  FingerTurns turns{};
  for (size_t i = 0; i < kFingers; ++i) {
    if (!std::isfinite(radians[i])) return;
    turns[i] =
        static_cast<float>(std::clamp(radians[i] / options_.finger_rad_per_turn,
                                      0.0, options_.finger_max_turns));
  }
  finger_measured_ = turns;
  if (finger_target_) return;  // the target moves by commands from here on
  finger_target_ = turns;
  finger_sent_ = turns;  // where the fingers are: no goal needed yet
}

void JacoDriverCommand::ForgetCommand() {
  command_time_.reset();
  std::fill(arm_.begin(), arm_.end(), 0.0);
  std::fill(finger_.begin(), finger_.end(), 0.0);
}

double JacoDriverCommand::CommandAge(double now) const {
  return command_time_ ? now - *command_time_
                       : std::numeric_limits<double>::infinity();
}

JointVelocityDeg JacoDriverCommand::Tick(double now, bool enabled) {
  const bool fresh = enabled && CommandAge(now) <= options_.command_timeout;
  AdvanceFingers(now, fresh);
  if (!fresh) return JointVelocityDeg{};
  return *Latest();
}

std::optional<JointVelocityDeg> JacoDriverCommand::Latest() const {
  if (!command_time_) return std::nullopt;
  JointVelocityDeg out{};
  for (size_t i = 0; i < kArmJoints; ++i) {
    out[i] = static_cast<float>(arm_[i] * kDegPerRad);
  }
  return out;
}

void JacoDriverCommand::AdvanceFingers(double now, bool moving) {
  const double dt =
      last_finger_time_ ? std::max(0.0, now - *last_finger_time_) : 0.0;
  last_finger_time_ = now;
  if (!moving || !finger_target_) return;
  // Fingers told to hold: the target becomes where they are, so that a
  // target run ahead of fingers stopped by an object (or the driver) does
  // not decide where the next motion starts. The last goal stays active.
  if (finger_measured_ && std::all_of(finger_.begin(), finger_.end(),
                                      [](double v) { return v == 0.0; })) {
    finger_target_ = finger_measured_;
    finger_sent_ = finger_measured_;
    return;
  }
  for (size_t i = 0; i < kFingers; ++i) {
    const double turns =
        (*finger_target_)[i] + finger_[i] * dt / options_.finger_rad_per_turn;
    (*finger_target_)[i] =
        static_cast<float>(std::clamp(turns, 0.0, options_.finger_max_turns));
  }
}

void JacoDriverCommand::ResyncFingers() {
  finger_target_.reset();
  finger_sent_.reset();
}

std::optional<FingerTurns> JacoDriverCommand::FingerGoal(double now) {
  if (!finger_target_) return std::nullopt;
  if (finger_sent_time_ &&
      now - *finger_sent_time_ < options_.finger_goal_period) {
    return std::nullopt;
  }
  double moved = 0.0;
  bool at_bound = false;  // fully open or closed: send it even if close
  for (size_t i = 0; i < kFingers; ++i) {
    const double target = (*finger_target_)[i];
    const double change = std::abs(target - (*finger_sent_)[i]);
    moved = std::max(moved, change);
    at_bound |=
        change > 0.0 && (target == 0.0 || target == options_.finger_max_turns);
  }
  if (moved == 0.0 || (moved < options_.finger_goal_min_change && !at_bound)) {
    return std::nullopt;
  }
  finger_sent_ = finger_target_;
  finger_sent_time_ = now;
  return finger_target_;
}

std::vector<uint8_t> SerializeJointVelocity(const JointVelocityDeg& v) {
  std::vector<uint8_t> out;
  for (const float value : v) Append<float>(&out, value);
  return out;
}

}  // namespace oril_learning
