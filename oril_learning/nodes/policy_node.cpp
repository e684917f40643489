// Wires a policy artifact to live topics: parameters -> options, the
// artifact + its dataset.yaml -> Policy, ObservationAssembler and
// CommandSafety, topics in -> `command` out. Everything it decides is in
// those three cores; this file only connects them (oril_learning/README.md,
// "Policy node", lists the interface).
#include <c10/core/GradMode.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <oril_msgs/ActionCommand.h>
#include <ros/ros.h>
#include <std_srvs/SetBool.h>
#include <topic_tools/shape_shifter.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "oril_learning/command_safety.h"
#include "oril_learning/dataset_config.h"
#include "oril_learning/latency_stats.h"
#include "oril_learning/observation_assembler.h"
#include "oril_learning/policy.h"
#include "oril_learning/torch_runtime.h"

namespace oril_learning {
namespace {

constexpr char kCommandTopic[] = "command";  // relative, to be remapped
constexpr char kTfTopic[] = "/tf";
constexpr char kTfStaticTopic[] = "/tf_static";
constexpr int kQueue = 10;              // subscriber/publisher queues [msgs]
constexpr size_t kLatencyWindow = 200;  // samples for p50/p99 [steps]
// Timer mode: older joint_states tried when the newest cannot be assembled
// yet (its image or poses still in flight) [messages].
constexpr int kTimerSearchDepth = 5;
constexpr double kErrorThrottle = 5.0;  // [s] between repeated errors
// /diagnostics period [s, wall]: a lockstep simulator's clock runs far
// faster than the wall, so the updater's own (ROS time) period is not used.
constexpr double kDiagnosticsPeriod = 1.0;

// Every parameter of the node, read once (config/deploy.yaml documents
// each with unit and default).
struct PolicyNodeOptions {
  std::string policy_dir;           // ~policy, required
  std::string trigger = "timer";    // ~trigger: timer | observation
  double rate = 20.0;               // ~rate [Hz]
  bool deterministic = true;        // ~deterministic
  int intra_op_threads = 1;         // ~intra_op_threads [count]
  int seed = 0;                     // ~seed (sampled actions)
  std::string device = "cpu";       // ~device
  bool enabled = true;              // ~enabled: state at start
  double alignment_tolerance = -1;  // ~alignment_tolerance [s], < 0 = yaml
  std::string frame_prefix;         // ~frame_prefix: tf_prefix of the robot
  SafetyOptions safety;             // ~max_velocity, ~max_delta,
                                    // ~observation_timeout
};

// A list of numbers (ints or doubles) or `fallback` when absent; throws
// naming the parameter when it is there but not such a list.
std::vector<double> NumberList(const ros::NodeHandle& pnh,
                               const std::string& name,
                               const std::vector<double>& fallback) {
  XmlRpc::XmlRpcValue value;
  if (!pnh.getParam(name, value)) return fallback;
  const std::string error = "parameter '" + pnh.resolveName(name) +
                            "' must be a list of numbers [rad/s]";
  std::vector<double> out;
  if (value.getType() == XmlRpc::XmlRpcValue::TypeString) {
    // `rosrun ... _max_velocity:=[0.5, 0.5]` arrives as a string.
    try {
      const YAML::Node list = YAML::Load(static_cast<std::string>(value));
      if (!list.IsSequence()) throw std::invalid_argument(error);
      for (const YAML::Node& v : list) out.push_back(v.as<double>());
      return out;
    } catch (const YAML::Exception&) {
      throw std::invalid_argument(error);
    }
  }
  if (value.getType() != XmlRpc::XmlRpcValue::TypeArray) {
    throw std::invalid_argument(error);
  }
  for (int i = 0; i < value.size(); ++i) {
    if (value[i].getType() == XmlRpc::XmlRpcValue::TypeInt) {
      out.push_back(static_cast<int>(value[i]));
    } else if (value[i].getType() == XmlRpc::XmlRpcValue::TypeDouble) {
      out.push_back(static_cast<double>(value[i]));
    } else {
      throw std::invalid_argument(error);
    }
  }
  return out;
}

PolicyNodeOptions LoadOptions(const ros::NodeHandle& pnh) {
  PolicyNodeOptions o;
  if (!pnh.getParam("policy", o.policy_dir) || o.policy_dir.empty()) {
    throw std::invalid_argument(
        "parameter '" + pnh.resolveName("policy") +
        "' (the policy artifact directory) is required");
  }
  pnh.param("trigger", o.trigger, o.trigger);
  pnh.param("rate", o.rate, o.rate);
  pnh.param("deterministic", o.deterministic, o.deterministic);
  pnh.param("intra_op_threads", o.intra_op_threads, o.intra_op_threads);
  pnh.param("seed", o.seed, o.seed);
  pnh.param("device", o.device, o.device);
  pnh.param("enabled", o.enabled, o.enabled);
  pnh.param("alignment_tolerance", o.alignment_tolerance,
            o.alignment_tolerance);
  pnh.param("frame_prefix", o.frame_prefix, o.frame_prefix);
  o.safety.max_velocity =
      NumberList(pnh, "max_velocity", o.safety.max_velocity);
  pnh.param("max_delta", o.safety.max_delta, o.safety.max_delta);
  pnh.param("observation_timeout", o.safety.observation_timeout,
            o.safety.observation_timeout);
  if (o.trigger != "timer" && o.trigger != "observation") {
    throw std::invalid_argument("parameter '" + pnh.resolveName("trigger") +
                                "' must be 'timer' or 'observation', got '" +
                                o.trigger + "'");
  }
  if (!(o.rate > 0.0)) {
    throw std::invalid_argument("parameter '" + pnh.resolveName("rate") +
                                "' must be > 0 [Hz]");
  }
  return o;
}

double SteadySeconds() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

int64_t Ns(const ros::Time& t) { return static_cast<int64_t>(t.toNSec()); }

class PolicyNode {
 public:
  PolicyNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh), pnh_(pnh), options_(LoadOptions(pnh)), updater_(nh, pnh) {
    ConfigureRuntime({options_.device, options_.intra_op_threads, 1});
    policy_ = std::make_unique<Policy>(options_.policy_dir, options_.device,
                                       static_cast<uint64_t>(options_.seed));
    const std::string yaml =
        (std::filesystem::path(options_.policy_dir) / kPolicyDatasetFile)
            .string();
    DatasetConfig config = LoadDatasetConfig(yaml);
    if (options_.alignment_tolerance >= 0.0) {
      config.alignment_tolerance = options_.alignment_tolerance;
    }
    // One robot of several on the one /tf: look up its prefixed frames.
    if (PrefixTransformFrames(options_.frame_prefix, &config)) {
      for (const TransformConfig& t : config.transforms) {
        ROS_INFO("policy_node: %s = %s in %s (~frame_prefix)", t.key.c_str(),
                 t.child.c_str(), t.parent.c_str());
      }
    }
    const PolicySpec& spec = policy_->spec();
    if (config.action.names() != spec.action_names) {
      throw std::invalid_argument(yaml +
                                  ": action.joints differ from the policy's "
                                  "action names in policy.json");
    }
    joints_ = spec.action_names;
    assembler_ =
        std::make_unique<ObservationAssembler>(config, spec.observation);
    SafetyOptions safety = options_.safety;
    safety.action_low.assign(spec.action_low.begin(), spec.action_low.end());
    safety.action_high.assign(spec.action_high.begin(), spec.action_high.end());
    try {
      safety_ = std::make_unique<CommandSafety>(safety, joints_.size());
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument("parameters of " + pnh_.getNamespace() +
                                  ": " + error.what());
    }
    enabled_ = options_.enabled;
    Subscribe(config, spec.observation);
    command_pub_ =
        nh_.advertise<oril_msgs::ActionCommand>(kCommandTopic, kQueue);
    enable_srv_ = pnh_.advertiseService("enable", &PolicyNode::OnEnable, this);
    updater_.setHardwareID("oril_policy:" + options_.policy_dir);
    updater_.add("policy", this, &PolicyNode::Diagnose);
    const ros::WallDuration period(1.0 / options_.rate);
    // Steady (wall) timers: a stopped /clock must not stop the watchdog.
    timer_ = nh_.createSteadyTimer(period, &PolicyNode::OnTimer, this);
    ROS_INFO(
        "policy_node: %s policy (%s, step %ld) from %s; trigger %s at "
        "%.1f Hz, %s actions, %d thread(s); publishing %s",
        spec.agent.c_str(), DescribeSpec(spec.observation).c_str(),
        static_cast<long>(spec.step), options_.policy_dir.c_str(),
        options_.trigger.c_str(), options_.rate,
        options_.deterministic ? "deterministic" : "sampled",
        options_.intra_op_threads, nh_.resolveName(kCommandTopic).c_str());
  }

