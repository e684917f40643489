// Drives N episodes through the bridge's reset service with a mix of
// sources, waits for each END, and reports success per source; with
// ~report_dir it also writes the evaluation report (ground-truth return,
// success, length per episode; mean +/- std).
#include <oril_msgs/EpisodeEvent.h>
#include <oril_msgs/ResetEpisode.h>
#include <oril_msgs/TaskStatus.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>

#include "oril_recorder/evaluation_report.h"
#include "oril_recorder/listener_wait.h"
#include "oril_recorder/recorder_acks.h"
#include "oril_sim_bridge/episode_plan.h"
#include "oril_sim_bridge/msg_conversion.h"
#include "oril_sim_bridge/scripted_agents.h"

namespace oril_sim_bridge {
namespace {

struct RunnerOptions {
  std::string task = "reach";
  int episodes = 10;
  int base_seed = 0;
  int episode_length = 0;  // 0: keep the bridge's
  std::string bridge = "sim_bridge";
  double episode_timeout = 600.0;  // [s, wall]
  bool shutdown_when_done = true;
  std::map<std::string, double> mix = {{"scripted/expert", 1.0}};
  std::string report_dir;    // "" = no evaluation report
  std::string report_label;  // "" = the sources of the mix
  // Before the first reset (listener_wait.h): the recorder subscribed to,
  // and connected on, every topic it records; each actor's command
  // connected to the bridge. Waited for up to wait_timeout, then
  // start_delay.
  std::string wait_for_recorder;  // "" = no recorder
  std::vector<std::string> wait_for_actors;
  double wait_timeout = 60.0;   // [s, wall]
  double start_delay = 0.0;     // [s, wall]
  double shutdown_delay = 0.0;  // [s, wall] after the last END
  // [s, wall] between an END and the next reset, so that a recorder which
  // is behind files the END before the next episode's first messages (for
  // a recorder without acknowledgements, `rosbag record`).
  double reset_delay = 0.0;
  // [s, wall] After each END, wait at most this long for the recorder's
  // acknowledgement of it (<wait_for_recorder>/acks, oril_recorder) before
  // the next reset, so a recorder that falls behind slows the runner down
  // instead of losing an episode's beginning. Only when the recorder
  // publishes acknowledgements; 0 = never wait.
  double recorder_ack_timeout = 10.0;
};

RunnerOptions LoadOptions(ros::NodeHandle& pnh) {
  RunnerOptions o;
  pnh.param("task", o.task, o.task);
  pnh.param("episodes", o.episodes, o.episodes);
  pnh.param("base_seed", o.base_seed, o.base_seed);
  pnh.param("episode_length", o.episode_length, o.episode_length);
  pnh.param("bridge", o.bridge, o.bridge);
  pnh.param("episode_timeout", o.episode_timeout, o.episode_timeout);
  pnh.param("shutdown_when_done", o.shutdown_when_done, o.shutdown_when_done);
  pnh.param("report_dir", o.report_dir, o.report_dir);
  pnh.param("report_label", o.report_label, o.report_label);
  pnh.param("wait_for_recorder", o.wait_for_recorder, o.wait_for_recorder);
  pnh.param("wait_for_actors", o.wait_for_actors, o.wait_for_actors);
  pnh.param("wait_timeout", o.wait_timeout, o.wait_timeout);
  pnh.param("start_delay", o.start_delay, o.start_delay);
  pnh.param("shutdown_delay", o.shutdown_delay, o.shutdown_delay);
  pnh.param("reset_delay", o.reset_delay, o.reset_delay);
  pnh.param("recorder_ack_timeout", o.recorder_ack_timeout,
            o.recorder_ack_timeout);
  if (!(o.recorder_ack_timeout >= 0.0)) {
    throw std::invalid_argument("~recorder_ack_timeout must be >= 0 [s]");
  }
  // ~mix: a list of {source: <string>, fraction: <number>} (sources hold
  // '/', which a parameter map key cannot).
  XmlRpc::XmlRpcValue mix;
  if (pnh.getParam("mix", mix)) {
    if (mix.getType() != XmlRpc::XmlRpcValue::TypeArray || mix.size() == 0) {
      throw std::invalid_argument(
          "~mix must be a non-empty list of {source, fraction}");
    }
    o.mix.clear();
    for (int i = 0; i < mix.size(); ++i) {
      XmlRpc::XmlRpcValue& entry = mix[i];
      if (entry.getType() != XmlRpc::XmlRpcValue::TypeStruct ||
          !entry.hasMember("source") || !entry.hasMember("fraction") ||
          entry["source"].getType() != XmlRpc::XmlRpcValue::TypeString) {
        throw std::invalid_argument(
            "~mix[" + std::to_string(i) +
            "] must be {source: <string>, fraction: <number>}");
      }
      XmlRpc::XmlRpcValue& f = entry["fraction"];
      const double fraction = f.getType() == XmlRpc::XmlRpcValue::TypeInt
                                  ? static_cast<double>(static_cast<int>(f))
                                  : static_cast<double>(f);
      o.mix[static_cast<std::string>(entry["source"])] += fraction;
    }
  }
  if (o.episodes <= 0)
    throw std::invalid_argument("~episodes must be positive");
  if (o.report_label.empty()) {
    for (const auto& [source, fraction] : o.mix) {
      if (fraction <= 0) continue;
      o.report_label += (o.report_label.empty() ? "" : "+") + source;
    }
  }
  return o;
}

}  // namespace
}  // namespace oril_sim_bridge

