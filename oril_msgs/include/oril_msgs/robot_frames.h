// The suite's one naming rule for several robots on one ROS graph. A robot
// lives in a namespace of its own ("/robot_1": its topics, its episode
// events) and names its tf frames with the namespace as tf_prefix
// ("robot_1/base_link") on the shared /tf and /tf_static. The simulator
// names its frames by it, the recorder routes messages by it, the converter
// finds a namespaced robot's frames by it and the policy node looks them up
// by it. Header-only and ROS-free, as sensor_msgs/image_encodings.h is.
#ifndef ORIL_MSGS_ROBOT_FRAMES_H_
#define ORIL_MSGS_ROBOT_FRAMES_H_

#include <string>

namespace oril_msgs {

// The robot id of a namespace or frame prefix: the name without the
// slashes around it ("/robot_1/" -> "robot_1", "/lab/robot_2" ->
// "lab/robot_2"); "" for the root ("" or "/").
inline std::string RobotId(const std::string& ns) {
  const size_t begin = ns.find_first_not_of('/');
  if (begin == std::string::npos) return "";
  const size_t end = ns.find_last_not_of('/');
  return ns.substr(begin, end - begin + 1);
}

// The robot's name of `frame`: "<id>/<frame>" (the frame's leading slashes
// dropped, tf2 style); the frame unchanged for the root namespace.
inline std::string RobotFrame(const std::string& ns, const std::string& frame) {
  const std::string id = RobotId(ns);
  if (id.empty()) return frame;
  const size_t first = frame.find_first_not_of('/');
  return id + "/" + (first == std::string::npos ? "" : frame.substr(first));
}

// Whether the resolved `topic` is in the robot's namespace
// ("/robot_1/joint_states" for "/robot_1"); never for the root.
inline bool IsRobotTopic(const std::string& ns, const std::string& topic) {
  const std::string id = RobotId(ns);
  return !id.empty() && topic.size() > id.size() + 2 &&
         topic.compare(0, id.size() + 2, "/" + id + "/") == 0;
}

// Whether `frame` is one of the robot `ns`'s ("robot_1/base_link", also
// tf1-style "/robot_1/base_link"); frames of no robot ("world") are not.
inline bool IsRobotFrame(const std::string& ns, const std::string& frame) {
  const std::string id = RobotId(ns);
  const std::string name =
      !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame;
  return !id.empty() && name.size() > id.size() + 1 &&
         name.compare(0, id.size() + 1, id + "/") == 0;
}

}  // namespace oril_msgs

#endif  // ORIL_MSGS_ROBOT_FRAMES_H_
