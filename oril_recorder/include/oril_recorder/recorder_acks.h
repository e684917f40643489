// The recorder's acknowledgements, as a source of episodes sees them: the
// recorder republishes every EpisodeEvent on its private `events` topic once
// its writer has handled it. A source (the episode runner) that waits for
// the acknowledgement of each END before it starts the next episode can
// never outrun the recorder, whatever delays the recorder or its connection:
// the backlog is bounded by one episode instead of growing with each.
#ifndef ORIL_RECORDER_RECORDER_ACKS_H_
#define ORIL_RECORDER_RECORDER_ACKS_H_

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <set>
#include <string>

namespace oril_recorder {

// Private topic of the recorder's acknowledgements (oril_msgs/EpisodeEvent,
// latched).
constexpr char kRecorderEventsTopic[] = "events";

class RecorderAcks {
 public:
  // `recorder`: the recorder's node name, resolved in the caller's
  // namespace. Subscribes at once (on a queue of its own), so the
  // connection is made while the caller waits for other things.
  explicit RecorderAcks(const std::string& recorder);

  // True once acknowledgements reach us; false when the recorder does not
  // advertise them (`rosbag record`) or they do not connect within
  // `timeout` [s, wall].
  bool Connect(double timeout);

  // Waits until the recorder has acknowledged END of `episode_id`, at most
  // `timeout` [s, wall]. True if it has.
  bool WaitForEnd(const std::string& episode_id, double timeout);

  const std::string& topic() const { return topic_; }

 private:
  std::string topic_;
  ros::CallbackQueue queue_;  // before sub_: it must outlive the subscriber
  ros::Subscriber sub_;
  std::set<std::string> ended_;
};

}  // namespace oril_recorder

#endif  // ORIL_RECORDER_RECORDER_ACKS_H_
