// Who must be listening before an episode starts, asked of the ROS graph
// itself: the master for subscriptions, each publisher's own bus info for
// connections (a subscription the master knows of may not be connected yet,
// and whatever is published before the connection is lost to it). The
// episode runner (simulation) and the episode operator (a real robot) wait
// on this before a START, so that the first episode after start-up is
// recorded whole.
#ifndef ORIL_EPISODES_LISTENER_WAIT_H_
#define ORIL_EPISODES_LISTENER_WAIT_H_

#include <string>
#include <vector>

namespace oril_episodes {

struct Listeners {
  // A recorder node ("" = none): it must have subscribed to every topic of
  // its ~topics parameter (and `episode_topic`), and be connected to every
  // current publisher of each.
  std::string recorder;
  std::string episode_topic;
  // Acting nodes (a scripted agent, a policy node, a teleop node): each
  // must have advertised `command_topic` and, when `command_listener` is
  // set (the simulator, a driver bridge), be connected to it on that topic.
  std::vector<std::string> actors;
  std::string command_topic;
  std::string command_listener;
};

// The XML-RPC URI of `node` (a resolved name) as the master knows it; ""
// when it is not running. A restarted node gets a new one.
std::string NodeUri(const std::string& node);

// What is missing now, one line each ("recorder /recorder is not connected
// to /sim_bridge on /joint_states"); empty when everyone listens.
std::vector<std::string> MissingListeners(const Listeners& listeners);

// Polls MissingListeners until nobody is missing or `timeout` [s, wall]
// passes (then a ROS_ERROR from `who` names each missing listener); notes
// who it waits for every 5 s. Returns who is still missing (empty: go).
std::vector<std::string> WaitForListeners(const Listeners& listeners,
                                          double timeout,
                                          const std::string& who);

}  // namespace oril_episodes

#endif  // ORIL_EPISODES_LISTENER_WAIT_H_
