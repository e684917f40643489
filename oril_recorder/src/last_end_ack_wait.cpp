#include "oril_recorder/last_end_ack_wait.h"

#include <ros/ros.h>

#include <sstream>

#include "oril_episodes/listener_wait.h"

namespace oril_recorder {

LastEndAckWait::LastEndAckWait(const std::string& recorder, double timeout,
                               double connect_timeout)
    : recorder_(recorder.empty() ? "" : ros::names::resolve(recorder)),
      timeout_(timeout),
      connect_timeout_(connect_timeout) {
  // Subscribed now, so it connects before the first START.
  if (!recorder_.empty() && timeout > 0) {
    acks_ = std::make_unique<oril_episodes::RecorderAcks>(recorder_);
  }
}

void LastEndAckWait::RememberEnd(const std::string& episode_id) {
  end_id_ = episode_id;
  end_recorder_uri_ = oril_episodes::NodeUri(recorder_);
}

std::string LastEndAckWait::WaitForLastEndAck() {
  if (!acks_ || !Connected()) return "";
  const std::string id = end_id_;
  end_id_.clear();
  if (id.empty()) return "";
  if (oril_episodes::NodeUri(recorder_) != end_recorder_uri_) {
    ROS_WARN_STREAM("recorder " << recorder_ << " restarted after END of " << id
                                << ", so it cannot acknowledge it;"
                                << " not waiting for it");
    return "";
  }
  using Ack = oril_episodes::RecorderAcks::Ack;
  switch (acks_->WaitForEnd(id, timeout_)) {
    case Ack::kAcknowledged:
      return "";
    case Ack::kTimedOut: {
      std::ostringstream why;
      why << "recorder " << recorder_ << " has not acknowledged END of " << id
          << " within " << timeout_
          << " s (it is behind); start again to start anyway";
      return why.str();
    }
    case Ack::kRecorderGone:
      break;
  }
  return "recorder " + recorder_ + " is gone (nobody publishes " +
         acks_->topic() + ") before acknowledging END of " + id;
}

void LastEndAckWait::Poll() {
  if (acks_) acks_->Poll();
}

bool LastEndAckWait::Connected() {
  const Connection now = acks_->WaitForConnection(connect_timeout_);
  if (now != last_connection_) {
    last_connection_ = now;
    switch (now) {
      case Connection::kConnected:
        ROS_INFO_STREAM("each START waits (at most "
                        << timeout_ << " s) for the recorder's "
                        << "acknowledgement of the last END on "
                        << acks_->topic());
        break;
      case Connection::kNotAdvertised:
        ROS_INFO_STREAM("recorder "
                        << recorder_ << " publishes no acknowledgements ("
                        << acks_->topic() << "); STARTs do not wait for it");
        break;
      case Connection::kNotConnected:
        ROS_WARN_STREAM("recorder " << recorder_ << " advertises "
                                    << acks_->topic()
                                    << ", but it did not connect within "
                                    << connect_timeout_
                                    << " s; this START does not wait for it");
        break;
    }
  }
  return now == Connection::kConnected;
}

}  // namespace oril_recorder
