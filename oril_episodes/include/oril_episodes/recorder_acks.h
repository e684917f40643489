// The recorder's acknowledgements, as a source of episodes sees them: the
// recorder republishes every EpisodeEvent on its private `acks` topic once
// its writer has processed it. A source (the episode runner) that waits for
// the acknowledgement of each END before it starts the next episode keeps
// at most one episode ahead of the recorder (or ahead by its timeout), so a
// recorder that falls behind slows the source down instead of losing an
// episode's beginning.
#ifndef ORIL_EPISODES_RECORDER_ACKS_H_
#define ORIL_EPISODES_RECORDER_ACKS_H_

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <set>
#include <string>

#include "oril_episodes/acks_topic.h"

namespace oril_episodes {

class RecorderAcks {
 public:
  enum class Connection { kConnected, kNotAdvertised, kNotConnected };
  enum class Ack { kAcknowledged, kTimedOut, kRecorderGone };

  // `recorder`: the recorder's node name, resolved in the caller's
  // namespace. Subscribes at once (on a queue of its own), so the
  // connection is made while the caller waits for other things.
  explicit RecorderAcks(const std::string& recorder);
  RecorderAcks(const RecorderAcks&) = delete;
  RecorderAcks& operator=(const RecorderAcks&) = delete;

  // kNotAdvertised: the recorder publishes no acknowledgements (`rosbag
  // record`); kNotConnected: it does, but they did not reach us within
  // `timeout` [s, wall].
  Connection WaitForConnection(double timeout);

  // Waits until the recorder has acknowledged END of `episode_id`, at most
  // `timeout` [s, wall]; kRecorderGone as soon as it no longer publishes.
  // An acknowledgement counts once: it is forgotten when returned.
  Ack WaitForEnd(const std::string& episode_id, double timeout);

  // Takes in what has arrived, without waiting. For a caller that waits
  // seldom (a human-paced operator): the queue holds 100 acknowledgements,
  // and one recorder acknowledges every robot's events.
  void Poll();

  const std::string& topic() const { return topic_; }

 private:
  std::string topic_;
  ros::CallbackQueue queue_;  // before sub_: it must outlive the subscriber
  ros::Subscriber sub_;
  std::set<std::string> ended_;
};

}  // namespace oril_episodes

#endif  // ORIL_EPISODES_RECORDER_ACKS_H_
