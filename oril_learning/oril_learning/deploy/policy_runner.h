// The deployed control loop without ROS: a policy artifact, its
// ObservationAssembler and a CommandSafety, and the rules that decide when
// a command goes out and what it is. The policy node feeds it live messages
// and publishes what it returns; the in-process evaluator (oril_study)
// feeds it the simulator's messages of each step. One copy of the trigger,
// the pending step, the resend of a lost answer, the watchdog and the
// refusal, tested without a master.
//
// Time comes in as arguments, never read from a clock here: `steady` for
// arrival, ages and the watchdog; `ros` for stamps (a simulator's /clock).
#ifndef ORIL_LEARNING_DEPLOY_POLICY_RUNNER_H_
#define ORIL_LEARNING_DEPLOY_POLICY_RUNNER_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "oril_learning/core/agents/policy.h"
#include "oril_learning/core/data/dataset_config.h"
#include "oril_learning/deploy/observation_assembler.h"
#include "oril_learning/safety/command_safety.h"
#include "oril_learning/safety/latency_stats.h"

namespace oril_learning {

// When a command goes out. kTimer: at the rate, for the newest observation
// that can be assembled. kObservation: once per joint_states message, as
// soon as the rest of its step has arrived (lockstep simulators, replay).
enum class Trigger { kTimer, kObservation };
// "timer" | "observation"; throws std::invalid_argument otherwise.
Trigger ParseTrigger(const std::string& name);
std::string ToString(Trigger trigger);

struct PolicyRunnerOptions {
  std::string policy_dir;  // the artifact: policy.json, policy.pt, dataset.yaml
  Trigger trigger = Trigger::kTimer;
  double rate = 20.0;         // [Hz] timer steps, or watchdog checks
  bool deterministic = true;  // mode of the most likely component
  uint64_t seed = 0;          // sampled actions
  std::string device = "cpu";
  bool enabled = true;  // state at start
  // [s] overrides the dataset.yaml's alignment_tolerance when >= 0.
  double alignment_tolerance = -1.0;
  // tf_prefix of the robot: its transform frames become "<prefix>/<frame>".
  std::string frame_prefix;
  SafetyOptions safety;  // the recorded action range is added from the spec
  // Where the options came from, put before an error in them (the node:
  // "parameters of /ns: ").
  std::string origin;
};

// The clocks of one event.
struct RunnerTime {
  double steady = 0.0;  // [s] monotonic: arrival, ages, the watchdog
  int64_t ros = 0;      // [ns] ROS time; 0 = not yet (no /clock)
};

// One command to publish: the filtered velocities of the spec's joints,
// stamped with the observation they answer.
struct RunnerCommand {
  int64_t stamp = 0;  // [ns]
  SafeCommand safe;
};
using RunnerCommands = std::vector<RunnerCommand>;

struct RunnerStatus {
  bool enabled = true;
  bool refused = false;
  std::string problem;      // why refused, or the last zero's cause
  std::string waiting_for;  // observation mode: what the pending step lacks
  ZeroReason last_reason = ZeroReason::kNoObservation;
  double last_age = 0.0;  // [s] observation age of the last command
  int published = 0, zeros = 0;
  bool tf_static_seen = false;
};

// What the status means for an operator (the node's /diagnostics summary).
struct RunnerHealth {
  // The values of diagnostic_msgs/DiagnosticStatus OK, WARN, ERROR.
  enum Level : uint8_t { kOk = 0, kWarn = 1, kError = 2 };
  Level level = kOk;
  std::string message;
};

class PolicyRunner {
 public:
  enum class Severity { kError, kFatal };
  // Where the runner reports what an operator must see (inference errors,
  // a refusal); the node sends it to rosout.
  using Log = std::function<void(Severity, const std::string&)>;
  // A configured topic as the operator knows it (the node resolves it in
  // its namespace); identity when empty.
  using ResolveTopic = std::function<std::string(const std::string&)>;

  // Loads the artifact and its dataset.yaml (Policy, LoadDatasetConfig),
  // prefixes the frames, checks the action names. Throws naming the file
  // on a bad artifact and std::invalid_argument on bad options.
  explicit PolicyRunner(const PolicyRunnerOptions& options, Log log = nullptr,
                        ResolveTopic resolve = nullptr);

