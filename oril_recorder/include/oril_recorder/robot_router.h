// Multi-robot recording: which robot's episode a message belongs to, by the
// suite's naming rule (oril_msgs/robot_frames.h: topics in "/robot_1",
// frames "robot_1/base_link" on the shared /tf and /tf_static). ROS-free.
#ifndef ORIL_RECORDER_ROBOT_ROUTER_H_
#define ORIL_RECORDER_ROBOT_ROUTER_H_

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace oril_recorder {

class RobotRouter {
 public:
  // `namespaces`: resolved names ("/robot_1", "/lab/robot_2"). Throws
  // std::invalid_argument for the root or an empty namespace, a duplicate,
  // or one inside another (their topics would be ambiguous).
  explicit RobotRouter(const std::vector<std::string>& namespaces);

  size_t size() const { return namespaces_.size(); }
  // "/robot_1".
  const std::string& Namespace(size_t robot) const {
    return namespaces_.at(robot);
  }
  // The robot id: its namespace without the leading '/' ("robot_1"); also
  // the prefix of its frames.
  const std::string& Id(size_t robot) const { return ids_.at(robot); }

  // The robot whose namespace holds `topic` (resolved), e.g.
  // "/robot_1/joint_states" -> robot_1; nullopt for a topic outside every
  // robot's namespace (/tf, /clock).
  std::optional<size_t> RobotOfTopic(const std::string& topic) const;

  // The robots (sorted, unique) whose prefix one of `frames` carries
  // ("robot_1/base_link", also tf1-style "/robot_1/base_link"); frames of no
  // robot ("world", "map") name none.
  std::vector<size_t> RobotsOfFrames(
      const std::vector<std::string>& frames) const;

 private:
  std::vector<std::string> namespaces_;
  std::vector<std::string> ids_;
};

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_ROBOT_ROUTER_H_