 private:
  static std::string DescribeSpec(const ObservationSpec& spec) {
    std::string out;
    for (const auto& [key, size] : spec.vector_keys) {
      out += (out.empty() ? "" : " + ") + key + " " + std::to_string(size);
    }
    if (spec.has_image()) {
      out += " + image " + std::to_string(spec.image_width) + "x" +
             std::to_string(spec.image_height);
    }
    return out;
  }

  // One subscription per topic the spec needs, nothing else.
  void Subscribe(const DatasetConfig& config, const ObservationSpec& spec) {
    streams_.push_back({config.proprio.topic, NAN});
    subs_.push_back(nh_.subscribe<sensor_msgs::JointState>(
        config.proprio.topic, kQueue,
        [this](const sensor_msgs::JointState::ConstPtr& m) { OnJoints(*m); }));
    for (size_t i = 0; i < config.vectors.size(); ++i) {
      const VectorTopicConfig& v = config.vectors[i];
      const size_t stream = streams_.size();
      streams_.push_back({v.topic, NAN});
      if (v.type == "geometry_msgs/PoseArray") {
        subs_.push_back(nh_.subscribe<geometry_msgs::PoseArray>(
            v.topic, kQueue,
            [this, i, stream](const geometry_msgs::PoseArray::ConstPtr& m) {
              Guarded(stream, [&](int64_t receipt) {
                assembler_->AddPoseArray(i, *m, receipt);
              });
            }));
      } else if (v.type == "std_msgs/Float64MultiArray") {
        subs_.push_back(nh_.subscribe<std_msgs::Float64MultiArray>(
            v.topic, kQueue,
            [this, i, stream](const std_msgs::Float64MultiArray::ConstPtr& m) {
              Guarded(stream, [&](int64_t receipt) {
                assembler_->AddMultiArray(i, *m, receipt);
              });
            }));
      } else {
        subs_.push_back(nh_.subscribe<std_msgs::Float32MultiArray>(
            v.topic, kQueue,
            [this, i, stream](const std_msgs::Float32MultiArray::ConstPtr& m) {
              Guarded(stream, [&](int64_t receipt) {
                assembler_->AddMultiArray(i, *m, receipt);
              });
            }));
      }
    }
    if (!config.transforms.empty()) {
      const size_t stream = streams_.size();
      streams_.push_back({kTfTopic, NAN});
      subs_.push_back(nh_.subscribe<tf2_msgs::TFMessage>(
          kTfTopic, kQueue * 10,
          [this, stream](const tf2_msgs::TFMessage::ConstPtr& m) {
            Guarded(stream, [&](int64_t) { assembler_->AddTf(*m, false); });
          }));
      subs_.push_back(nh_.subscribe<tf2_msgs::TFMessage>(
          kTfStaticTopic, kQueue,
          [this](const tf2_msgs::TFMessage::ConstPtr& m) {
            tf_static_seen_ = true;
            assembler_->AddTf(*m, true);  // static: never stale
          }));
    }
    if (spec.has_image()) {
      const size_t stream = streams_.size();
      streams_.push_back({config.image.topic, NAN});
      // Raw sensor_msgs/Image or CompressedImage (jpeg, png: a camera's
      // image_raw/compressed), whichever the topic carries.
      subs_.push_back(nh_.subscribe<topic_tools::ShapeShifter>(
          config.image.topic, 2,
          [this, stream, topic = config.image.topic](
              const topic_tools::ShapeShifter::ConstPtr& m) {
            Guarded(stream, [&](int64_t receipt) {
              if (m->getDataType() == "sensor_msgs/CompressedImage") {
                assembler_->AddCompressedImage(
                    *m->instantiate<sensor_msgs::CompressedImage>(), receipt);
              } else if (m->getDataType() == "sensor_msgs/Image") {
                assembler_->AddImage(*m->instantiate<sensor_msgs::Image>(),
                                     receipt);
              } else {
                throw oril_learning::SpecMismatch(
                    topic, "sensor_msgs/Image or sensor_msgs/CompressedImage",
                    m->getDataType());
              }
            });
          }));
    }
  }

