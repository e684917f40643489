#include "oril_learning/deploy/policy_runner.h"

#include <c10/core/GradMode.h>
#include <geometry_msgs/PoseArray.h>
#include <std_msgs/Float32MultiArray.h>
#include <std_msgs/Float64MultiArray.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "oril_learning/ros/msg_conversion.h"

namespace oril_learning {
namespace {

constexpr size_t kLatencyWindow = 200;  // samples for p50/p99 [steps]
// Timer mode: older joint_states tried when the newest cannot be assembled
// yet (its image or poses still in flight) [messages].
constexpr int kTimerSearchDepth = 5;
constexpr char kTfTopic[] = "/tf";

}  // namespace

Trigger ParseTrigger(const std::string& name) {
  if (name == "timer") return Trigger::kTimer;
  if (name == "observation") return Trigger::kObservation;
  throw std::invalid_argument("must be 'timer' or 'observation', got '" + name +
                              "'");
}

std::string ToString(Trigger trigger) {
  return trigger == Trigger::kTimer ? "timer" : "observation";
}

PolicyRunner::PolicyRunner(const PolicyRunnerOptions& options, Log log,
                           ResolveTopic resolve)
    : options_(options),
      log_(std::move(log)),
      resolve_(std::move(resolve)),
      latency_(kLatencyWindow) {
  if (!(options_.rate > 0.0)) {
    throw std::invalid_argument("rate must be > 0 [Hz]");
  }
  policy_ = std::make_unique<Policy>(options_.policy_dir, options_.device,
                                     options_.seed);
  const std::string yaml =
      (std::filesystem::path(options_.policy_dir) / kPolicyDatasetFile)
          .string();
  config_ = LoadDatasetConfig(yaml);
  if (options_.alignment_tolerance >= 0.0) {
    config_.alignment_tolerance = options_.alignment_tolerance;
  }
  // A dataset of fixed-period steps: the policy acts at that period only.
  if (config_.step_period > 0.0 &&
      std::abs(config_.step_period * options_.rate - 1.0) > 1e-3) {
    throw std::invalid_argument(
        options_.origin + "rate " + std::to_string(options_.rate) +
        " Hz, but the policy was trained on steps of " +
        std::to_string(config_.step_period) + " s (" + yaml +
        ": step_period): set rate to " +
        std::to_string(1.0 / config_.step_period) + " Hz");
  }
  // One robot of several on the one /tf: look up its prefixed frames.
  PrefixTransformFrames(options_.frame_prefix, &config_);
  const PolicySpec& spec = policy_->spec();
  if (config_.action.names() != spec.action_names) {
    throw std::invalid_argument(yaml +
                                ": action.joints differ from the policy's "
                                "action names in policy.json");
  }
  assembler_ =
      std::make_unique<ObservationAssembler>(config_, spec.observation);
  SafetyOptions safety = options_.safety;
  safety.action_low.assign(spec.action_low.begin(), spec.action_low.end());
  safety.action_high.assign(spec.action_high.begin(), spec.action_high.end());
  try {
    safety_ = std::make_unique<CommandSafety>(safety, spec.action_names.size());
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(options_.origin + error.what());
  }
  status_.enabled = options_.enabled;

  // The streams whose silence makes observations stale, one per topic the
  // spec reads.
  streams_.push_back({config_.proprio.topic, NAN});
  for (const VectorTopicConfig& v : config_.vectors) {
    streams_.push_back({v.topic, NAN});
  }
  if (!config_.transforms.empty()) {
    tf_stream_ = streams_.size();
    streams_.push_back({kTfTopic, NAN});
  }
  if (spec.observation.has_image()) {
    image_stream_ = streams_.size();
    for (const std::string& camera : config_.image.topics()) {
      streams_.push_back({camera, NAN});
    }
  }
}

size_t PolicyRunner::CameraStream(size_t camera) const {
  // Camera 0 is image.topic, then one per image.more_topics.
  if (image_stream_ == 0 || camera > config_.image.more_topics.size()) {
    throw std::out_of_range("policy runner: no camera " +
                            std::to_string(camera));
  }
  return image_stream_ + camera;
}

void PolicyRunner::Report(Severity severity, const std::string& message) const {
  if (log_) log_(severity, message);
}

// Stores a message, notes its arrival, and turns a mismatch into the
// refusal. In observation mode a pending step may now be complete.
template <typename Add>
RunnerCommands PolicyRunner::Receive(size_t stream, const RunnerTime& now,
                                     Add&& add) {
  RunnerCommands out;
  streams_.at(stream).last_receipt = now.steady;
  if (status_.refused) return out;
  try {
    add(now.ros);
  } catch (const SpecMismatch& mismatch) {
    const std::string topic =
        resolve_ ? resolve_(mismatch.topic()) : mismatch.topic();
    Refuse("topic '" + topic + "' does not match the policy: expected " +
           mismatch.expected() + ", got " + mismatch.got());
    return out;
  }
  if (pending_ && options_.trigger == Trigger::kObservation) {
    AnswerPending(now, &out);
  }
  return out;
}

RunnerCommands PolicyRunner::OnJointState(
    const sensor_msgs::JointState& message, const RunnerTime& now) {
  const int64_t stamp = StampOr(message.header.stamp, now.ros);
  const bool observation_mode = options_.trigger == Trigger::kObservation;
  if (observation_mode && !pending_ && last_answered_ &&
      *last_answered_ == stamp) {
    // The simulator re-sent a step: our answer was lost. Send it again.
    streams_[0].last_receipt = now.steady;
    return {*last_answer_};
  }
  RunnerCommands out = Receive(0, now, [&](int64_t receipt) {
    assembler_->AddJointState(message, receipt);
  });
  if (!observation_mode) return out;
  if (pending_ && *pending_ != stamp) {
    // A newer step arrived while the pending one still waited for a stream
    // (messages of two steps crossing on their connections, e.g. a replayed
    // bag on a loaded machine): every observation gets its one answer.
    SettlePending(now, &out);
  }
  pending_ = stamp;
  if (status_.refused) {
    Emit(safety_->Filter(std::nullopt, ZeroReason::kRefused, 0.0,
                         status_.enabled),
         stamp, now, &out);
    return out;
  }
  AnswerPending(now, &out);
  return out;
}

template <typename M>
RunnerCommands PolicyRunner::OnVector(size_t vector, const M& m,
                                      const RunnerTime& now) {
  return Receive(1 + vector, now, [&](int64_t receipt) {
    assembler_->AddVector(vector, m, receipt);
  });
}

template RunnerCommands PolicyRunner::OnVector(size_t,
                                               const geometry_msgs::PoseArray&,
                                               const RunnerTime&);
template RunnerCommands PolicyRunner::OnVector(
    size_t, const std_msgs::Float64MultiArray&, const RunnerTime&);
template RunnerCommands PolicyRunner::OnVector(
    size_t, const std_msgs::Float32MultiArray&, const RunnerTime&);

RunnerCommands PolicyRunner::OnImage(size_t camera, const sensor_msgs::Image& m,
                                     const RunnerTime& now) {
  return Receive(CameraStream(camera), now, [&](int64_t receipt) {
    assembler_->AddImage(camera, m, receipt);
  });
}

RunnerCommands PolicyRunner::OnImage(size_t camera,
                                     const sensor_msgs::CompressedImage& m,
                                     const RunnerTime& now) {
  return Receive(CameraStream(camera), now, [&](int64_t receipt) {
    assembler_->AddCompressedImage(camera, m, receipt);
  });
}

RunnerCommands PolicyRunner::OnWrongImageType(size_t camera,
                                              const std::string& type,
                                              const RunnerTime& now) {
  return Receive(CameraStream(camera), now, [&](int64_t) {
    throw SpecMismatch(config_.image.topics().at(camera),
                       "sensor_msgs/Image or sensor_msgs/CompressedImage",
                       type);
  });
}

RunnerCommands PolicyRunner::OnTf(const tf2_msgs::TFMessage& m,
                                  const RunnerTime& now) {
  return Receive(tf_stream_, now,
                 [&](int64_t) { assembler_->AddTf(m, false); });
}

void PolicyRunner::OnTfStatic(const tf2_msgs::TFMessage& m) {
  status_.tf_static_seen = true;
  assembler_->AddTf(m, true);  // static: never stale
}

RunnerCommands PolicyRunner::Settle(const RunnerTime& now) {
  RunnerCommands out;
  if (pending_) SettlePending(now, &out);
  return out;
}

// The pending step's answer: the policy's if the step is whole by now,
// else a zero naming what was missing.
void PolicyRunner::SettlePending(const RunnerTime& now, RunnerCommands* out) {
  AssemblyFailure failure;
  std::string detail;
  const auto observation = assembler_->Assemble(*pending_, &failure, &detail);
  Act(observation, failure, detail, *pending_, now, out);
}

// Observation mode: answer the newest joint_states once everything it
// needs (same stamp within the tolerance, tf at it) has arrived.
void PolicyRunner::AnswerPending(const RunnerTime& now, RunnerCommands* out) {
  if (!pending_) return;
  AssemblyFailure failure;
  std::string detail;
  const auto observation = assembler_->Assemble(*pending_, &failure, &detail);
  if (!observation && failure == AssemblyFailure::kMissing) {
    status_.waiting_for = detail;
    return;  // the rest of this step is still in flight
  }
  const int64_t stamp = *pending_;
  Act(observation, failure, detail, stamp, now, out);
}

// Runs the policy on `observation` (or records why there is none) and emits
// the safe command stamped `stamp`.
void PolicyRunner::Act(const std::optional<AssembledObservation>& observation,
                       AssemblyFailure failure, const std::string& detail,
                       int64_t stamp, const RunnerTime& now,
                       RunnerCommands* out) {
  std::optional<std::vector<float>> action;
  ZeroReason why = ZeroReason::kNone;
  double age = ObservationAge(now.steady);
  if (!observation) {
    why = failure == AssemblyFailure::kNonFinite ? ZeroReason::kNonFinite
                                                 : ZeroReason::kNoObservation;
    status_.problem = detail;
  } else {
    if (now.ros != 0) {
      age = std::max(age, (now.ros - observation->oldest_stamp) * 1e-9);
    }
    last_state_.clear();
    for (const auto& [key, size] : spec().observation.vector_keys) {
      const std::vector<float>& values =
          observation->observation.vectors.at(key);
      last_state_.insert(last_state_.end(), values.begin(), values.end());
    }
    const auto start = std::chrono::steady_clock::now();
    try {
      c10::NoGradGuard no_grad;
      action = policy_->Act(observation->observation, options_.deterministic);
    } catch (const std::exception& error) {
      why = ZeroReason::kInferenceFailed;
      status_.problem = error.what();
      Report(Severity::kError,
             std::string("inference failed: ") + error.what());
    }
    latency_.Add(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count());
  }
  status_.last_age = age;
  Emit(safety_->Filter(action, why, age, status_.enabled), stamp, now, out);
}

void PolicyRunner::Emit(const SafeCommand& safe, int64_t stamp,
                        const RunnerTime& now, RunnerCommands* out,
                        bool answers) {
  out->push_back({stamp, safe});
  if (answers) {
    last_answer_ = out->back();
    last_answered_ = stamp;
    pending_.reset();
    status_.waiting_for.clear();
  }
  status_.last_reason = safe.reason;
  ++status_.published;
  if (safe.reason != ZeroReason::kNone) ++status_.zeros;
  last_publish_ = now.steady;
}

// Age of the oldest stream [s, steady clock since its last message];
// +inf before every stream has delivered once.
double PolicyRunner::ObservationAge(double steady_now) const {
  double age = 0.0;
  for (size_t i = 0; i < streams_.size(); ++i) {
    const Stream& s = streams_[i];
    // Transforms between static frames may come on /tf_static alone; a
    // /tf that has delivered once and stopped is stale, though.
    if (std::isnan(s.last_receipt) && tf_stream_ != 0 && i == tf_stream_ &&
        status_.tf_static_seen) {
      continue;
    }
    if (std::isnan(s.last_receipt)) {
      return std::numeric_limits<double>::infinity();
    }
    age = std::max(age, steady_now - s.last_receipt);
  }
  return age;
}

RunnerCommands PolicyRunner::Tick(const RunnerTime& now) {
  RunnerCommands out;
  if (options_.trigger == Trigger::kTimer) {
    TimerStep(now, &out);
  } else {
    Watchdog(now, &out);
  }
  return out;
}

// Timer mode: the newest observation that can be assembled.
void PolicyRunner::TimerStep(const RunnerTime& now, RunnerCommands* out) {
  if (status_.refused) {
    Emit(safety_->Filter(std::nullopt, ZeroReason::kRefused, 0.0,
                         status_.enabled),
         now.ros, now, out);
    return;
  }
  const std::vector<int64_t> stamps = assembler_->ProprioStamps();
  AssemblyFailure failure = AssemblyFailure::kMissing;
  std::string detail = "no " + assembler_->proprio_topic() + " yet";
  std::optional<AssembledObservation> observation;
  int tried = 0;
  for (auto s = stamps.rbegin();
       s != stamps.rend() && tried < kTimerSearchDepth && !observation;
       ++s, ++tried) {
    observation = assembler_->Assemble(*s, &failure, &detail);
    if (!observation && failure == AssemblyFailure::kNonFinite) break;
  }
  const int64_t stamp = observation      ? observation->stamp
                        : stamps.empty() ? now.ros
                                         : stamps.back();
  Act(observation, failure, detail, stamp, now, out);
}

// Observation mode: zeros at the rate while the observations are stale (or
// refused), so a stopped source still stops the arm. They carry the stamp
// of the last observation answered: a lockstep simulator, which only takes
// the stamp of its pending step, is never answered by them.
void PolicyRunner::Watchdog(const RunnerTime& now, RunnerCommands* out) {
  const double age = ObservationAge(now.steady);
  const double period = 1.0 / options_.rate;
  if (now.steady - last_publish_ < period * 0.5) return;  // not quiet
  const int64_t stamp = last_answered_ ? *last_answered_ : now.ros;
  if (status_.refused) {
    Emit(safety_->Filter(std::nullopt, ZeroReason::kRefused, 0.0,
                         status_.enabled),
         stamp, now, out, false);
  } else if (age > options_.safety.observation_timeout &&
             status_.published > 0) {
    status_.last_age = age;
    Emit(
        safety_->Filter(std::nullopt, ZeroReason::kStale, age, status_.enabled),
        stamp, now, out, false);
  }
}

void PolicyRunner::Refuse(const std::string& why) {
  status_.refused = true;
  status_.problem = why;
  Report(Severity::kFatal,
         "refusing to run " + options_.policy_dir + ": " + why +
             ". Publishing zero velocity only; fix the topics or the policy "
             "and restart.");
}

std::string PolicyRunner::SetEnabled(bool enabled, bool* accepted) {
  status_.enabled = enabled;
  *accepted = !status_.refused || !enabled;
  return status_.refused   ? "refused: " + status_.problem
         : status_.enabled ? "policy enabled"
                           : "policy disabled: publishing zero velocity";
}

RunnerHealth PolicyRunner::Health() const {
  const ZeroReason why = status_.last_reason;
  if (status_.refused) {
    return {RunnerHealth::kError, "refused: " + status_.problem};
  }
  if (why == ZeroReason::kStale || why == ZeroReason::kNoObservation ||
      why == ZeroReason::kNonFinite || why == ZeroReason::kInferenceFailed) {
    return {RunnerHealth::kWarn,
            "zero command: " + ToString(why) +
                (status_.problem.empty() ? "" : " (" + status_.problem + ")")};
  }
  if (!status_.enabled) return {RunnerHealth::kOk, "disabled: zero commands"};
  return {RunnerHealth::kOk, "running"};
}

void PolicyRunner::ClearObservations() {
  assembler_ =
      std::make_unique<ObservationAssembler>(config_, spec().observation);
}

}  // namespace oril_learning
