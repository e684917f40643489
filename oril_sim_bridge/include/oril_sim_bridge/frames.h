// The simulated robot's tf frame names and the one rule that prefixes them
// for several robots on one /tf. ROS-free: the URDF writer (core) and the
// message conversions share them.
#ifndef ORIL_SIM_BRIDGE_FRAMES_H_
#define ORIL_SIM_BRIDGE_FRAMES_H_

#include <string>

namespace oril_sim_bridge {

constexpr char kWorldFrame[] = "world";
constexpr char kBaseFrame[] = "base_link";
constexpr char kToolFrame[] = "tool_frame";
constexpr char kCameraFrame[] = "camera_optical_frame";
constexpr char kBasketFrame[] = "basket";
// The task's frames of progress (Simulator::ObjectPose / GoalPose).
constexpr char kObjectFrame[] = "object";
constexpr char kGoalFrame[] = "goal";

// tf_prefix-style frame name for several robots on one /tf: "robot_1" (or
// "/robot_1/") and "base_link" give "robot_1/base_link"; an empty prefix
// leaves the frame as it is.
std::string PrefixedFrame(const std::string& prefix, const std::string& frame);

}  // namespace oril_sim_bridge

#endif  // ORIL_SIM_BRIDGE_FRAMES_H_
