// `rosrun oril_learning oril_learning_kinova_stand_in _driver:=...`: the
// tests' stand-in for the kinova-ros driver (kinova_stand_in.h) as a node,
// for rostests that drive it with stock tools.
#include <ros/ros.h>

#include "kinova_stand_in.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "kinova_stand_in");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::string driver = "j2n6s300_driver";
  pnh.param("driver", driver, driver);
  double rate = 50.0;
  pnh.param("state_rate", rate, rate);
  oril_learning::KinovaStandIn stand_in(nh, driver, rate);
  ROS_INFO("kinova_stand_in: playing the driver under %s", driver.c_str());
  ros::waitForShutdown();
  return 0;
}
