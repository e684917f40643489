// episode_operator: starts and ends episodes on a real robot. Services
// ~start (oril_recorder/StartEpisode) and ~end (oril_recorder/EndEpisode)
// publish oril_msgs/EpisodeEvent on `episode`; a START waits until the
// recorder and the actors listen. See README.md.
#include <oril_msgs/EpisodeEvent.h>
#include <oril_recorder/EndEpisode.h>
#include <oril_recorder/StartEpisode.h>
#include <ros/ros.h>

#include "oril_recorder/episode_event_msg.h"
#include "oril_recorder/episode_operator.h"
#include "oril_recorder/listener_wait.h"

namespace {

constexpr int kQueueSize = 10;

int64_t NowNs() { return static_cast<int64_t>(ros::Time::now().toNSec()); }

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
            if (!missing.empty()) {
              std::string text;
              for (const std::string& line : missing) {
                text += (text.empty() ? "" : "; ") + line;
              }
              res.ok = false;
              res.message = "not started, not everyone listens: " + text;
              ROS_WARN_STREAM("refused: " << res.message);
              return true;
            }
            return reply(
                op.Start(req.episode_id, req.task, req.source, NowNs()), &res);
          });
  ros::ServiceServer end =
      pnh.advertiseService<oril_recorder::EndEpisode::Request,
                           oril_recorder::EndEpisode::Response>(
          "end", [&](oril_recorder::EndEpisode::Request& req,
                     oril_recorder::EndEpisode::Response& res) {
            return reply(op.End(req.outcome, req.source, NowNs()), &res);
          });
  ROS_INFO_STREAM("episode operator ready: " << start.getService() << ", "
                                             << end.getService());
  ros::spin();
  return 0;
}