int main(int argc, char** argv) {
  using oril_msgs::EpisodeEvent;
  ros::init(argc, argv, "episode_runner");
  ros::NodeHandle nh, pnh("~");
  oril_sim_bridge::RunnerOptions options;
  std::vector<std::string> plan;
  try {
    options = oril_sim_bridge::LoadOptions(pnh);
    plan = oril_sim_bridge::PlanSources(
        options.mix, options.episodes,
        static_cast<std::uint32_t>(options.base_seed));
    for (const auto& [source, fraction] : options.mix) {
      if (!oril_sim_bridge::IsScriptedSource(source)) {
        ROS_WARN(
            "episode_runner: no scripted agent acts for source '%s' (%.2f of "
            "episodes);"
            " another node must answer them",
            source.c_str(), fraction);
      }
    }
  } catch (const std::exception& error) {
    ROS_FATAL("episode_runner: %s", error.what());
    return 1;
  }
  std::string ended;
  int8_t outcome = EpisodeEvent::OUTCOME_UNKNOWN;
  std::map<std::string, ros::Time> starts;  // episode id -> START stamp
  ros::Time end_stamp;
  auto sub = nh.subscribe<EpisodeEvent>(
      oril_sim_bridge::kEpisodeTopic, 10, [&](const EpisodeEvent::ConstPtr& e) {
        if (e->event == EpisodeEvent::START) {
          starts[e->episode_id] = e->header.stamp;
        } else if (e->event == EpisodeEvent::END) {
          ended = e->episode_id;
          outcome = e->outcome;
          end_stamp = e->header.stamp;
        }
      });
  // Ground-truth rewards by step stamp, for the report.
  oril_recorder::RewardTally tally;
  ros::Subscriber status_sub;
  if (!options.report_dir.empty()) {
    status_sub = nh.subscribe<oril_msgs::TaskStatus>(
        oril_sim_bridge::kTaskStatusTopic, 1000,
        [&](const oril_msgs::TaskStatus::ConstPtr& s) {
          tally.Add(s->header.stamp.toNSec(), s->reward);
        });
  }
  auto client =
      nh.serviceClient<oril_msgs::ResetEpisode>(oril_sim_bridge::kResetService);
  if (!client.waitForExistence(ros::Duration(60.0))) {
    ROS_FATAL("episode_runner: no %s service", oril_sim_bridge::kResetService);
    return 1;
  }
  // Subscribed now, so it connects while we wait for the listeners.
  std::unique_ptr<oril_recorder::RecorderAcks> acks;
  if (!options.wait_for_recorder.empty() && options.recorder_ack_timeout > 0) {
    acks = std::make_unique<oril_recorder::RecorderAcks>(
        options.wait_for_recorder);
  }
  oril_recorder::Listeners listeners;
  listeners.recorder = options.wait_for_recorder;
  listeners.episode_topic = oril_sim_bridge::kEpisodeTopic;
  listeners.actors = options.wait_for_actors;
  listeners.command_topic = oril_sim_bridge::kCommandTopic;
  listeners.command_listener = options.bridge;
  if (!oril_recorder::WaitForListeners(listeners, options.wait_timeout,
                                       "episode_runner")
           .empty()) {
    return 1;
  }
  if (acks) {
    using Connection = oril_recorder::RecorderAcks::Connection;
    switch (acks->WaitForConnection(options.wait_timeout)) {
      case Connection::kConnected:
        ROS_INFO(
            "episode_runner: each next episode waits (at most %.1f s) for "
            "the recorder's acknowledgement of the last END on %s",
            options.recorder_ack_timeout, acks->topic().c_str());
        break;
      case Connection::kNotAdvertised:
        ROS_INFO(
            "episode_runner: recorder %s publishes no acknowledgements (%s); "
            "episodes follow each other without waiting for it",
            options.wait_for_recorder.c_str(), acks->topic().c_str());
        acks.reset();
        break;
      case Connection::kNotConnected:
        ROS_WARN(
            "episode_runner: recorder %s advertises %s, but it did not "
            "connect within %.0f s; episodes follow each other without "
            "waiting for the recorder",
            options.wait_for_recorder.c_str(), acks->topic().c_str(),
            options.wait_timeout);
        acks.reset();
        break;
    }
  }
  if (status_sub) {
    // The bridge's task_status must reach us from the first step on.
    const ros::WallTime start = ros::WallTime::now();
    while (ros::ok() && status_sub.getNumPublishers() == 0 &&
           (ros::WallTime::now() - start).toSec() < options.wait_timeout) {
      ros::WallDuration(0.05).sleep();
    }
    if (status_sub.getNumPublishers() == 0) {
      ROS_FATAL("episode_runner: nobody publishes %s; no report possible",
                status_sub.getTopic().c_str());
      return 1;
    }
  }
  if (options.start_delay > 0) ros::WallDuration(options.start_delay).sleep();
  std::map<std::string, std::pair<int, int>> successes;  // source -> (k, n)
  std::vector<oril_recorder::EpisodeResult> results;
  for (int i = 0; i < options.episodes && ros::ok(); ++i) {
    if (i > 0 && options.reset_delay > 0) {
      ros::WallDuration(options.reset_delay).sleep();
    }
    if (options.episode_length > 0) {
      // Relative to the runner's namespace (a robot's, e.g. /robot_1).
      nh.setParam(ros::names::resolve(options.bridge) + "/episode_length",
                  options.episode_length);
    }
    oril_msgs::ResetEpisode srv;
    srv.request.task = options.task;
    srv.request.seed = static_cast<std::uint32_t>(options.base_seed + i);
    srv.request.source = plan[i];
    if (!client.call(srv) || !srv.response.ok) {
      ROS_FATAL("episode_runner: reset refused: %s",
                srv.response.message.c_str());
      return 1;
    }
    const std::string id = srv.response.episode_id;
    const ros::WallTime start = ros::WallTime::now();
    while (ros::ok() && ended != id) {
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.05));
      if ((ros::WallTime::now() - start).toSec() > options.episode_timeout) {
        ROS_FATAL("episode_runner: episode %s did not end within %.0f s",
                  id.c_str(), options.episode_timeout);
        return 1;
      }
    }
    if (acks) {
      using Ack = oril_recorder::RecorderAcks::Ack;
      const Ack ack = acks->WaitForEnd(id, options.recorder_ack_timeout);
      if (ack == Ack::kRecorderGone) {
        ROS_ERROR(
            "episode_runner: recorder %s is gone (nobody publishes %s) "
            "before acknowledging END of %s; the episodes from now on are "
            "not being recorded by it",
            options.wait_for_recorder.c_str(), acks->topic().c_str(),
            id.c_str());
        acks.reset();
      } else if (ack == Ack::kTimedOut && ros::ok()) {
        ROS_WARN(
            "episode_runner: recorder %s has not acknowledged END of %s "
            "within %.1f s; going on, but it is behind (the next "
            "episode's beginning may be lost to it)",
            options.wait_for_recorder.c_str(), id.c_str(),
            options.recorder_ack_timeout);
      }
    }
    auto& t = successes[plan[i]];
    t.first += outcome == EpisodeEvent::OUTCOME_SUCCESS ? 1 : 0;
    t.second += 1;
    std::string return_text;
    if (status_sub) {
      // The steps of this episode are stamped in [START, END); the last
      // task_status may arrive after END (another connection): wait for as
      // many steps as requested, at most a second.
      auto found = starts.find(id);
      const std::int64_t begin = found != starts.end()
                                     ? found->second.toNSec()
                                     : std::numeric_limits<std::int64_t>::min();
      const std::int64_t end = end_stamp.toNSec();
      const ros::WallTime wait = ros::WallTime::now();
      while (ros::ok() && options.episode_length > 0 &&
             tally.CountIn(begin, end) < options.episode_length &&
             (ros::WallTime::now() - wait).toSec() < 1.0) {
        ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
      }
      const auto [episode_return, length] = tally.Take(begin, end);
      if (found == starts.end() ||
          (options.episode_length > 0 && length != options.episode_length)) {
        ROS_WARN(
            "episode_runner: episode %s: %d task_status steps of %d "
            "(START %s); its return may be incomplete",
            id.c_str(), length, options.episode_length,
            found == starts.end() ? "missed" : "seen");
      }
      oril_recorder::EpisodeResult result;
      result.index = i;
      result.episode_id = id;
      result.task = options.task;
      result.source = plan[i];
      result.seed = srv.request.seed;
      result.length = length;
      result.episode_return = episode_return;
      result.success = outcome == EpisodeEvent::OUTCOME_SUCCESS;
      results.push_back(result);
      return_text =
          " return " +
          std::to_string(static_cast<int>(std::lround(episode_return)));
    }
    ROS_INFO("episode_runner: %d/%d %s %s -> %s%s", i + 1, options.episodes,
             id.c_str(), plan[i].c_str(),
             outcome == EpisodeEvent::OUTCOME_SUCCESS ? "SUCCESS" : "FAILURE",
             return_text.c_str());
  }
  for (const auto& [source, t] : successes) {
    ROS_INFO("episode_runner: %-22s %d/%d successful", source.c_str(), t.first,
             t.second);
  }
  if (status_sub && ros::ok() &&
      static_cast<int>(results.size()) == options.episodes) {
    const oril_recorder::ReportInfo info{options.report_label, options.task,
                                         options.base_seed,
                                         options.episode_length};
    try {
      oril_recorder::WriteReport(options.report_dir, info, results);
    } catch (const std::exception& error) {
      ROS_FATAL("episode_runner: %s", error.what());
      return 1;
    }
    ROS_INFO("episode_runner: %s; report in %s/{episodes.csv,summary.json}",
             oril_recorder::SummaryLine(info, oril_recorder::Summarize(results))
                 .c_str(),
             options.report_dir.c_str());
  }
  pnh.setParam("done", true);
  if (options.shutdown_delay > 0) {
    ros::WallDuration(options.shutdown_delay).sleep();
  }
  if (options.shutdown_when_done) {
    ros::shutdown();
  } else {
    ros::spin();
  }
  return 0;
}
