// Checks a joint-space velocity command (names + velocities, as carried by
// oril_msgs/ActionCommand) and maps it onto the simulator's joint order.
// ROS-free so it is tested without a master.
#ifndef ORIL_SIM_BRIDGE_COMMAND_H_
#define ORIL_SIM_BRIDGE_COMMAND_H_

#include <string>
#include <vector>

#include "oril_sim_bridge/simulator.h"

namespace oril_sim_bridge {

// Fills `velocity` [rad/s] in kJointNames order: named joints get their
// value clipped to the joint's limit, joints not named get 0. Returns ""
// when the command is valid, else the problem (unknown or duplicated name,
// lengths that differ, a non-finite value); `velocity` is then all zero.
std::string ParseCommand(const std::vector<std::string>& names,
                         const std::vector<double>& velocities,
                         JointVector* velocity);

}  // namespace oril_sim_bridge

#endif  // ORIL_SIM_BRIDGE_COMMAND_H_
