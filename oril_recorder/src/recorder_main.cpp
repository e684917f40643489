// Episode recorder node: one bag per episode. See README.md.
#include <ros/ros.h>

#include <atomic>
#include <csignal>
#include <exception>

#include "oril_recorder/recorder_node.h"

namespace {

std::atomic<int> g_signal{0};

void OnSignal(int signal) { g_signal = signal; }

}  // namespace

int main(int argc, char** argv) {
  // Our own SIGINT/SIGTERM handling: the open bag must be closed first.
  ros::init(argc, argv, "recorder", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::unique_ptr<oril_recorder::RecorderNode> node;
  try {
    node = std::make_unique<oril_recorder::RecorderNode>(
        oril_recorder::LoadRecorderOptions(pnh), nh);
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("recorder cannot start: " << e.what());
    return 1;
  }
  while (g_signal == 0 && ros::ok()) ros::WallDuration(0.05).sleep();
  const int signal = g_signal;
  node->Shutdown(signal == SIGTERM  ? "recorder stopped by SIGTERM"
                 : signal == SIGINT ? "recorder stopped by SIGINT"
                                    : "recorder stopped by ROS shutdown");
  node.reset();
  ros::shutdown();
  return 0;
}
