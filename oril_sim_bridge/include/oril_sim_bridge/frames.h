// The simulated robot's tf frame names. ROS-free: the URDF writer (core) and
// the message conversions share them. Several robots on one /tf prefix them
// by the suite's rule, oril_msgs/robot_frames.h (RobotFrame).
#ifndef ORIL_SIM_BRIDGE_FRAMES_H_
#define ORIL_SIM_BRIDGE_FRAMES_H_

#include <string>

namespace oril_sim_bridge {

constexpr char kWorldFrame[] = "world";
constexpr char kBaseFrame[] = "base_link";
constexpr char kToolFrame[] = "tool_frame";
constexpr char kCameraFrame[] = "camera_optical_frame";
// The optical frame of the optional second camera "side".
constexpr char kSideCameraFrame[] = "side_camera_optical_frame";
constexpr char kBasketFrame[] = "basket";
// The task's frames of progress (Simulator::ObjectPose / GoalPose).
constexpr char kObjectFrame[] = "object";
constexpr char kGoalFrame[] = "goal";

}  // namespace oril_sim_bridge

#endif  // ORIL_SIM_BRIDGE_FRAMES_H_
