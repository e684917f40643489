// Wires the simulation core to ROS topics: observations out, velocity
// commands in, episodes through the reset service. Lockstep or real time
// (README.md of this package). See README.md for topics and parameters.
#include <oril_msgs/ActionCommand.h>
#include <oril_msgs/EpisodeEvent.h>
#include <oril_msgs/ResetEpisode.h>
#include <oril_msgs/TaskStatus.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <chrono>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "oril_sim_bridge/command.h"
#include "oril_sim_bridge/episode_plan.h"
#include "oril_sim_bridge/msg_conversion.h"
#include "oril_sim_bridge/renderer.h"
#include "oril_sim_bridge/simulator.h"

namespace oril_sim_bridge {
namespace {

// The simulated clock starts here [s] so no stamp is ros::Time(0) ("latest").
constexpr double kClockStart = 1.0;

struct BridgeOptions {
  std::string task = "reach";
  int seed = 0;
  std::string source = "scripted/expert";
  bool lockstep = true;
  bool start_on_launch = true;
  bool auto_reset = false;
  bool publish_tf = true;
  // false: robot_state_publisher publishes the arm's frames from the URDF
  // (arm_urdf) and joint_states; the bridge keeps world, camera, basket,
  // object and goal.
  bool publish_arm_tf = true;
  // camera/image_raw/compressed, sent while it has subscribers (as
  // image_transport's compressed plugin would): jpeg (quality) or png.
  std::string compressed_format = "jpeg";
  int jpeg_quality = 90;
  // tf_prefix-style prefix of every frame ("robot_1" -> "robot_1/base_link")
  // for several robots on one /tf; empty = the plain names.
  std::string frame_prefix;
  // Prepended to every episode id ("robot_1" -> "robot_1_reach_..."), so
  // several robots recording into one dataset never share an id.
  std::string episode_id_prefix;
  double republish_period = 0.5;  // lockstep: re-send an unanswered step [s]
  // lockstep: at most this many control steps per wall second (0 = as fast
  // as the agent answers), so the recorder keeps up with several robots.
  double max_step_rate = 0.0;    // [steps/s]
  double command_timeout = 0.5;  // real time: stale commands -> zero [s]
  SimOptions sim;
};

class SimBridge {
 public:
  SimBridge(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : nh_(nh), pnh_(pnh), options_(LoadOptions(pnh)), sim_(options_.sim) {
    nh_.param("/use_sim_time", use_sim_time_, false);
    for (const CameraTopics& topics :
         SceneCameras(options_.sim.scene.side_camera)) {
      Camera camera{
          topics,
          std::make_unique<Renderer>(options_.sim.scene.image_width,
                                     options_.sim.scene.image_height,
                                     topics.camera),
          nh_.advertise<sensor_msgs::Image>(topics.image, 10),
          nh_.advertise<sensor_msgs::CompressedImage>(topics.compressed, 10),
          nh_.advertise<sensor_msgs::CameraInfo>(topics.info, 10)};
      cameras_.push_back(std::move(camera));
    }
    ROS_INFO(
        "sim_bridge: %s mode, EGL %s, %zu camera(s) of %dx%d, %d substeps of "
        "%g s",
        options_.lockstep ? "lockstep" : "real-time",
        cameras_.front().renderer->platform().c_str(), cameras_.size(),
        options_.sim.scene.image_width, options_.sim.scene.image_height,
        sim_.substeps(), options_.sim.scene.timestep);
    if (!options_.frame_prefix.empty()) {
      ROS_INFO(
          "sim_bridge: frames prefixed by ~frame_prefix: %s",
          oril_msgs::RobotFrame(options_.frame_prefix, kBaseFrame).c_str());
      if (use_sim_time_) {
        ROS_WARN(
            "sim_bridge: /use_sim_time is true with ~frame_prefix '%s': with "
            "several simulated robots each bridge publishes /clock and the "
            "clocks conflict; multi-robot runs use /use_sim_time false "
            "(oril_bringup record_multi_robot.launch)",
            options_.frame_prefix.c_str());
      }
    }
    joints_pub_ = nh_.advertise<sensor_msgs::JointState>(kJointStatesTopic, 10);
    poses_pub_ = nh_.advertise<geometry_msgs::PoseArray>(kObjectPosesTopic, 10);
    status_pub_ = nh_.advertise<oril_msgs::TaskStatus>(kTaskStatusTopic, 10);
    // Latched: a late subscriber still learns which episode is running.
    episode_pub_ =
        nh_.advertise<oril_msgs::EpisodeEvent>(kEpisodeTopic, 10, true);
    if (use_sim_time_)
      clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    command_sub_ = nh_.subscribe(kCommandTopic, 10, &SimBridge::OnCommand, this,
                                 ros::TransportHints().tcpNoDelay());
    reset_srv_ = nh_.advertiseService(kResetService, &SimBridge::OnReset, this);
    char run[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(run, sizeof(run), "%Y%m%dT%H%M%S", std::gmtime(&now));
    run_ = run;
    if (options_.start_on_launch) {
      std::string error;
      if (!StartEpisode(options_.task, options_.seed, options_.source,
                        &error)) {
        throw std::invalid_argument(error);
      }
    }
  }

  void Run() {
    if (options_.lockstep) {
      RunLockstep();
    } else {
      RunRealTime();
    }
  }

 private:
  // One per scene camera (front; side with sim setting side_camera).
  struct Camera {
    CameraTopics topics;
    std::unique_ptr<Renderer> renderer;
    ros::Publisher image, compressed, info;
  };

  static BridgeOptions LoadOptions(ros::NodeHandle& pnh) {
    BridgeOptions o;
    std::string mode = "lockstep";
    pnh.param("mode", mode, mode);
    if (mode != "lockstep" && mode != "realtime") {
      throw std::invalid_argument(
          "~mode must be 'lockstep' or 'realtime', not '" + mode + "'");
    }
    o.lockstep = mode == "lockstep";
    pnh.param("task", o.task, o.task);
    ParseTask(o.task);  // fail fast on an unknown task
    pnh.param("seed", o.seed, o.seed);
    pnh.param("source", o.source, o.source);
    pnh.param("start_on_launch", o.start_on_launch, o.start_on_launch);
    pnh.param("auto_reset", o.auto_reset, o.auto_reset);
    pnh.param("publish_tf", o.publish_tf, o.publish_tf);
    pnh.param("publish_arm_tf", o.publish_arm_tf, o.publish_arm_tf);
    pnh.param("frame_prefix", o.frame_prefix, o.frame_prefix);
    pnh.param("episode_id_prefix", o.episode_id_prefix, o.episode_id_prefix);
    pnh.param("republish_period", o.republish_period, o.republish_period);
    pnh.param("max_step_rate", o.max_step_rate, o.max_step_rate);
    if (o.max_step_rate < 0.0) {
      throw std::invalid_argument("~max_step_rate must be >= 0 [steps/s]");
    }
    pnh.param("command_timeout", o.command_timeout, o.command_timeout);
    VisitSimKeys(o.sim, [&pnh](const char* key, auto& value) {
      pnh.param(key, value, value);
    });
    pnh.param("compressed_format", o.compressed_format, o.compressed_format);
    if (o.compressed_format != "jpeg" && o.compressed_format != "png") {
      throw std::invalid_argument(
          "~compressed_format must be jpeg or png, not '" +
          o.compressed_format + "'");
    }
    pnh.param("jpeg_quality", o.jpeg_quality, o.jpeg_quality);
    if (o.jpeg_quality < 1 || o.jpeg_quality > 100) {
      throw std::invalid_argument("~jpeg_quality must be in 1..100");
    }
    if (o.sim.control_period < 0.04 - 1e-9 ||
        o.sim.control_period > 0.1 + 1e-9) {
      throw std::invalid_argument(
          "~control_period must be in [0.04, 0.1] s (10-25 Hz)");
    }
    return o;
  }

  ros::Time Stamp() const {
    return use_sim_time_ ? ros::Time(kClockStart +
                                     clock_steps_ * options_.sim.control_period)
                         : ros::Time::now();
  }

  bool StartEpisode(const std::string& task_name, int seed,
                    const std::string& source, std::string* error) {
    Task task;
    try {
      task = ParseTask(task_name);
    } catch (const std::invalid_argument& e) {
      *error = e.what();
      return false;
    }
    if (active_) EndEpisode();
    // The episode length is read at every reset (the runner sets it).
    int length = options_.sim.episode_length;
    pnh_.param("episode_length", length, length);
    if (length <= 0) {
      *error = "~episode_length must be positive";
      return false;
    }
    sim_.set_episode_length(length);
    sim_.Reset(task, static_cast<std::uint32_t>(seed));
    episode_id_ = MakeEpisodeId(task_name, run_, episode_index_++,
                                static_cast<std::uint32_t>(seed));
    if (!options_.episode_id_prefix.empty()) {
      episode_id_ = options_.episode_id_prefix + "_" + episode_id_;
    }
    source_ = source;
    seed_ = seed;
    active_ = true;
    episode_wall_start_ = ros::WallTime::now();
    stamp_ = Stamp();
    published_ = false;
    oril_msgs::EpisodeEvent event;
    event.header.stamp = stamp_;
    event.event = oril_msgs::EpisodeEvent::START;
    event.episode_id = episode_id_;
    event.task = task_name;
    event.source = source_;
    event.outcome = oril_msgs::EpisodeEvent::OUTCOME_UNKNOWN;
    episode_pub_.publish(event);
    ROS_INFO("episode %s: START task %s source %s", episode_id_.c_str(),
             task_name.c_str(), source_.c_str());
    return true;
  }

  void EndEpisode() {
    active_ = false;
    const bool success = !sim_.aborted() && sim_.Succeeded();
    oril_msgs::EpisodeEvent event;
    event.header.stamp = Stamp();
    event.event = oril_msgs::EpisodeEvent::END;
    event.episode_id = episode_id_;
    event.task = TaskName(sim_.task());
    event.source = source_;
    event.outcome = success ? oril_msgs::EpisodeEvent::OUTCOME_SUCCESS
                            : oril_msgs::EpisodeEvent::OUTCOME_FAILURE;
    episode_pub_.publish(event);
    const double wall = (ros::WallTime::now() - episode_wall_start_).toSec();
    ROS_INFO(
        "episode %s: END after %d steps, return %d, %s (%.0f control steps/s)",
        episode_id_.c_str(), sim_.step(), sim_.rewarded_steps(),
        success ? "SUCCESS"
                : (sim_.aborted() ? "FAILURE (aborted)" : "FAILURE"),
        wall > 0 ? sim_.step() / wall : 0.0);
  }

  void PublishObservation() {
    if (use_sim_time_) {
      rosgraph_msgs::Clock clock;
      clock.clock = stamp_;
      clock_pub_.publish(clock);
    }
    const AgentObservation obs = sim_.Observe();
    if (options_.publish_tf) {
      if (!static_tf_sent_) {
        // Latched once: the recorder files it into every episode's bag.
        static_tf_.sendTransform(StaticTransforms(sim_.model(), sim_.data(),
                                                  stamp_, options_.frame_prefix,
                                                  options_.publish_arm_tf));
        static_tf_sent_ = true;
      }
      tf_.sendTransform(SimulatorTransforms(sim_, stamp_, options_.frame_prefix,
                                            options_.publish_arm_tf));
    }
    for (Camera& camera : cameras_) PublishCamera(&camera);
    poses_pub_.publish(ToPoseArray(obs.objects, stamp_, options_.frame_prefix));
    oril_msgs::TaskStatus status;
    status.header.stamp = stamp_;
    status.task = TaskName(sim_.task());
    status.success = sim_.TaskConditionHolds();
    status.reward = status.success ? 1.0f : 0.0f;
    status_pub_.publish(status);
    // Last: an agent acts once it has joint_states (and object_poses).
    joints_pub_.publish(ToJointState(obs, stamp_, options_.frame_prefix));
    published_ = true;
    published_wall_ = ros::WallTime::now();
  }

  // Renders and publishes one camera's image, compressed image and info,
  // each while it has subscribers.
  void PublishCamera(Camera* camera) {
    const bool raw = camera->image.getNumSubscribers() > 0;
    const bool compressed = camera->compressed.getNumSubscribers() > 0;
    if (!raw && !compressed && camera->info.getNumSubscribers() == 0) return;
    const Renderer& renderer = *camera->renderer;
    camera->renderer->Render(sim_.model(), sim_.mujoco().data(), &rgb_);
    const int id =
        mj_name2id(sim_.model(), mjOBJ_CAMERA, camera->topics.camera);
    const std::string& prefix = options_.frame_prefix;
    const char* frame = camera->topics.frame;
    camera->info.publish(ToCameraInfo(sim_.model()->cam_fovy[id],
                                      renderer.width(), renderer.height(),
                                      stamp_, prefix, frame));
    if (raw) {
      camera->image.publish(ToImage(rgb_, renderer.width(), renderer.height(),
                                    stamp_, prefix, frame));
    }
    if (compressed) {
      camera->compressed.publish(ToCompressedImage(
          rgb_, renderer.width(), renderer.height(), stamp_,
          options_.compressed_format, options_.jpeg_quality, prefix, frame));
    }
  }

  // Applies one command, advances the clock, ends or continues the episode.
  void Advance(const JointVector& velocity) {
    try {
      sim_.Step(velocity);
    } catch (const SimulationError& error) {
      // The episode is lost (Done), the node is not: it ENDs as a failure
      // and waits for the next reset, which restores a valid state.
      ROS_ERROR("episode %s: %s", episode_id_.c_str(), error.what());
    }
    ++clock_steps_;
    have_command_ = false;
    if (sim_.Done()) {
      EndEpisode();
      if (options_.auto_reset && !sim_.aborted()) {
        std::string error;
        StartEpisode(TaskName(sim_.task()), seed_ + 1, source_, &error);
      }
      return;
    }
    stamp_ = Stamp();
    published_ = false;
  }

  void RunLockstep() {
    ros::CallbackQueue* queue = ros::getGlobalCallbackQueue();
    while (ros::ok()) {
      if (active_ && !published_) {
        ThrottleStep();
        PublishObservation();
      }
      queue->callAvailable(ros::WallDuration(active_ ? 0.01 : 0.1));
      if (!active_) continue;
      if (have_command_) {
        Advance(command_);
      } else if (published_ &&
                 (ros::WallTime::now() - published_wall_).toSec() >
                     options_.republish_period) {
        // Nobody answered (yet): send the same step again, same stamp.
        PublishObservation();
      }
    }
  }

  // Lockstep with ~max_step_rate: waits until the next step is due.
  void ThrottleStep() {
    if (options_.max_step_rate <= 0.0) return;
    const ros::WallTime now = ros::WallTime::now();
    if (now < next_step_wall_) {
      (next_step_wall_ - now).sleep();
      next_step_wall_ += ros::WallDuration(1.0 / options_.max_step_rate);
    } else {
      next_step_wall_ = now + ros::WallDuration(1.0 / options_.max_step_rate);
    }
  }

  void RunRealTime() {
    ros::WallRate rate(1.0 / options_.sim.control_period);
    while (ros::ok()) {
      ros::spinOnce();
      if (active_) {
        if (!published_) PublishObservation();
        const bool fresh =
            have_latest_ && (ros::WallTime::now() - latest_wall_).toSec() <
                                options_.command_timeout;
        Advance(fresh ? latest_ : JointVector{});
      } else {
        ++clock_steps_;  // the clock keeps running between episodes
        if (use_sim_time_) {
          rosgraph_msgs::Clock clock;
          clock.clock = Stamp();
          clock_pub_.publish(clock);
        }
      }
      rate.sleep();
    }
  }

  void OnCommand(const oril_msgs::ActionCommand& msg) {
    JointVector velocity;
    const std::string problem = ParseCommand(msg.name, msg.velocity, &velocity);
    if (!problem.empty()) {
      ROS_WARN_THROTTLE(
          1.0, "command rejected: %s; the step is answered with zero velocity",
          problem.c_str());
    }
    if (options_.lockstep) {
      // Only the command answering the current observation counts.
      if (!active_ || !published_ || msg.header.stamp != stamp_ ||
          have_command_)
        return;
      command_ = velocity;
      have_command_ = true;
    } else {
      latest_ = velocity;
      have_latest_ = true;
      latest_wall_ = ros::WallTime::now();
    }
  }

  bool OnReset(oril_msgs::ResetEpisode::Request& req,
               oril_msgs::ResetEpisode::Response& res) {
    const std::string task =
        req.task.empty() ? TaskName(sim_.task()) : req.task;
    const std::string source =
        req.source.empty() ? options_.source : req.source;
    std::string error;
    res.ok = StartEpisode(task, static_cast<int>(req.seed), source, &error);
    res.message = error;
    if (res.ok) res.episode_id = episode_id_;
    if (!res.ok) ROS_WARN("reset_episode refused: %s", error.c_str());
    have_command_ = false;
    return true;
  }

  ros::NodeHandle nh_, pnh_;
  BridgeOptions options_;
  Simulator sim_;
  std::vector<Camera> cameras_;
  bool use_sim_time_ = false;
  ros::Publisher joints_pub_, poses_pub_, status_pub_, episode_pub_, clock_pub_;
  ros::Subscriber command_sub_;
  ros::ServiceServer reset_srv_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  bool static_tf_sent_ = false;
  std::vector<std::uint8_t> rgb_;

  std::string run_;
  int episode_index_ = 0;
  std::string episode_id_, source_;
  int seed_ = 0;
  bool active_ = false;
  long clock_steps_ = 0;
  ros::Time stamp_;
  bool published_ = false;
  ros::WallTime published_wall_, episode_wall_start_, next_step_wall_;
  bool have_command_ = false;
  JointVector command_{};
  bool have_latest_ = false;
  JointVector latest_{};
  ros::WallTime latest_wall_;
};

}  // namespace
}  // namespace oril_sim_bridge

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_bridge");
  ros::NodeHandle nh, pnh("~");
  try {
    oril_sim_bridge::SimBridge bridge(nh, pnh);
    bridge.Run();
  } catch (const std::exception& error) {
    ROS_FATAL("sim_bridge: %s", error.what());
    return 1;
  }
  return 0;
}