  // Stores a message, notes its arrival, and turns a mismatch into the
  // refusal. In observation mode a pending step may now be complete.
  template <typename Add>
  void Guarded(size_t stream, Add&& add) {
    streams_[stream].last_receipt = SteadySeconds();
    if (refused_) return;
    try {
      add(Ns(ros::Time::now()));
    } catch (const SpecMismatch& mismatch) {
      Refuse("topic '" + nh_.resolveName(mismatch.topic()) +
             "' does not match the policy: expected " + mismatch.expected() +
             ", got " + mismatch.got());
      return;
    }
    if (pending_ && options_.trigger == "observation") AnswerPending();
  }

  void OnJoints(const sensor_msgs::JointState& m) {
    const int64_t stamp =
        m.header.stamp.isZero() ? Ns(ros::Time::now()) : Ns(m.header.stamp);
    if (options_.trigger == "observation" && !pending_ && last_answered_ &&
        *last_answered_ == stamp) {
      // The simulator re-sent a step: our answer was lost. Send it again.
      streams_[0].last_receipt = SteadySeconds();
      command_pub_.publish(last_command_);
      return;
    }
    Guarded(0, [&](int64_t receipt) { assembler_->AddJointState(m, receipt); });
    if (options_.trigger != "observation") return;
    if (pending_ && *pending_ != stamp) SettleSuperseded();
    pending_ = stamp;
    if (refused_) {
      Publish(
          safety_->Filter(std::nullopt, ZeroReason::kRefused, 0.0, enabled_),
          stamp);
      return;
    }
    AnswerPending();
  }

