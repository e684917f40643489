// The kinova-ros driver's finger action (kinova_msgs/SetFingersPosition),
// through actionlib's ActionClient: one goal tracked at a time (a new goal
// replaces it, as the driver's SimpleActionServer preempts the old one),
// cancel of every goal, and the latest goal's state in words for
// diagnostics. Its callbacks run on the node handle's callback queue.
// Thread-safe; it takes no lock of its caller's in its callbacks, so it may
// be called with one held.
#ifndef ORIL_LEARNING_ROS_FINGER_ACTION_CLIENT_H_
#define ORIL_LEARNING_ROS_FINGER_ACTION_CLIENT_H_

#include <actionlib/client/action_client.h>
#include <ros/ros.h>

#include <array>
#include <cstdint>
#include <mutex>
#include <string>

#include "oril_msgs/kinova_finger_action.h"

namespace oril_learning {

class FingerActionClient {
 public:
  using Action = oril_msgs::kinova::SetFingersPositionAction;

  // `action`: the action's namespace, e.g.
  // "j2n6s300_driver/fingers_action/finger_positions".
  FingerActionClient(ros::NodeHandle& nh, const std::string& action);
  FingerActionClient(const FingerActionClient&) = delete;
  FingerActionClient& operator=(const FingerActionClient&) = delete;

  // A goal for finger1..finger3 [turns]; the previous goal is no longer
  // tracked (the server preempts it).
  void Send(const std::array<float, 3>& turns);
  // Cancels every goal of every client (actionlib's empty goal id), as a
  // stop must: a goal sent by an earlier run of the bridge moves them too.
  void CancelAll();

  // The latest goal's state: "none" before the first, actionlib's
  // communication state while it runs (PENDING, ACTIVE, ...), its terminal
  // state once done (SUCCEEDED, PREEMPTED, ABORTED, REJECTED, ...).
  std::string LatestState() const;
  bool ServerConnected();
  uint64_t goals_sent() const;
  const std::string& action() const { return action_; }

 private:
  using GoalHandle = actionlib::ClientGoalHandle<Action>;
  void OnTransition(uint64_t goal, GoalHandle handle);

  const std::string action_;
  std::mutex call_mutex_;  // serialises Send and CancelAll
  // Guards what the callbacks write; never held while calling actionlib
  // (its callbacks run under actionlib's own lock).
  mutable std::mutex state_mutex_;
  uint64_t goals_ = 0;
  std::string state_ = "none";
  actionlib::ActionClient<Action> client_;
  GoalHandle latest_;
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_ROS_FINGER_ACTION_CLIENT_H_
