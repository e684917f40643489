#include "oril_learning/safety/command_safety.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace oril_learning {

std::string ToString(ZeroReason reason) {
  switch (reason) {
    case ZeroReason::kNone:
      return "none";
    case ZeroReason::kDisabled:
      return "disabled";
    case ZeroReason::kStale:
      return "stale observation";
    case ZeroReason::kNoObservation:
      return "no complete observation";
    case ZeroReason::kInferenceFailed:
      return "inference failed";
    case ZeroReason::kNonFinite:
      return "non-finite observation or action";
    case ZeroReason::kRefused:
      return "refused: spec mismatch";
  }
  return "unknown";
}

namespace {

void CheckSize(const std::vector<double>& values, size_t joints,
               const std::string& name) {
  if (!values.empty() && values.size() != joints) {
    throw std::invalid_argument(name + " has " + std::to_string(values.size()) +
                                " entries, expected one per joint (" +
                                std::to_string(joints) + ")");
  }
}

}  // namespace

VelocityRange CombinedRange(const SafetyOptions& options, size_t joints) {
  CheckSize(options.max_velocity, joints, "max_velocity");
  CheckSize(options.action_low, joints, "action_low");
  CheckSize(options.action_high, joints, "action_high");
  if (options.action_low.empty() != options.action_high.empty()) {
    throw std::invalid_argument(
        "action_low and action_high: give both or none");
  }
  VelocityRange range;
  range.low.assign(joints, -HUGE_VAL);
  range.high.assign(joints, HUGE_VAL);
  for (size_t i = 0; i < joints; ++i) {
    if (!options.max_velocity.empty()) {
      const double v = options.max_velocity[i];
      if (!(v > 0.0) || !std::isfinite(v)) {
        throw std::invalid_argument("max_velocity[" + std::to_string(i) +
                                    "] must be finite and > 0 [rad/s], got " +
                                    std::to_string(v));
      }
      range.low[i] = -v;
      range.high[i] = v;
    }
    if (!options.action_low.empty()) {
      range.low[i] = std::max(range.low[i], options.action_low[i]);
      range.high[i] = std::min(range.high[i], options.action_high[i]);
    }
    // Stopping is always allowed.
    range.low[i] = std::min(range.low[i], 0.0);
    range.high[i] = std::max(range.high[i], 0.0);
  }
  return range;
}

CommandSafety::CommandSafety(const SafetyOptions& options, size_t joints)
    : options_(options),
      range_(CombinedRange(options, joints)),
      last_(joints, 0.0) {
  if (!(options.observation_timeout > 0.0)) {
    throw std::invalid_argument("observation_timeout must be > 0 [s], got " +
                                std::to_string(options.observation_timeout));
  }
  if (std::isnan(options.max_delta)) {
    throw std::invalid_argument("max_delta must be a number [rad/s per step]");
  }
}

SafeCommand CommandSafety::Zero(ZeroReason reason) {
  SafeCommand command;
  command.velocity.assign(last_.size(), 0.0);
  command.reason = reason;
  last_ = command.velocity;
  return command;
}

SafeCommand CommandSafety::Filter(
    const std::optional<std::vector<float>>& action, ZeroReason why,
    double observation_age, bool enabled) {
  if (!enabled) return Zero(ZeroReason::kDisabled);
  if (!action) {
    return Zero(why == ZeroReason::kNone ? ZeroReason::kInferenceFailed : why);
  }
  if (!(observation_age <= options_.observation_timeout)) {  // NaN is stale
    return Zero(ZeroReason::kStale);
  }
  if (action->size() != last_.size()) return Zero(ZeroReason::kInferenceFailed);
  for (const float value : *action) {
    if (!std::isfinite(value)) return Zero(ZeroReason::kNonFinite);
  }
  SafeCommand command;
  command.velocity.resize(last_.size());
  for (size_t i = 0; i < last_.size(); ++i) {
    const double wanted = (*action)[i];
    double v = std::clamp(wanted, range_.low[i], range_.high[i]);
    command.clipped = command.clipped || v != wanted;
    if (options_.max_delta > 0.0) {
      const double limited = std::clamp(v, last_[i] - options_.max_delta,
                                        last_[i] + options_.max_delta);
      command.delta_limited = command.delta_limited || limited != v;
      v = limited;
    }
    command.velocity[i] = v;
  }
  last_ = command.velocity;
  return command;
}

}  // namespace oril_learning
