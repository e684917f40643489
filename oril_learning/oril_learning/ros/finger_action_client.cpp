#include "oril_learning/ros/finger_action_client.h"

namespace oril_learning {

FingerActionClient::FingerActionClient(ros::NodeHandle& nh,
                                       const std::string& action)
    : action_(nh.resolveName(action)), client_(nh, action) {}

void FingerActionClient::Send(const std::array<float, 3>& turns) {
  oril_msgs::kinova::SetFingersPositionGoal goal;
  goal.fingers.finger1 = turns[0];
  goal.fingers.finger2 = turns[1];
  goal.fingers.finger3 = turns[2];
  std::lock_guard<std::mutex> calls(call_mutex_);
  uint64_t id = 0;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    id = ++goals_;
    state_ = "sent";
  }
  latest_ = client_.sendGoal(
      goal, [this, id](GoalHandle handle) { OnTransition(id, handle); });
}

void FingerActionClient::CancelAll() {
  std::lock_guard<std::mutex> calls(call_mutex_);
  client_.cancelAllGoals();
}

void FingerActionClient::OnTransition(uint64_t goal, GoalHandle handle) {
  // Runs under actionlib's lock: read the handle, take only our state lock.
  const actionlib::CommState comm = handle.getCommState();
  std::string state = comm.toString();
  if (comm == actionlib::CommState::DONE) {
    state = handle.getTerminalState().toString();
  }
  std::lock_guard<std::mutex> lock(state_mutex_);
  if (goal == goals_) state_ = state;
}

std::string FingerActionClient::LatestState() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return state_;
}

bool FingerActionClient::ServerConnected() {
  return client_.isServerConnected();
}

uint64_t FingerActionClient::goals_sent() const {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return goals_;
}

}  // namespace oril_learning
