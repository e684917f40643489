// Arm kinematics on a private copy of a task scene: tool pose and
// damped-least-squares Cartesian -> joint velocity mapping through MuJoCo's
// Jacobians. Used by the scripted agents and to find the home pose.
#ifndef ORIL_SIM_BRIDGE_KINEMATICS_H_
#define ORIL_SIM_BRIDGE_KINEMATICS_H_

#include <array>

#include "oril_sim_bridge/mujoco_model.h"
#include "oril_sim_bridge/scene.h"

namespace oril_sim_bridge {

class Kinematics {
 public:
  explicit Kinematics(Task task);

  // Sets the 9 joint positions [rad] and updates the kinematics.
  void SetJoints(const std::array<double, kNumJoints>& q);
  // Tool frame (site `tool_frame`) position [m] and rotation (row-major).
  const double* ToolPosition() const;
  const double* ToolRotation() const;
  // Yaw [rad] of the tool x axis (closing direction) in the world.
  double ToolYaw() const;

  // Arm joint velocities [rad/s] realising a tool twist (linear [m/s],
  // angular [rad/s], world frame), uniformly scaled to the joint limits.
  std::array<double, kNumArmJoints> ArmVelocities(const double linear[3],
                                                  const double angular[3]);
  // Twist that drives the tool to `position` with its z axis pointing down
  // and its x axis at `yaw`: P control with speed caps.
  static void PointDownTwist(const double* tool_pos, const double* tool_rot,
                             const double position[3], double yaw,
                             double linear[3], double angular[3],
                             double max_speed = 0.15);

 private:
  MujocoModel model_;
  int site_ = -1;
  std::array<int, kNumJoints> qpos_adr_{};
  std::array<int, kNumJoints> dof_adr_{};
};

}  // namespace oril_sim_bridge

#endif  // ORIL_SIM_BRIDGE_KINEMATICS_H_
