// Wires a policy artifact to live topics: parameters -> options, topics ->
// PolicyRunner (policy_runner.h: observation assembly, the trigger, the
// watchdog and the safety filter, all ROS-free), its commands -> `command`,
// its status -> /diagnostics. oril_learning/README.md, "Policy node", lists
// the interface.
#include <diagnostic_updater/diagnostic_updater.h>
#include <oril_msgs/ActionCommand.h>
#include <ros/ros.h>
#include <std_srvs/SetBool.h>
#include <topic_tools/shape_shifter.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "oril_learning/core/runtime/torch_runtime.h"
#include "oril_learning/deploy/policy_runner.h"
#include "oril_learning/ros/msg_conversion.h"
#include "oril_learning/ros/number_list_param.h"
#include "oril_learning/ros/vector_messages.h"

namespace oril_learning {
namespace {

constexpr char kCommandTopic[] = "command";  // relative, to be remapped
constexpr char kTfTopic[] = "/tf";
constexpr char kTfStaticTopic[] = "/tf_static";
constexpr int kQueue = 10;              // subscriber/publisher queues [msgs]
constexpr size_t kLatencyWindow = 200;  // loop period samples [ticks]
constexpr double kErrorThrottle = 5.0;  // [s] between repeated errors
// /diagnostics period [s, wall]: a lockstep simulator's clock runs far
// faster than the wall, so the updater's own (ROS time) period is not used.
constexpr double kDiagnosticsPeriod = 1.0;
using diagnostic_msgs::DiagnosticStatus;
static_assert(int{RunnerHealth::kWarn} == DiagnosticStatus::WARN &&
              int{RunnerHealth::kError} == DiagnosticStatus::ERROR);

// Every parameter of the node, read once (config/deploy.yaml documents
// each with unit and default); ~intra_op_threads is the process's.
PolicyRunnerOptions LoadOptions(const ros::NodeHandle& pnh,
                                int* intra_op_threads) {
  PolicyRunnerOptions o;
  if (!pnh.getParam("policy", o.policy_dir) || o.policy_dir.empty()) {
    throw std::invalid_argument(
        "parameter '" + pnh.resolveName("policy") +
        "' (the policy artifact directory) is required");
  }
  std::string trigger = ToString(o.trigger);
  int seed = static_cast<int>(o.seed);
  pnh.param("trigger", trigger, trigger);
  pnh.param("rate", o.rate, o.rate);
  pnh.param("deterministic", o.deterministic, o.deterministic);
  pnh.param("intra_op_threads", *intra_op_threads, 1);
  pnh.param("seed", seed, seed);
  pnh.param("device", o.device, o.device);
  pnh.param("enabled", o.enabled, o.enabled);
  pnh.param("alignment_tolerance", o.alignment_tolerance,
            o.alignment_tolerance);
  pnh.param("frame_prefix", o.frame_prefix, o.frame_prefix);
  VisitSafetyKeys(o.safety, [&pnh](const char* key, auto& value) {
    if constexpr (std::is_same_v<decltype(value), std::vector<double>&>) {
      value = oril_learning::NumberListParam(pnh, key, value, "[rad/s]");
    } else {
      pnh.param(key, value, value);
    }
  });
  o.seed = static_cast<uint64_t>(seed);
  try {
    o.trigger = ParseTrigger(trigger);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument("parameter '" + pnh.resolveName("trigger") +
                                "' " + error.what());
  }
  if (!(o.rate > 0.0)) {
    throw std::invalid_argument("parameter '" + pnh.resolveName("rate") +
                                "' must be > 0 [Hz]");
  }
  o.origin = "parameters of " + pnh.getNamespace() + ": ";
  return o;
}

double SteadySeconds() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

RunnerTime Now() {
  return {SteadySeconds(), static_cast<int64_t>(ros::Time::now().toNSec())};
}

void LogToRosout(PolicyRunner::Severity severity, const std::string& text) {
  if (severity == PolicyRunner::Severity::kFatal) {
    ROS_FATAL("policy_node: %s", text.c_str());
    return;
  }
  ROS_ERROR_THROTTLE(kErrorThrottle, "policy_node: %s", text.c_str());
}

class PolicyNode {
 public:
  PolicyNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh), pnh_(pnh), updater_(nh, pnh) {
    int threads = 1;
    const PolicyRunnerOptions options = LoadOptions(pnh, &threads);
    ConfigureRuntime({options.device, threads, 1});
    runner_ = std::make_unique<PolicyRunner>(
        options, LogToRosout,
        [this](const std::string& topic) { return nh_.resolveName(topic); });
    for (const TransformConfig& t : runner_->config().transforms) {
      if (options.frame_prefix.empty()) break;
      ROS_INFO("policy_node: %s = %s in %s (~frame_prefix)", t.key.c_str(),
               t.child.c_str(), t.parent.c_str());
    }
    Subscribe();
    command_pub_ =
        nh_.advertise<oril_msgs::ActionCommand>(kCommandTopic, kQueue);
    enable_srv_ = pnh_.advertiseService("enable", &PolicyNode::OnEnable, this);
    updater_.setHardwareID("oril_policy:" + options.policy_dir);
    updater_.add("policy", this, &PolicyNode::Diagnose);
    // Steady (wall) timers: a stopped /clock must not stop the watchdog.
    timer_ = nh_.createSteadyTimer(ros::WallDuration(1.0 / options.rate),
                                   &PolicyNode::OnTimer, this);
    const PolicySpec& spec = runner_->spec();
    ROS_INFO(
        "policy_node: %s policy (%s, step %ld) from %s; trigger %s at "
        "%.1f Hz, %s actions, %d thread(s); publishing %s",
        spec.agent.c_str(), Describe(spec.observation).c_str(),
        static_cast<long>(spec.step), options.policy_dir.c_str(),
        ToString(options.trigger).c_str(), options.rate,
        options.deterministic ? "deterministic" : "sampled", threads,
        nh_.resolveName(kCommandTopic).c_str());
  }

