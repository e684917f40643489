#include "oril_episodes/listener_wait.h"

#include <ros/console.h>
#include <ros/init.h>
#include <ros/master.h>
#include <ros/names.h>
#include <ros/network.h>
#include <ros/param.h>
#include <ros/this_node.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include <map>
#include <set>

namespace oril_episodes {
namespace {

using XmlRpc::XmlRpcValue;

// topic -> nodes, from one list of the master's getSystemState.
std::map<std::string, std::set<std::string>> ByTopic(XmlRpcValue& list) {
  std::map<std::string, std::set<std::string>> out;
  if (list.getType() != XmlRpcValue::TypeArray) return out;
  for (int i = 0; i < list.size(); ++i) {
    XmlRpcValue& entry = list[i];
    if (entry.getType() != XmlRpcValue::TypeArray || entry.size() < 2) {
      continue;
    }
    std::set<std::string>& nodes = out[static_cast<std::string>(entry[0])];
    for (int k = 0; k < entry[1].size(); ++k) {
      nodes.insert(static_cast<std::string>(entry[1][k]));
    }
  }
  return out;
}

// Each topic `publisher` (a resolved node name) is connected on, with the
// nodes at the other end (its own getBusInfo).
std::map<std::string, std::set<std::string>> OutgoingConnections(
    const std::string& publisher) {
  std::map<std::string, std::set<std::string>> by_topic;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(NodeUri(publisher), host, port)) return by_topic;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpcValue args, result;
  args[0] = ros::this_node::getName();
  if (!client.execute("getBusInfo", args, result) ||
      result.getType() != XmlRpcValue::TypeArray || result.size() < 3) {
    return by_topic;
  }
  // Each entry: [id, other node, direction (o = out), transport, topic,
  // connected].
  XmlRpcValue& connections = result[2];
  for (int i = 0; i < connections.size(); ++i) {
    XmlRpcValue& c = connections[i];
    if (c.getType() != XmlRpcValue::TypeArray || c.size() < 5) continue;
    if (static_cast<std::string>(c[2]) == "o") {
      by_topic[static_cast<std::string>(c[4])].insert(
          static_cast<std::string>(c[1]));
    }
  }
  return by_topic;
}

}  // namespace

std::string NodeUri(const std::string& node) {
  XmlRpcValue request, response, payload;
  request[0] = ros::this_node::getName();
  request[1] = node;
  if (!ros::master::execute("lookupNode", request, response, payload, false) ||
      payload.getType() != XmlRpcValue::TypeString) {
    return "";
  }
  return static_cast<std::string>(payload);
}

std::vector<std::string> MissingListeners(const Listeners& listeners) {
  std::vector<std::string> missing;
  XmlRpcValue request, response, state;
  request[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", request, response, state,
                            false) ||
      state.getType() != XmlRpcValue::TypeArray || state.size() < 2) {
    return {"the master does not answer getSystemState"};
  }
  const auto publishers = ByTopic(state[0]);
  const auto subscribers = ByTopic(state[1]);
  const auto has = [](const std::map<std::string, std::set<std::string>>& map,
                      const std::string& topic, const std::string& node) {
    const auto found = map.find(topic);
    return found != map.end() && found->second.count(node) > 0;
  };
  // One bus-info query per publisher, however many topics it serves.
  std::map<std::string, std::map<std::string, std::set<std::string>>> bus;
  const auto connected = [&](const std::string& publisher,
                             const std::string& topic,
                             const std::string& subscriber) {
    auto found = bus.find(publisher);
    if (found == bus.end()) {
      found = bus.emplace(publisher, OutgoingConnections(publisher)).first;
    }
    return has(found->second, topic, subscriber);
  };

  if (!listeners.recorder.empty()) {
    const std::string recorder = ros::names::resolve(listeners.recorder);
    std::vector<std::string> topics;
    if (!ros::param::get(recorder + "/topics", topics)) {
      missing.push_back("recorder " + recorder +
                        " is not running (no parameter " + recorder +
                        "/topics)");
      topics.clear();
    }
    topics.push_back(listeners.episode_topic);
    for (const std::string& name : topics) {
      // The recorder's relative topics resolve in its namespace, as ours.
      const std::string topic = ros::names::resolve(name);
      if (!has(subscribers, topic, recorder)) {
        missing.push_back("recorder " + recorder + " has not subscribed to " +
                          topic);
        continue;
      }
      const auto found = publishers.find(topic);
      if (found == publishers.end()) continue;  // nobody publishes it yet
      for (const std::string& publisher : found->second) {
        if (!connected(publisher, topic, recorder)) {
          missing.push_back("recorder " + recorder + " is not connected to " +
                            publisher + " on " + topic);
        }
      }
    }
  }
  const std::string command = ros::names::resolve(listeners.command_topic);
  const std::string listener =
      listeners.command_listener.empty()
          ? std::string()
          : ros::names::resolve(listeners.command_listener);
  for (const std::string& name : listeners.actors) {
    const std::string actor = ros::names::resolve(name);
    if (!has(publishers, command, actor)) {
      missing.push_back("actor " + actor + " has not advertised " + command +
                        " (not running?)");
    } else if (!listener.empty() && !connected(actor, command, listener)) {
      missing.push_back("actor " + actor + "'s " + command +
                        " is not connected to " + listener);
    }
  }
  return missing;
}

std::vector<std::string> WaitForListeners(const Listeners& listeners,
                                          double timeout,
                                          const std::string& who) {
  const ros::WallTime start = ros::WallTime::now();
  ros::WallTime next_note = start + ros::WallDuration(5.0);
  std::vector<std::string> missing = MissingListeners(listeners);
  while (!missing.empty() && ros::ok()) {
    std::string text;
    for (const std::string& line : missing) text += "\n  " + line;
    const ros::WallTime now = ros::WallTime::now();
    if ((now - start).toSec() > timeout) {
      ROS_ERROR(
          "%s: no episode started: after %.0f s (~wait_timeout) these "
          "are still not listening:%s",
          who.c_str(), timeout, text.c_str());
      return missing;
    }
    if (now > next_note) {
      ROS_INFO("%s: waiting for:%s", who.c_str(), text.c_str());
      next_note = now + ros::WallDuration(5.0);
    }
    ros::WallDuration(0.1).sleep();
    missing = MissingListeners(listeners);
  }
  return missing;
}

}  // namespace oril_episodes