  // Observation mode: answer the newest joint_states once everything it
  // needs (same stamp within the tolerance, tf at it) has arrived.
  void AnswerPending() {
    if (!pending_) return;
    AssemblyFailure failure;
    std::string detail;
    const auto observation = assembler_->Assemble(*pending_, &failure, &detail);
    if (!observation && failure == AssemblyFailure::kMissing) {
      waiting_for_ = detail;
      return;  // the rest of this step is still in flight
    }
    const int64_t stamp = *pending_;
    Act(observation, failure, detail, stamp);
  }

  // A newer step arrived while the pending one still waited for a stream
  // (messages of two steps crossing on their connections, e.g. a replayed
  // bag on a loaded machine): every observation gets its one answer, the
  // policy's if the step is whole by now, else a zero naming what was
  // missing.
  void SettleSuperseded() {
    AssemblyFailure failure;
    std::string detail;
    const auto observation = assembler_->Assemble(*pending_, &failure, &detail);
    Act(observation, failure, detail, *pending_);
  }

  // Runs the policy on `observation` (or records why there is none) and
  // publishes the safe command stamped `stamp`.
  void Act(const std::optional<AssembledObservation>& observation,
           AssemblyFailure failure, const std::string& detail, int64_t stamp) {
    std::optional<std::vector<float>> action;
    ZeroReason why = ZeroReason::kNone;
    double age = ObservationAge();
    if (!observation) {
      why = failure == AssemblyFailure::kNonFinite ? ZeroReason::kNonFinite
                                                   : ZeroReason::kNoObservation;
      problem_ = detail;
    } else {
      const ros::Time now = ros::Time::now();
      if (!now.isZero()) {
        age = std::max(age, (Ns(now) - observation->oldest_stamp) * 1e-9);
      }
      const auto start = std::chrono::steady_clock::now();
      try {
        c10::NoGradGuard no_grad;
        action = policy_->Act(observation->observation, options_.deterministic);
      } catch (const std::exception& error) {
        why = ZeroReason::kInferenceFailed;
        problem_ = error.what();
        ROS_ERROR_THROTTLE(kErrorThrottle, "policy_node: inference failed: %s",
                           error.what());
      }
      latency_.Add(std::chrono::duration<double>(
                       std::chrono::steady_clock::now() - start)
                       .count());
    }
    last_age_ = age;
    Publish(safety_->Filter(action, why, age, enabled_), stamp);
  }

