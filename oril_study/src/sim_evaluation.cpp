#include "oril_study/sim_evaluation.h"

#include <tf2_msgs/TFMessage.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "oril_learning/core/data/dataset_config.h"
#include "oril_learning/core/runtime/torch_runtime.h"
#include "oril_learning/deploy/policy_runner.h"
#include "oril_sim_bridge/command.h"
#include "oril_sim_bridge/episode_plan.h"
#include "oril_sim_bridge/msg_conversion.h"
#include "oril_sim_bridge/renderer.h"
#include "oril_sim_bridge/scripted_agents.h"

namespace oril_study {
namespace {

namespace sim = oril_sim_bridge;
namespace ol = oril_learning;

// The simulator's topics (sim_bridge_node), as a policy's dataset config
// names them.
constexpr char kJointStatesTopic[] = "joint_states";
constexpr char kObjectPosesTopic[] = "object_poses";
// The bridge's clock starts at 1 s and advances one control period a step.
constexpr double kClockStart = 1.0;

template <typename T>
void ReadKey(const YAML::Node& root, const std::string& path,
             const std::string& key, T* value) {
  const YAML::Node node = root[key];
  if (!node) return;
  try {
    *value = node.as<T>();
  } catch (const YAML::Exception& error) {
    throw std::runtime_error(path + ": key '" + key + "': " + error.what());
  }
}

YAML::Node LoadYaml(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& error) {
    throw std::runtime_error("cannot read '" + path + "': " + error.what());
  }
}

std::string Basename(const std::string& topic) {
  const size_t slash = topic.find_last_of('/');
  return slash == std::string::npos ? topic : topic.substr(slash + 1);
}

// Which simulator topic each observation entry of the policy reads;
// refuses what the simulator does not publish.
void CheckTopics(const ol::DatasetConfig& config, const std::string& origin) {
  if (Basename(config.proprio.topic) != kJointStatesTopic) {
    throw std::invalid_argument(origin + ": proprio topic '" +
                                config.proprio.topic +
                                "' is not the simulator's joint_states");
  }
  for (const auto& v : config.vectors) {
    if (Basename(v.topic) != kObjectPosesTopic ||
        v.type != "geometry_msgs/PoseArray") {
      throw std::invalid_argument(origin + ": vector '" + v.key + "' (" +
                                  v.topic + ", " + v.type +
                                  ") is not the simulator's object_poses");
    }
  }
  for (const std::string& topic : config.image.topics()) {
    if (sim::CameraOfImageTopic(topic) == nullptr) {
      throw std::invalid_argument(
          origin + ": image topic '" + topic +
          "' is not a simulator camera's (" + sim::kImageTopic + ", " +
          sim::kSideImageTopic + " or their /compressed)");
    }
  }
}

std::string EpisodeId(const SimEvaluationOptions& options, int index) {
  return sim::MakeEpisodeId(
      options.task, "inproc", index,
      static_cast<std::uint32_t>(options.base_seed + index));
}

oril_episodes::EpisodeResult Result(const SimEvaluationOptions& options,
                                    int index, const std::string& source,
                                    int length, double episode_return,
                                    bool success) {
  oril_episodes::EpisodeResult r;
  r.index = index;
  r.episode_id = EpisodeId(options, index);
  r.task = options.task;
  r.source = source;
  r.seed = static_cast<std::uint32_t>(options.base_seed + index);
  r.length = length;
  r.episode_return = episode_return;
  r.success = success;
  return r;
}

// The deployed loop of one evaluation: the policy node's PolicyRunner in
// observation mode, fed the bridge's messages of each step as they arrive
// over ROS (tf, poses, image, then joint_states, which releases the answer).
// Time is the step's: every message arrives at its stamp, so no
// observation is ever stale.
class InProcessPolicy {
 public:
  InProcessPolicy(const std::string& dir, const SimEvaluationOptions& options)
      : runner_(RunnerOptions(dir, options)) {
    CheckTopics(runner_.config(),
                (std::filesystem::path(dir) / ol::kPolicyDatasetFile).string());
  }

  const ol::PolicySpec& spec() const { return runner_.spec(); }
  // The state vector of the last observation acted on (for the trace).
  const std::vector<float>& last_state() const { return runner_.last_state(); }
  const ol::DatasetConfig& config() const { return runner_.config(); }

