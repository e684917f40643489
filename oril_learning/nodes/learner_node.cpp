// Wires a training run to ROS: parameter ~config (training YAML), progress
// on ~progress (oril_msgs/TrainingProgress) and each metric on
// ~metrics/<name> (std_msgs/Float64, for rqt_plot). Shutdown saves a
// checkpoint; restarting resumes. ~end_launch_when_done (train.launch): a
// finished run ends its roslaunch cleanly. Data-parallel: ~rank, ~world_size,
// ~master_addr, ~master_port, ~backend, ~dist_timeout (override the
// environment's RANK, WORLD_SIZE, MASTER_ADDR, MASTER_PORT and the config's
// distributed: keys); give each rank its own node name.
#include <oril_msgs/TrainingProgress.h>
#include <ros/ros.h>
#include <signal.h>
#include <std_msgs/Float64.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <thread>

#include "oril_learning/core/training/distributed.h"
#include "oril_learning/ros/learner.h"

namespace {

// Asks the roslaunch that started this node to shut down (SIGINT, as
// Ctrl-C would); false when the parent is not roslaunch.
bool EndParentLaunch() {
  const pid_t parent = getppid();
  std::ifstream cmdline("/proc/" + std::to_string(parent) + "/cmdline");
  const std::string command((std::istreambuf_iterator<char>(cmdline)), {});
  if (command.find("roslaunch") == std::string::npos) return false;
  ROS_INFO("learner: training done; ending the launch");
  return kill(parent, SIGINT) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "learner");
  ros::NodeHandle private_nh("~");
  std::string config_path;
  if (!private_nh.getParam("config", config_path)) {
    ROS_FATAL(
        "learner: parameter ~config (path of the training YAML) is required");
    return 1;
  }
  oril_learning::TrainingJobConfig job;
  try {
    job = oril_learning::LoadTrainingJobConfig(config_path);
    std::string output_dir;
    if (private_nh.getParam("output_dir", output_dir) && !output_dir.empty()) {
      job.training.output_dir = output_dir;
    }
    int steps = 0;
    if (private_nh.getParam("steps", steps) && steps > 0)
      job.training.steps = steps;
    // Space-separated glob lists overriding the dataset's bag selection.
    for (const auto& [param, bags] :
         {std::pair{"demonstrations", &job.dataset.demonstrations.bags},
          std::pair{"unlabeled", &job.dataset.unlabeled.bags}}) {
      std::string globs;
      if (private_nh.getParam(param, globs) && !globs.empty()) {
        std::istringstream words(globs);
        bags->assign(std::istream_iterator<std::string>(words), {});
      }
    }
    // Config file < environment < parameters.
    oril_learning::DistributedOptions& dist = job.distributed;
    dist = oril_learning::ApplyDistributedEnvironment(dist);
    private_nh.getParam("rank", dist.rank);
    private_nh.getParam("world_size", dist.world_size);
    private_nh.getParam("master_addr", dist.master_addr);
    private_nh.getParam("master_port", dist.master_port);
    private_nh.getParam("backend", dist.backend);
    private_nh.getParam("dist_timeout", dist.timeout);
    oril_learning::ValidateDistributedOptions(dist, "~");
  } catch (const std::exception& error) {
    ROS_FATAL("learner: %s", error.what());
    return 1;
  }

  ros::Publisher progress_pub =
      private_nh.advertise<oril_msgs::TrainingProgress>("progress", 10, true);
  std::map<std::string, ros::Publisher> metric_pubs;
  std::atomic<bool> stop{false};
  oril_learning::LearnerHooks hooks;
  hooks.log = [](const std::string& line) { ROS_INFO("%s", line.c_str()); };
  hooks.on_progress = [&](const oril_learning::TrainingProgress& p) {
    ROS_INFO("%s", oril_learning::FormatProgress(p).c_str());
    oril_msgs::TrainingProgress msg;
    msg.header.stamp = ros::Time::now();
    msg.agent = job.agent.agent;
    msg.step = p.step;
    msg.total_steps = p.total;
    msg.steps_per_second = p.steps_per_second;
    msg.eta = p.eta_seconds;
    for (const auto& [name, value] : p.metrics) {
      if (name == "step") continue;
      msg.names.push_back(name);
      msg.values.push_back(value);
      auto pub = metric_pubs.find(name);
      if (pub == metric_pubs.end()) {
        pub = metric_pubs
                  .emplace(name, private_nh.advertise<std_msgs::Float64>(
                                     "metrics/" + name, 10))
                  .first;
      }
      std_msgs::Float64 value_msg;
      value_msg.data = value;
      pub->second.publish(value_msg);
    }
    progress_pub.publish(msg);
    if (!ros::ok()) stop = true;
  };
  // ros::ok() turns false on Ctrl-C / rosnode kill; the run then checkpoints.
  ros::AsyncSpinner spinner(1);
  spinner.start();
  std::thread watchdog([&stop] {
    while (ros::ok()) ros::WallDuration(0.1).sleep();
    stop = true;
  });
  int status = 0;
  bool finished = false;
  try {
    // Interrupted is fine too: the run checkpoints and resumes next time.
    finished = oril_learning::RunLearner(job, hooks, &stop);
  } catch (const std::exception& error) {
    ROS_FATAL("learner: %s", error.what());
    status = 1;
  }
  bool end_launch = false;
  private_nh.param("end_launch_when_done", end_launch, end_launch);
  if (finished && end_launch && EndParentLaunch()) {
    // roslaunch now stops every node, this one included, as after Ctrl-C:
    // a clean finish, not a "REQUIRED process has died".
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10);
    while (ros::ok() && ros::WallTime::now() < deadline) {
      ros::WallDuration(0.05).sleep();
    }
  }
  ros::shutdown();
  watchdog.join();
  return status;
}