 private:
  // Subscribes `topic` with `queue` and hands each message to `feed`
  // (a PolicyRunner method), publishing what it returns.
  template <typename M, typename Fn>
  void Feed(const std::string& topic, int queue, Fn feed) {
    subs_.push_back(nh_.subscribe<M>(
        topic, queue, [this, feed](const typename M::ConstPtr& m) {
          Publish(feed(*m, Now()));
        }));
  }

  // One subscription per topic the spec needs, nothing else.
  void Subscribe() {
    PolicyRunner& r = *runner_;
    const DatasetConfig& config = r.config();
    Feed<sensor_msgs::JointState>(config.proprio.topic, kQueue,
                                  [&r](const auto& m, const RunnerTime& t) {
                                    return r.OnJointState(m, t);
                                  });
    for (size_t i = 0; i < config.vectors.size(); ++i) {
      const auto vector = [&r, i](const auto& m, const RunnerTime& t) {
        return r.OnVector(i, m, t);
      };
      DispatchVectorType(config.vectors[i].type, [&](auto type) {
        Feed<typename decltype(type)::Type>(config.vectors[i].topic, kQueue,
                                            vector);
      });
    }
    if (!config.transforms.empty()) {
      Feed<tf2_msgs::TFMessage>(
          kTfTopic, kQueue * 10,
          [&r](const auto& m, const RunnerTime& t) { return r.OnTf(m, t); });
      subs_.push_back(nh_.subscribe<tf2_msgs::TFMessage>(
          kTfStaticTopic, kQueue,
          [&r](const tf2_msgs::TFMessage::ConstPtr& m) { r.OnTfStatic(*m); }));
    }
    const std::vector<std::string> cameras = config.image.topics();
    for (size_t c = 0; c < cameras.size(); ++c) {
      // Raw sensor_msgs/Image or CompressedImage (jpeg, png: a camera's
      // image_raw/compressed), whichever the topic carries.
      Feed<topic_tools::ShapeShifter>(
          cameras[c], 2,
          [&r, c](const topic_tools::ShapeShifter& m, const RunnerTime& t) {
            if (m.getDataType() == "sensor_msgs/CompressedImage") {
              return r.OnImage(
                  c, *m.instantiate<sensor_msgs::CompressedImage>(), t);
            }
            if (m.getDataType() == "sensor_msgs/Image") {
              return r.OnImage(c, *m.instantiate<sensor_msgs::Image>(), t);
            }
            return r.OnWrongImageType(c, m.getDataType(), t);
          });
    }
  }

  void Publish(const RunnerCommands& commands) {
    for (const RunnerCommand& c : commands) {
      oril_msgs::ActionCommand command =
          ToActionCommand(c.safe.velocity, runner_->spec().action_names);
      command.header.stamp.fromNSec(static_cast<uint64_t>(c.stamp));
      command_pub_.publish(command);
    }
  }

  void OnTimer(const ros::SteadyTimerEvent& event) {
    if (!event.last_real.isZero()) {
      period_.Add((event.current_real - event.last_real).toSec());
    }
    Publish(runner_->Tick(Now()));
    if (SteadySeconds() - last_diagnostics_ >= kDiagnosticsPeriod) {
      last_diagnostics_ = SteadySeconds();
      updater_.force_update();
    }
  }

  bool OnEnable(std_srvs::SetBool::Request& request,
                std_srvs::SetBool::Response& response) {
    bool accepted = false;
    response.message = runner_->SetEnabled(request.data, &accepted);
    response.success = accepted;
    ROS_INFO("policy_node: %s", response.message.c_str());
    return true;
  }

  void Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
    constexpr double kMs = 1e3;
    const RunnerStatus& s = runner_->status();
    const RunnerHealth health = runner_->Health();
    status.summary(health.level, health.message);  // the same level values
    const LatencyWindow& latency = runner_->inference_latency();
    status.add("enabled", s.enabled);
    status.add("trigger", ToString(runner_->options().trigger));
    status.add("inference latency last [ms]", latency.last() * kMs);
    status.add("inference latency p50 [ms]", latency.Percentile(0.5) * kMs);
    status.add("inference latency p99 [ms]", latency.Percentile(0.99) * kMs);
    status.add("loop period p50 [ms]", period_.Percentile(0.5) * kMs);
    status.add("loop period p99 [ms]", period_.Percentile(0.99) * kMs);
    status.add("observation age [s]", s.last_age);
    status.add("commands published", s.published);
    status.add("zero commands", s.zeros);
    status.add("last zero reason", ToString(s.last_reason));
    if (!s.waiting_for.empty()) status.add("waiting for", s.waiting_for);
  }

  ros::NodeHandle nh_, pnh_;
  diagnostic_updater::Updater updater_;
  std::unique_ptr<PolicyRunner> runner_;
  std::vector<ros::Subscriber> subs_;
  ros::Publisher command_pub_;
  ros::ServiceServer enable_srv_;
  ros::SteadyTimer timer_;
  LatencyWindow period_{kLatencyWindow};
  double last_diagnostics_ = 0.0;  // [s, steady]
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
