#include "oril_recorder/robot_router.h"

#include <oril_msgs/robot_frames.h>

#include <algorithm>
#include <stdexcept>

namespace oril_recorder {
namespace {

bool StartsWith(const std::string& text, const std::string& prefix) {
  return text.size() > prefix.size() &&
         text.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace

RobotRouter::RobotRouter(const std::vector<std::string>& namespaces) {
  for (const std::string& given : namespaces) {
    std::string ns = given;
    while (ns.size() > 1 && ns.back() == '/') ns.pop_back();
    if (ns.empty() || ns == "/" || ns[0] != '/') {
      throw std::invalid_argument(
          "robot namespace '" + given +
          "' must be a resolved name below the root, e.g. /robot_1");
    }
    for (const std::string& other : namespaces_) {
      if (other == ns || StartsWith(ns + "/", other + "/") ||
          StartsWith(other + "/", ns + "/")) {
        throw std::invalid_argument("robot namespaces '" + other + "' and '" +
                                    ns + "' overlap: each robot needs its own");
      }
    }
    namespaces_.push_back(ns);
    ids_.push_back(oril_msgs::RobotId(ns));
  }
}

std::optional<size_t> RobotRouter::RobotOfTopic(
    const std::string& topic) const {
  for (size_t i = 0; i < namespaces_.size(); ++i) {
    if (oril_msgs::IsRobotTopic(namespaces_[i], topic)) return i;
  }
  return std::nullopt;
}

std::vector<size_t> RobotRouter::RobotsOfFrames(
    const std::vector<std::string>& frames) const {
  std::vector<size_t> robots;
  for (const std::string& frame : frames) {
    for (size_t i = 0; i < ids_.size(); ++i) {
      if (oril_msgs::IsRobotFrame(ids_[i], frame)) robots.push_back(i);
    }
  }
  std::sort(robots.begin(), robots.end());
  robots.erase(std::unique(robots.begin(), robots.end()), robots.end());
  return robots;
}

}  // namespace oril_recorder