  // A fresh observation history per episode (the clock never goes back),
  // with the bridge's latched fixed frames. The safety filter is kept for
  // the whole run, as the deployed node keeps one: the change limit carries
  // over from one episode's last command.
  void StartEpisode(const tf2_msgs::TFMessage& tf_static) {
    runner_.ClearObservations();
    if (!runner_.config().transforms.empty()) runner_.OnTfStatic(tf_static);
  }

  // The command answering the step stamped `stamp` [ns]; `images`: one per
  // camera of config().image.topics(), in order.
  std::vector<double> Answer(const sensor_msgs::JointState& joints,
                             const geometry_msgs::PoseArray& poses,
                             const tf2_msgs::TFMessage& tf,
                             const std::vector<sensor_msgs::Image>& images,
                             int64_t stamp) {
    const ol::RunnerTime now{stamp * 1e-9, stamp};
    if (!runner_.config().transforms.empty()) runner_.OnTf(tf, now);
    for (size_t i = 0; i < runner_.config().vectors.size(); ++i) {
      runner_.OnVector(i, poses, now);
    }
    for (size_t c = 0; c < images.size(); ++c) {
      runner_.OnImage(c, images[c], now);
    }
    ol::RunnerCommands commands = runner_.OnJointState(joints, now);
    // Everything of the step has been fed: a step still incomplete is
    // answered with the zero that names what it lacks.
    if (commands.empty()) commands = runner_.Settle(now);
    if (commands.size() != 1 || commands.back().stamp != stamp) {
      throw std::logic_error("the policy runner did not answer step " +
                             std::to_string(stamp));
    }
    return commands.back().safe.velocity;
  }

 private:
  static ol::PolicyRunnerOptions RunnerOptions(
      const std::string& dir, const SimEvaluationOptions& options) {
    ol::ConfigureRuntime({options.device, 1, 1});
    ol::PolicyRunnerOptions o;
    o.policy_dir = dir;
    o.trigger = ol::Trigger::kObservation;
    o.deterministic = options.deterministic;
    o.seed = options.policy_seed;
    o.device = options.device;
    o.safety = options.safety;
    return o;
  }

  ol::PolicyRunner runner_;
};

}  // namespace

void ReadSimConfig(const std::string& path, SimEvaluationOptions* options) {
  const YAML::Node root = LoadYaml(path);
  sim::VisitSimKeys(options->sim, [&](const char* key, auto& value) {
    ReadKey(root, path, key, &value);
  });
}

void ReadDeployConfig(const std::string& path, SimEvaluationOptions* options) {
  const YAML::Node root = LoadYaml(path);
  ol::VisitSafetyKeys(options->safety, [&](const char* key, auto& value) {
    ReadKey(root, path, key, &value);
  });
}

