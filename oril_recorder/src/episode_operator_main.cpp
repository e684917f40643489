// episode_operator: starts and ends episodes on a real robot. Services
// ~start (oril_recorder/StartEpisode) and ~end (oril_recorder/EndEpisode)
// publish oril_msgs/EpisodeEvent on `episode`; a START waits until the
// recorder and the actors listen, and until the recorder has acknowledged
// the last END. See README.md.
#include <oril_msgs/EpisodeEvent.h>
#include <oril_recorder/EndEpisode.h>
#include <oril_recorder/StartEpisode.h>
#include <ros/ros.h>

#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "oril_recorder/episode_event_msg.h"
#include "oril_recorder/episode_operator.h"
#include "oril_recorder/listener_wait.h"
#include "oril_recorder/recorder_acks.h"

namespace {

constexpr int kQueueSize = 10;

int64_t NowNs() { return static_cast<int64_t>(ros::Time::now().toNSec()); }

// Makes a START wait for the recorder's acknowledgement of the last END
// (its ~acks), so that no episode starts while the recorder is still behind
// on the last one: the new episode's beginning could be lost to it. A
// recorder without acknowledgements (`rosbag record`) is not waited for.
class LastEndAckWait {
 public:
  LastEndAckWait(const std::string& recorder, double timeout,
                 double connect_timeout)
      : recorder_(recorder.empty() ? "" : ros::names::resolve(recorder)),
        timeout_(timeout),
        connect_timeout_(connect_timeout) {
    // Subscribed now, so it connects before the first START.
    if (!recorder_.empty() && timeout > 0) {
      acks_ = std::make_unique<oril_recorder::RecorderAcks>(recorder_);
    }
  }

  // END of `episode_id` was published; also notes which recorder process
  // it went to, since a restarted recorder never acknowledges it.
  void RememberEnd(const std::string& episode_id) {
    end_id_ = episode_id;
    end_recorder_uri_ = oril_recorder::NodeUri(recorder_);
  }

  // "" when a START may go ahead, else why not. The END is forgotten
  // either way, so a refused START can be repeated at once.
  std::string WaitForLastEndAck() {
    if (!acks_ || !Connected()) return "";
    const std::string id = end_id_;
    end_id_.clear();
    if (id.empty()) return "";
    if (oril_recorder::NodeUri(recorder_) != end_recorder_uri_) {
      ROS_WARN_STREAM("recorder " << recorder_ << " restarted after END of "
                                  << id << ", so it cannot acknowledge it;"
                                  << " not waiting for it");
      return "";
    }
    using Ack = oril_recorder::RecorderAcks::Ack;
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

  // Takes in the acknowledgements that arrived meanwhile (from a timer).
  void Poll() {
    if (acks_) acks_->Poll();
  }

 private:
  using Connection = oril_recorder::RecorderAcks::Connection;

  // Asked at every START (a recorder may come, go or be replaced by
  // `rosbag record`); said once per change of the answer.
  bool Connected() {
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

  std::string recorder_;  // resolved; "" = none
  double timeout_;
  double connect_timeout_;
  std::unique_ptr<oril_recorder::RecorderAcks> acks_;
  std::optional<Connection> last_connection_;
  std::string end_id_;  // the last END, until the next START
  std::string end_recorder_uri_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "episode_operator");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::string prefix = "episode";
  std::string task;
  std::string source = "teleop";
  std::string dir;
  pnh.param("id_prefix", prefix, prefix);
  pnh.param("task", task, task);
  pnh.param("source", source, source);
  pnh.param("dir", dir, dir);
  // Nobody misses the start of an episode: a START waits (up to
  // ~wait_timeout) until the recorder and the actors listen.
  oril_recorder::Listeners listeners;
  listeners.recorder = "/recorder";
  listeners.episode_topic = "episode";
  listeners.command_topic = "command";
  double wait_timeout = 10.0;  // [s, wall]
  pnh.param("wait_for_recorder", listeners.recorder, listeners.recorder);
  pnh.param("wait_for_actors", listeners.actors, listeners.actors);
  pnh.param("command_topic", listeners.command_topic, listeners.command_topic);
  pnh.param("command_listener", listeners.command_listener,
            listeners.command_listener);
  pnh.param("wait_timeout", wait_timeout, wait_timeout);
  double ack_timeout = 10.0;  // [s, wall]; 0 = never wait
  pnh.param("recorder_ack_timeout", ack_timeout, ack_timeout);
  LastEndAckWait last_end(listeners.recorder, ack_timeout, wait_timeout);
  ros::WallTimer poll_acks = nh.createWallTimer(
      ros::WallDuration(0.5),
      [&last_end](const ros::WallTimerEvent&) { last_end.Poll(); });
  oril_recorder::EpisodeOperator op(
      prefix, task, source,
      dir.empty() ? 0 : oril_recorder::NextEpisodeNumber(dir, prefix));

  ros::Publisher pub =
      nh.advertise<oril_msgs::EpisodeEvent>("episode", kQueueSize);
  auto reply = [&pub](const oril_recorder::OperatorResult& r, auto* res) {
    res->ok = r.ok;
    res->message = r.message;
    res->episode_id = r.event.episode_id;
    if (r.ok) {
      pub.publish(oril_recorder::ToEpisodeEventMsg(r.event));
      ROS_INFO_STREAM(r.message);
    } else {
      ROS_WARN_STREAM("refused: " << r.message);
    }
    return true;
  };
  ros::ServiceServer start =
      pnh.advertiseService<oril_recorder::StartEpisode::Request,
                           oril_recorder::StartEpisode::Response>(
          "start", [&](oril_recorder::StartEpisode::Request& req,
                       oril_recorder::StartEpisode::Response& res) {
            const std::vector<std::string> missing =
                oril_recorder::WaitForListeners(listeners, wait_timeout,
                                                "episode_operator");
            oril_recorder::OperatorResult refused;
            if (!missing.empty()) {
              std::string text;
              for (const std::string& line : missing) {
                text += (text.empty() ? "" : "; ") + line;
              }
              refused.message = "not started, not everyone listens: " + text;
              return reply(refused, &res);
            }
            // Not while an episode runs: that START is refused anyway.
            if (op.running().empty()) {
              const std::string behind = last_end.WaitForLastEndAck();
              if (!behind.empty()) {
                refused.message = "not started: " + behind;
                return reply(refused, &res);
              }
            }
            return reply(
                op.Start(req.episode_id, req.task, req.source, NowNs()), &res);
          });
  ros::ServiceServer end =
      pnh.advertiseService<oril_recorder::EndEpisode::Request,
                           oril_recorder::EndEpisode::Response>(
          "end", [&](oril_recorder::EndEpisode::Request& req,
                     oril_recorder::EndEpisode::Response& res) {
            const oril_recorder::OperatorResult r =
                op.End(req.outcome, req.source, NowNs());
            if (r.ok) last_end.RememberEnd(r.event.episode_id);
            return reply(r, &res);
          });
  ROS_INFO_STREAM("episode operator ready: " << start.getService() << ", "
                                             << end.getService());
  ros::spin();
  return 0;
}