  // `answers`: the command answers the observation stamped `stamp` (false
  // for the watchdog's zeros, which leave a pending step pending).
  void Publish(const SafeCommand& safe, int64_t stamp, bool answers = true) {
    oril_msgs::ActionCommand command;
    command.header.stamp.fromNSec(static_cast<uint64_t>(stamp));
    command.name = joints_;
    command.velocity = safe.velocity;
    command_pub_.publish(command);
    if (answers) {
      last_command_ = command;
      last_answered_ = stamp;
      pending_.reset();
      waiting_for_.clear();
    }
    last_reason_ = safe.reason;
    ++published_;
    if (safe.reason != ZeroReason::kNone) ++zeros_;
    last_publish_ = SteadySeconds();
  }

  // Age of the oldest stream [s, steady clock since its last message];
  // +inf before every stream has delivered once.
  double ObservationAge() const {
    const double now = SteadySeconds();
    double age = 0.0;
    for (const Stream& s : streams_) {
      // Transforms between static frames may come on /tf_static alone; a
      // /tf that has delivered once and stopped is stale, though.
      if (std::isnan(s.last_receipt) && s.topic == kTfTopic &&
          tf_static_seen_) {
        continue;
      }
      if (std::isnan(s.last_receipt)) {
        return std::numeric_limits<double>::infinity();
      }
      age = std::max(age, now - s.last_receipt);
    }
    return age;
  }

  void OnTimer(const ros::SteadyTimerEvent& event) {
    if (!event.last_real.isZero()) {
      period_.Add((event.current_real - event.last_real).toSec());
    }
    if (options_.trigger == "timer") {
      TimerStep();
    } else {
      Watchdog();
    }
    if (SteadySeconds() - last_diagnostics_ >= kDiagnosticsPeriod) {
      last_diagnostics_ = SteadySeconds();
      updater_.force_update();
    }
  }