std::vector<oril_episodes::EpisodeResult> EvaluatePolicyInSim(
    const std::string& policy_dir, const std::string& name,
    const SimEvaluationOptions& options, const EpisodeCallback& on_episode) {
  InProcessPolicy node(policy_dir, options);
  const sim::Task task = sim::ParseTask(options.task);
  sim::SimOptions sim_options = options.sim;
  sim_options.episode_length = options.episode_length;
  sim::Simulator simulator(sim_options);
  // One renderer per camera the policy reads, in its order.
  std::vector<
      std::pair<const sim::CameraTopics*, std::unique_ptr<sim::Renderer>>>
      cameras;
  for (const std::string& topic : node.config().image.topics()) {
    const sim::CameraTopics* camera = sim::CameraOfImageTopic(topic);
    if (camera == &sim::kSideCamera && !sim_options.scene.side_camera) {
      throw std::invalid_argument(
          policy_dir + ": the policy reads " + topic +
          ", and the sim config has no side camera (side_camera: true)");
    }
    cameras.emplace_back(
        camera, std::make_unique<sim::Renderer>(sim_options.scene.image_width,
                                                sim_options.scene.image_height,
                                                camera->camera));
  }
  const std::string source = "policy/" + name;
  std::ofstream trace;
  if (!options.trace_path.empty()) {
    trace.open(options.trace_path);
    if (!trace) {
      throw std::runtime_error("cannot write trace '" + options.trace_path +
                               "'");
    }
    // Round-trip precision: a trace compares with a recorded evaluation.
    trace << std::setprecision(std::numeric_limits<double>::max_digits10);
    trace << "episode,step,reward,tool_x,tool_y,tool_z,object_x,object_y,"
             "object_z";
    for (const std::string& joint : node.spec().action_names) {
      trace << ",cmd_" << joint;
    }
    for (const auto& [key, size] : node.spec().observation.vector_keys) {
      for (int64_t i = 0; i < size; ++i) trace << ",obs_" << key << i;
    }
    trace << "\n";
  }
  std::vector<oril_episodes::EpisodeResult> results;
  std::vector<std::uint8_t> rgb;
  int64_t clock_steps = 0;
  for (int index = 0; index < options.episodes; ++index) {
    simulator.Reset(task,
                    static_cast<std::uint32_t>(options.base_seed + index));
    tf2_msgs::TFMessage tf_static;  // the bridge's /tf_static
    tf_static.transforms = sim::StaticTransforms(
        simulator.model(), simulator.data(), ros::Time(kClockStart));
    node.StartEpisode(tf_static);
    double episode_return = 0.0;
    int length = 0;
    while (!simulator.Done()) {
      const ros::Time stamp(kClockStart +
                            clock_steps * sim_options.control_period);
      const sim::AgentObservation obs = simulator.Observe();
      tf2_msgs::TFMessage tf;
      tf.transforms = sim::SimulatorTransforms(simulator, stamp);
      std::vector<sensor_msgs::Image> images;
      for (auto& [camera, renderer] : cameras) {
        renderer->Render(simulator.model(), simulator.mujoco().data(), &rgb);
        images.push_back(sim::ToImage(rgb, renderer->width(),
                                      renderer->height(), stamp, "",
                                      camera->frame));
      }
      episode_return += simulator.Reward();
      ++length;
      const std::vector<double> command = node.Answer(
          sim::ToJointState(obs, stamp), sim::ToPoseArray(obs.objects, stamp),
          tf, images, static_cast<int64_t>(stamp.toNSec()));
      if (trace.is_open()) {
        const sim::Pose tool = simulator.ToolPose();
        trace << index << ',' << length - 1 << ',' << simulator.Reward();
        for (double v : tool.position) trace << ',' << v;
        for (int i = 0; i < 3; ++i) {
          trace << ','
                << (obs.objects.empty() ? 0.0 : obs.objects[0].position[i]);
        }
        for (double v : command) trace << ',' << v;
        for (float v : node.last_state()) trace << ',' << v;
        trace << '\n';
      }
      sim::JointVector velocity{};
      const std::string problem =
          sim::ParseCommand(node.spec().action_names, command, &velocity);
      if (!problem.empty()) {
        throw std::invalid_argument(policy_dir + ": command rejected (" +
                                    problem + ")");
      }
      simulator.Step(velocity);
      ++clock_steps;
    }
    results.push_back(Result(options, index, source, length, episode_return,
                             simulator.Succeeded()));
    if (on_episode) on_episode(results.back());
  }
  return results;
}

std::vector<oril_episodes::EpisodeResult> EvaluateScriptedInSim(
    const std::string& source, const SimEvaluationOptions& options,
    const EpisodeCallback& on_episode) {
  const sim::Task task = sim::ParseTask(options.task);
  sim::SimOptions sim_options = options.sim;
  sim_options.episode_length = options.episode_length;
  sim::Simulator simulator(sim_options);
  std::optional<ol::CommandSafety> safety;
  if (options.filter_scripted) {
    safety.emplace(options.safety, static_cast<size_t>(sim::kNumJoints));
  }
  std::vector<oril_episodes::EpisodeResult> results;
  for (int index = 0; index < options.episodes; ++index) {
    const auto seed = static_cast<std::uint32_t>(options.base_seed + index);
    std::unique_ptr<sim::ScriptedAgent> agent = sim::MakeScriptedAgent(source);
    simulator.Reset(task, seed);
    agent->Reset(task, seed);
    double episode_return = 0.0;
    int length = 0;
    while (!simulator.Done()) {
      episode_return += simulator.Reward();
      ++length;
      sim::JointVector velocity = agent->Act(simulator.Observe());
      if (safety) {
        const std::vector<float> action(velocity.begin(), velocity.end());
        const std::vector<double> command =
            safety->Filter(action, ol::ZeroReason::kNone, 0.0, true).velocity;
        std::copy(command.begin(), command.end(), velocity.begin());
      }
      simulator.Step(velocity);
    }
    results.push_back(Result(options, index, source, length, episode_return,
                             simulator.Succeeded()));
    if (on_episode) on_episode(results.back());
  }
  return results;
}

}  // namespace oril_study
