// `rosrun oril_sim_bridge episode_runner_node`: runs N episodes through the
// bridge's reset service (episode_runner.h); its parameters are the
// runner's options (~task, ~episodes, ~mix, ~report_dir, ...).
#include <ros/ros.h>

#include <exception>
#include <memory>

#include "oril_sim_bridge/episode_runner.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "episode_runner");
  ros::NodeHandle nh, pnh("~");
  std::unique_ptr<oril_sim_bridge::EpisodeRunner> runner;
  try {
    runner = std::make_unique<oril_sim_bridge::EpisodeRunner>(
        nh, oril_sim_bridge::LoadRunnerOptions(pnh));
  } catch (const std::exception& error) {
    ROS_FATAL("episode_runner: %s", error.what());
    return 1;
  }
  return runner->Run() ? 0 : 1;
}
