// The policy node's safety layer: what turns a policy's raw action into the
// velocity command that is actually published. ROS-free. Every outcome is a
// command: the Jaco keeps moving on its buffered commands unless it is
// actively sent zero (as the kinova-ros driver documents), so a refusal is a
// zero command, never silence.
#ifndef ORIL_LEARNING_SAFETY_COMMAND_SAFETY_H_
#define ORIL_LEARNING_SAFETY_COMMAND_SAFETY_H_

#include <optional>
#include <string>
#include <vector>

namespace oril_learning {

// Why a command is zero (kNone: it is the filtered policy action).
enum class ZeroReason {
  kNone,
  kDisabled,         // the enable service switched the policy off
  kStale,            // an observation is older than the timeout
  kNoObservation,    // no complete observation yet
  kInferenceFailed,  // the policy threw
  kNonFinite,        // the action (or the observation) holds NaN or inf
  kRefused,          // the live topics do not match the policy's spec
};
std::string ToString(ZeroReason reason);

struct SafetyOptions {
  // Per joint, symmetric velocity limit [rad/s], > 0; empty = no limit of
  // its own (the policy's recorded range still applies).
  std::vector<double> max_velocity;
  // Recorded action range of the policy [rad/s] (PolicySpec action_low /
  // action_high); empty = none. Both must have the joint count.
  std::vector<double> action_low, action_high;
  // Largest change of any joint's command from one step to the next
  // [rad/s per step]; <= 0 = no limit. A zero command (a stop) is never
  // delayed by it; the ramp back up from zero is.
  double max_delta = 0.5;
  // Observations older than this give a zero command [s], > 0.
  double observation_timeout = 0.25;
};

// The deploy.yaml keys of SafetyOptions, each named once: visit(key, field)
// for every one (the recorded range is the artifact's, not a key). The
// policy node reads them as parameters, the in-process evaluator from the
// file.
template <typename Visit>
void VisitSafetyKeys(SafetyOptions& o, Visit&& visit) {
  visit("max_velocity", o.max_velocity);
  visit("max_delta", o.max_delta);
  visit("observation_timeout", o.observation_timeout);
}

// The per-joint range [rad/s] a command is clipped to: the intersection of
// [-max_velocity, max_velocity] and the recorded range (the tighter bound
// wins on each side). A range that would not contain zero is widened to
// reach zero, so stopping is always allowed.
struct VelocityRange {
  std::vector<double> low, high;
};
// Throws std::invalid_argument naming the option on wrong sizes or values.
VelocityRange CombinedRange(const SafetyOptions& options, size_t joints);

struct SafeCommand {
  std::vector<double> velocity;  // [rad/s], one per joint
  ZeroReason reason = ZeroReason::kNone;
  bool clipped = false;        // a velocity limit changed the action
  bool delta_limited = false;  // the per-step change limit changed it
};

class CommandSafety {
 public:
  // Throws std::invalid_argument naming the option on bad options.
  CommandSafety(const SafetyOptions& options, size_t joints);

  // The command of one control step. `action` [rad/s]: the policy's output,
  // or nullopt when there is none (`why` says why: inference failed, no
  // observation, refused). `observation_age` [s]: age of the oldest
  // observation entry used. Zero when disabled, stale, missing or
  // non-finite; otherwise clipped to the range, then limited in its change
  // from the last command returned.
  SafeCommand Filter(const std::optional<std::vector<float>>& action,
                     ZeroReason why, double observation_age, bool enabled);

  // The last command returned [rad/s] (zero before the first).
  const std::vector<double>& last() const { return last_; }
  const VelocityRange& range() const { return range_; }
  const SafetyOptions& options() const { return options_; }

 private:
  SafeCommand Zero(ZeroReason reason);

  SafetyOptions options_;
  VelocityRange range_;
  std::vector<double> last_;
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_SAFETY_COMMAND_SAFETY_H_