  // Timer mode: the newest observation that can be assembled.
  void TimerStep() {
    if (refused_) {
      Publish(
          safety_->Filter(std::nullopt, ZeroReason::kRefused, 0.0, enabled_),
          Ns(ros::Time::now()));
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
                          : stamps.empty() ? Ns(ros::Time::now())
                                           : stamps.back();
    Act(observation, failure, detail, stamp);
  }

  // Observation mode: zeros at the rate while the observations are stale
  // (or refused), so a stopped source still stops the arm. They carry the
  // stamp of the last observation answered: a lockstep simulator, which
  // only takes the stamp of its pending step, is never answered by them.
  void Watchdog() {
    const double age = ObservationAge();
    const double period = 1.0 / options_.rate;
    if (SteadySeconds() - last_publish_ < period * 0.5) return;  // not quiet
    const int64_t stamp =
        last_answered_ ? *last_answered_ : Ns(ros::Time::now());
    if (refused_) {
      Publish(
          safety_->Filter(std::nullopt, ZeroReason::kRefused, 0.0, enabled_),
          stamp, false);
    } else if (age > options_.safety.observation_timeout && published_ > 0) {
      last_age_ = age;
      Publish(safety_->Filter(std::nullopt, ZeroReason::kStale, age, enabled_),
              stamp, false);
    }
  }

  void Refuse(const std::string& why) {
    refused_ = true;
    problem_ = why;
    ROS_FATAL(
        "policy_node: refusing to run %s: %s. Publishing zero "
        "velocity only; fix the topics or the policy and restart.",
        options_.policy_dir.c_str(), why.c_str());
  }

  bool OnEnable(std_srvs::SetBool::Request& request,
                std_srvs::SetBool::Response& response) {
    enabled_ = request.data;
    response.success = !refused_ || !request.data;
    response.message = refused_   ? "refused: " + problem_
                       : enabled_ ? "policy enabled"
                                  : "policy disabled: publishing zero velocity";
    ROS_INFO("policy_node: %s", response.message.c_str());
    return true;
  }

  void Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
    constexpr double kMs = 1e3;
    if (refused_) {
      status.summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                     "refused: " + problem_);
    } else if (last_reason_ == ZeroReason::kStale ||
               last_reason_ == ZeroReason::kNoObservation ||
               last_reason_ == ZeroReason::kNonFinite ||
               last_reason_ == ZeroReason::kInferenceFailed) {
      status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                     "zero command: " + ToString(last_reason_) +
                         (problem_.empty() ? "" : " (" + problem_ + ")"));
    } else if (!enabled_) {
      status.summary(diagnostic_msgs::DiagnosticStatus::OK,
                     "disabled: zero commands");
    } else {
      status.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
    }
    status.add("enabled", enabled_);
    status.add("trigger", options_.trigger);
    status.add("inference latency last [ms]", latency_.last() * kMs);
    status.add("inference latency p50 [ms]", latency_.Percentile(0.5) * kMs);
    status.add("inference latency p99 [ms]", latency_.Percentile(0.99) * kMs);
    status.add("loop period p50 [ms]", period_.Percentile(0.5) * kMs);
    status.add("loop period p99 [ms]", period_.Percentile(0.99) * kMs);
    status.add("observation age [s]", last_age_);
    status.add("commands published", published_);
    status.add("zero commands", zeros_);
    status.add("last zero reason", ToString(last_reason_));
    if (!waiting_for_.empty()) status.add("waiting for", waiting_for_);
  }

  struct Stream {
    std::string topic;
    double last_receipt;  // [s, steady]; NaN = never
  };

  ros::NodeHandle nh_, pnh_;
  PolicyNodeOptions options_;
  diagnostic_updater::Updater updater_;
  std::unique_ptr<Policy> policy_;
  std::unique_ptr<ObservationAssembler> assembler_;
  std::unique_ptr<CommandSafety> safety_;
  std::vector<std::string> joints_;
  std::vector<Stream> streams_;
  std::vector<ros::Subscriber> subs_;
  ros::Publisher command_pub_;
  ros::ServiceServer enable_srv_;
  ros::SteadyTimer timer_;
  bool enabled_ = true;
  bool refused_ = false;
  bool tf_static_seen_ = false;
  std::string problem_, waiting_for_;
  std::optional<int64_t> pending_, last_answered_;
  oril_msgs::ActionCommand last_command_;
  ZeroReason last_reason_ = ZeroReason::kNoObservation;
  LatencyWindow latency_{kLatencyWindow}, period_{kLatencyWindow};
  double last_age_ = 0.0;
  double last_publish_ = 0.0;
  double last_diagnostics_ = 0.0;  // [s, steady]
  int published_ = 0, zeros_ = 0;
};

}  // namespace
}  // namespace oril_learning

int main(int argc, char** argv) {
  ros::init(argc, argv, "policy_node");
  ros::NodeHandle nh, pnh("~");
  try {
    oril_learning::PolicyNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& error) {
    ROS_FATAL("policy_node: %s", error.what());
    return 1;
  }
  return 0;
}
