#include "oril_episodes/recorder_acks.h"

#include <oril_msgs/EpisodeEvent.h>
#include <ros/master.h>

namespace oril_episodes {
namespace {

constexpr double kPollS = 0.01;  // [s, wall]

bool Advertised(const std::string& topic) {
  ros::master::V_TopicInfo topics;
  if (!ros::master::getTopics(topics)) return false;
  for (const ros::master::TopicInfo& info : topics) {
    if (info.name == topic) return true;
  }
  return false;
}

}  // namespace

RecorderAcks::RecorderAcks(const std::string& recorder)
    : topic_(ros::names::append(ros::names::resolve(recorder), kAcksTopic)) {
  ros::SubscribeOptions ops;
  ops.init<oril_msgs::EpisodeEvent>(
      topic_, 100, [this](const oril_msgs::EpisodeEvent::ConstPtr& event) {
        if (event->event == oril_msgs::EpisodeEvent::END) {
          ended_.insert(event->episode_id);
        }
      });
  ops.callback_queue = &queue_;
  ops.transport_hints = ros::TransportHints().tcpNoDelay();
  sub_ = ros::NodeHandle().subscribe(ops);
}

RecorderAcks::Connection RecorderAcks::WaitForConnection(double timeout) {
  if (!Advertised(topic_)) return Connection::kNotAdvertised;
  const ros::WallTime deadline =
      ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && sub_.getNumPublishers() == 0 &&
         ros::WallTime::now() < deadline) {
    ros::WallDuration(kPollS).sleep();
  }
  return sub_.getNumPublishers() > 0 ? Connection::kConnected
                                     : Connection::kNotConnected;
}

RecorderAcks::Ack RecorderAcks::WaitForEnd(const std::string& episode_id,
                                           double timeout) {
  const ros::WallTime deadline =
      ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && ended_.count(episode_id) == 0 &&
         sub_.getNumPublishers() > 0 && ros::WallTime::now() < deadline) {
    queue_.callAvailable(ros::WallDuration(kPollS));
  }
  // What arrived last, also from a recorder that has just gone.
  queue_.callAvailable();
  if (ended_.erase(episode_id) > 0) return Ack::kAcknowledged;
  return sub_.getNumPublishers() == 0 ? Ack::kRecorderGone : Ack::kTimedOut;
}

void RecorderAcks::Poll() { queue_.callAvailable(); }

}  // namespace oril_episodes
