// A URDF of the simulated arm, written from the compiled MuJoCo model so the
// two cannot disagree: the same link frames (MJCF bodies), joint names, axes,
// limits and the tool frame, with the arm's geoms as visuals for rviz.
// ROS-free.
#ifndef ORIL_SIM_BRIDGE_ARM_URDF_H_
#define ORIL_SIM_BRIDGE_ARM_URDF_H_

#include <mujoco/mujoco.h>

#include <string>

namespace oril_sim_bridge {

// URDF of the kinematic tree below body "base_link" (its root link) of `m`.
// Links carry oril_msgs::RobotFrame(frame_prefix, body name), as the
// bridge's tf does; joint names are never prefixed (joint_states names them
// plainly). A MuJoCo hinge with a reference angle (ref) becomes a URDF joint
// whose origin holds -ref about its axis, so joint_states positions mean the
// same in both. Throws std::invalid_argument if the model has no "base_link" or
// a joint the URDF cannot express (not a hinge at its body's origin).
std::string ArmUrdf(const mjModel* m, const std::string& frame_prefix = "");

}  // namespace oril_sim_bridge

#endif  // ORIL_SIM_BRIDGE_ARM_URDF_H_
