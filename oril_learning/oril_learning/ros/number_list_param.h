// A ROS parameter that is a list of numbers, as rosparam loads it from
// YAML (ints and doubles, .inf) or as `rosrun ... _name:=[1, 2]` sets it
// (a string).
#ifndef ORIL_LEARNING_ROS_NUMBER_LIST_PARAM_H_
#define ORIL_LEARNING_ROS_NUMBER_LIST_PARAM_H_

#include <ros/node_handle.h>

#include <string>
#include <vector>

namespace oril_learning {

// The list, or `fallback` when the parameter is absent. Throws
// std::invalid_argument naming the parameter (and `unit`, e.g. "[rad/s]")
// when it is there but not such a list, or when `size` > 0 and the list
// has another length.
std::vector<double> NumberListParam(const ros::NodeHandle& nh,
                                    const std::string& name,
                                    const std::vector<double>& fallback,
                                    const std::string& unit, size_t size = 0);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_ROS_NUMBER_LIST_PARAM_H_