  // Each message with its arrival time; returns the commands it releases
  // (observation mode: the answer of a step it completes, or a lost
  // answer sent again). A message that can never fit the policy refuses
  // it for good: zeros only from then on.
  RunnerCommands OnJointState(const sensor_msgs::JointState& message,
                              const RunnerTime& now);
  // M: a vector message type (vector_messages.h) of config.vectors[vector].
  template <typename M>
  RunnerCommands OnVector(size_t vector, const M& m, const RunnerTime& now);
  // `camera`: the index in config().image.topics() of the message's topic.
  RunnerCommands OnImage(size_t camera, const sensor_msgs::Image& m,
                         const RunnerTime& now);
  RunnerCommands OnImage(size_t camera, const sensor_msgs::CompressedImage& m,
                         const RunnerTime& now);
  RunnerCommands OnTf(const tf2_msgs::TFMessage& m, const RunnerTime& now);
  // /tf_static: never stale, and not a stream the watchdog waits for.
  void OnTfStatic(const tf2_msgs::TFMessage& m);
  // A camera's topic carries a type the policy cannot read (`type`).
  RunnerCommands OnWrongImageType(size_t camera, const std::string& type,
                                  const RunnerTime& now);

  // Observation mode: answers the pending step now, whether or not the
  // rest of it has come (the policy's command if it is whole, else a zero
  // naming what is missing); nothing when no step is pending. For a source
  // that has sent everything of its step (the in-process evaluator).
  RunnerCommands Settle(const RunnerTime& now);

  // The rate's tick: the timer step, or the watchdog's zeros while the
  // observations are stale or refused.
  RunnerCommands Tick(const RunnerTime& now);

  // The enable switch; returns the operator's message, *accepted false
  // when enabling a refused policy.
  std::string SetEnabled(bool enabled, bool* accepted);

  // Drops every observation kept (a new episode whose clock restarted or
  // jumped); the safety filter's last command stays.
  void ClearObservations();

  const PolicySpec& spec() const { return policy_->spec(); }
  const DatasetConfig& config() const { return config_; }
  const PolicyRunnerOptions& options() const { return options_; }
  const RunnerStatus& status() const { return status_; }
  // Error when refused; warning while the last command was a zero for lack
  // of a usable observation or action; else running or disabled.
  RunnerHealth Health() const;
  const LatencyWindow& inference_latency() const { return latency_; }
  // The state vector (the spec's vector entries in order) of the last
  // observation the policy acted on.
  const std::vector<float>& last_state() const { return last_state_; }

 private:
  struct Stream {
    std::string topic;
    double last_receipt;  // [s, steady]; NaN = never
  };

  template <typename Add>
  RunnerCommands Receive(size_t stream, const RunnerTime& now, Add&& add);
  size_t CameraStream(size_t camera) const;
  void AnswerPending(const RunnerTime& now, RunnerCommands* out);
  void SettlePending(const RunnerTime& now, RunnerCommands* out);
  void Act(const std::optional<AssembledObservation>& observation,
           AssemblyFailure failure, const std::string& detail, int64_t stamp,
           const RunnerTime& now, RunnerCommands* out);
  // `answers`: the command answers the observation stamped `stamp` (false
  // for the watchdog's zeros, which leave a pending step pending).
  void Emit(const SafeCommand& safe, int64_t stamp, const RunnerTime& now,
            RunnerCommands* out, bool answers = true);
  void TimerStep(const RunnerTime& now, RunnerCommands* out);
  void Watchdog(const RunnerTime& now, RunnerCommands* out);
  double ObservationAge(double steady_now) const;
  void Refuse(const std::string& why);
  void Report(Severity severity, const std::string& message) const;

  PolicyRunnerOptions options_;
  Log log_;
  ResolveTopic resolve_;
  std::unique_ptr<Policy> policy_;
  DatasetConfig config_;
  std::unique_ptr<ObservationAssembler> assembler_;
  std::unique_ptr<CommandSafety> safety_;
  std::vector<Stream> streams_;
  size_t tf_stream_ = 0;     // 0 = none (0 is proprio)
  size_t image_stream_ = 0;  // the first camera's; the others follow it
  RunnerStatus status_;
  std::optional<int64_t> pending_, last_answered_;
  std::optional<RunnerCommand> last_answer_;
  std::vector<float> last_state_;
  LatencyWindow latency_;
  double last_publish_ = 0.0;  // [s, steady]
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_DEPLOY_POLICY_RUNNER_H_
