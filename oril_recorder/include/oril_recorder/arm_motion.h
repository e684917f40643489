// What the episode operator does to a real arm around an episode: switch
// the motion gates on after a START and off before an END (std_srvs/SetBool
// services, such as the policy node's and jaco_driver_bridge's ~enable), and
// send the arm home between episodes through the kinova-ros driver
// (in/start, since a stopped driver moves nothing, then in/home_arm, which
// returns once the arm is home). roscpp.
#ifndef ORIL_RECORDER_ARM_MOTION_H_
#define ORIL_RECORDER_ARM_MOTION_H_

#include <ros/ros.h>

#include <string>
#include <vector>

namespace oril_recorder {

class ArmMotion {
 public:
  // `gates`: SetBool services, switched in this order on, in reverse off;
  // `driver`: the driver's namespace ("" = no homing); `timeout` [s, wall]
  // to wait for a service to exist.
  ArmMotion(std::vector<std::string> gates, std::string driver, double timeout);

  bool has_gates() const { return !gates_.empty(); }
  bool homes() const { return !driver_.empty(); }

  // "" when every gate took it, else why not (one line per failing gate).
  // Off calls every gate even when one fails; on stops at the first
  // failure (the caller switches them off again).
  std::string SetGates(bool on);
  // "" when homed (or no driver is configured), else why not.
  std::string Home();

 private:
  std::vector<std::string> gates_;
  std::string driver_;
  double timeout_;
};

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_ARM_MOTION_H_
