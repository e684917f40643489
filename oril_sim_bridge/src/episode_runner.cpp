#include "oril_sim_bridge/episode_runner.h"

#include <oril_msgs/ResetEpisode.h>
#include <oril_msgs/TaskStatus.h>
#include <ros/callback_queue.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "oril_episodes/listener_wait.h"
#include "oril_sim_bridge/episode_plan.h"
#include "oril_sim_bridge/msg_conversion.h"
#include "oril_sim_bridge/scripted_agents.h"

namespace oril_sim_bridge {

using oril_msgs::EpisodeEvent;

void CompleteRunnerOptions(RunnerOptions* o) {
  if (!(o->recorder_ack_timeout >= 0.0)) {
    throw std::invalid_argument("~recorder_ack_timeout must be >= 0 [s]");
  }
  if (o->episodes <= 0) {
    throw std::invalid_argument("~episodes must be positive");
  }
  if (o->report_label.empty()) {
    for (const auto& [source, fraction] : o->mix) {
      if (fraction <= 0) continue;
      o->report_label += (o->report_label.empty() ? "" : "+") + source;
    }
  }
}

RunnerOptions LoadRunnerOptions(ros::NodeHandle& pnh) {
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
  if (!(o.recorder_ack_timeout >= 0.0)) {  // before ~mix, as ever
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
  CompleteRunnerOptions(&o);
  return o;
}

EpisodeRunner::EpisodeRunner(ros::NodeHandle& nh, RunnerOptions options)
    : nh_(nh), options_(std::move(options)) {
  plan_ = PlanSources(options_.mix, options_.episodes,
                      static_cast<std::uint32_t>(options_.base_seed));
  for (const auto& [source, fraction] : options_.mix) {
    if (!IsScriptedSource(source)) {
      ROS_WARN(
          "episode_runner: no scripted agent acts for source '%s' (%.2f of "
          "episodes);"
          " another node must answer them",
          source.c_str(), fraction);
    }
  }
}

bool EpisodeRunner::Run() {
  event_sub_ = nh_.subscribe<EpisodeEvent>(
      kEpisodeTopic, 10, [this](const EpisodeEvent::ConstPtr& e) {
        if (e->event == EpisodeEvent::START) {
          starts_[e->episode_id] = e->header.stamp;
        } else if (e->event == EpisodeEvent::END) {
          ended_ = e->episode_id;
          outcome_ = e->outcome;
          end_stamp_ = e->header.stamp;
        }
      });
  if (!options_.report_dir.empty()) {
    status_sub_ = nh_.subscribe<oril_msgs::TaskStatus>(
        kTaskStatusTopic, 1000,
        [this](const oril_msgs::TaskStatus::ConstPtr& s) {
          tally_.Add(s->header.stamp.toNSec(), s->reward);
        });
  }
  if (!WaitForBridge()) return false;
  // Subscribed now, so it connects while we wait for the listeners.
  if (!options_.wait_for_recorder.empty() &&
      options_.recorder_ack_timeout > 0) {
    acks_ = std::make_unique<oril_episodes::RecorderAcks>(
        options_.wait_for_recorder);
  }
  if (!WaitForListeners()) return false;
  ConnectAcknowledgements();
  if (!WaitForTaskStatus()) return false;
  if (options_.start_delay > 0) {
    ros::WallDuration(options_.start_delay).sleep();
  }
  for (int i = 0; i < options_.episodes && ros::ok(); ++i) {
    if (!RunEpisode(i)) return false;
  }
  if (!Report()) return false;
  Finish();
  return true;
}

bool EpisodeRunner::WaitForBridge() {
  reset_client_ = nh_.serviceClient<oril_msgs::ResetEpisode>(kResetService);
  if (!reset_client_.waitForExistence(ros::Duration(60.0))) {
    ROS_FATAL("episode_runner: no %s service", kResetService);
    return false;
  }
  return true;
}

bool EpisodeRunner::WaitForListeners() {
  oril_episodes::Listeners listeners;
  listeners.recorder = options_.wait_for_recorder;
  listeners.episode_topic = kEpisodeTopic;
  listeners.actors = options_.wait_for_actors;
  listeners.command_topic = kCommandTopic;
  listeners.command_listener = options_.bridge;
  return oril_episodes::WaitForListeners(listeners, options_.wait_timeout,
                                         "episode_runner")
      .empty();
}

void EpisodeRunner::ConnectAcknowledgements() {
  if (!acks_) return;
  using Connection = oril_episodes::RecorderAcks::Connection;
  switch (acks_->WaitForConnection(options_.wait_timeout)) {
    case Connection::kConnected:
      ROS_INFO(
          "episode_runner: each next episode waits (at most %.1f s) for "
          "the recorder's acknowledgement of the last END on %s",
          options_.recorder_ack_timeout, acks_->topic().c_str());
      break;
    case Connection::kNotAdvertised:
      ROS_INFO(
          "episode_runner: recorder %s publishes no acknowledgements (%s); "
          "episodes follow each other without waiting for it",
          options_.wait_for_recorder.c_str(), acks_->topic().c_str());
      acks_.reset();
      break;
    case Connection::kNotConnected:
      ROS_WARN(
          "episode_runner: recorder %s advertises %s, but it did not "
          "connect within %.0f s; episodes follow each other without "
          "waiting for the recorder",
          options_.wait_for_recorder.c_str(), acks_->topic().c_str(),
          options_.wait_timeout);
      acks_.reset();
      break;
  }
}

bool EpisodeRunner::WaitForTaskStatus() {
  if (!status_sub_) return true;
  // The bridge's task_status must reach us from the first step on.
  const ros::WallTime start = ros::WallTime::now();
  while (ros::ok() && status_sub_.getNumPublishers() == 0 &&
         (ros::WallTime::now() - start).toSec() < options_.wait_timeout) {
    ros::WallDuration(0.05).sleep();
  }
  if (status_sub_.getNumPublishers() == 0) {
    ROS_FATAL("episode_runner: nobody publishes %s; no report possible",
              status_sub_.getTopic().c_str());
    return false;
  }
  return true;
}

bool EpisodeRunner::RunEpisode(int i) {
  if (i > 0 && options_.reset_delay > 0) {
    ros::WallDuration(options_.reset_delay).sleep();
  }
  if (options_.episode_length > 0) {
    // Relative to the runner's namespace (a robot's, e.g. /robot_1).
    nh_.setParam(ros::names::resolve(options_.bridge) + "/episode_length",
                 options_.episode_length);
  }
  oril_msgs::ResetEpisode srv;
  srv.request.task = options_.task;
  srv.request.seed = static_cast<std::uint32_t>(options_.base_seed + i);
  srv.request.source = plan_[i];
  if (!reset_client_.call(srv) || !srv.response.ok) {
    ROS_FATAL("episode_runner: reset refused: %s",
              srv.response.message.c_str());
    return false;
  }
  const std::string id = srv.response.episode_id;
  const ros::WallTime start = ros::WallTime::now();
  while (ros::ok() && ended_ != id) {
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.05));
    if ((ros::WallTime::now() - start).toSec() > options_.episode_timeout) {
      ROS_FATAL("episode_runner: episode %s did not end within %.0f s",
                id.c_str(), options_.episode_timeout);
      return false;
    }
  }
  WaitForAcknowledgement(id);
  auto& t = successes_[plan_[i]];
  t.first += outcome_ == EpisodeEvent::OUTCOME_SUCCESS ? 1 : 0;
  t.second += 1;
  std::string return_text;
  if (status_sub_) RecordResult(i, id, srv.request.seed, &return_text);
  ROS_INFO("episode_runner: %d/%d %s %s -> %s%s", i + 1, options_.episodes,
           id.c_str(), plan_[i].c_str(),
           outcome_ == EpisodeEvent::OUTCOME_SUCCESS ? "SUCCESS" : "FAILURE",
           return_text.c_str());
  return true;
}

void EpisodeRunner::WaitForAcknowledgement(const std::string& id) {
  if (!acks_) return;
  using Ack = oril_episodes::RecorderAcks::Ack;
  const Ack ack = acks_->WaitForEnd(id, options_.recorder_ack_timeout);
  if (ack == Ack::kRecorderGone) {
    ROS_ERROR(
        "episode_runner: recorder %s is gone (nobody publishes %s) "
        "before acknowledging END of %s; the episodes from now on are "
        "not being recorded by it",
        options_.wait_for_recorder.c_str(), acks_->topic().c_str(), id.c_str());
    acks_.reset();
  } else if (ack == Ack::kTimedOut && ros::ok()) {
    ROS_WARN(
        "episode_runner: recorder %s has not acknowledged END of %s "
        "within %.1f s; going on, but it is behind (the next "
        "episode's beginning may be lost to it)",
        options_.wait_for_recorder.c_str(), id.c_str(),
        options_.recorder_ack_timeout);
  }
}

void EpisodeRunner::RecordResult(int i, const std::string& id,
                                 std::uint32_t seed, std::string* return_text) {
  // The steps of this episode are stamped in [START, END); the last
  // task_status may arrive after END (another connection): wait for as
  // many steps as requested, at most a second.
  auto found = starts_.find(id);
  const std::int64_t begin = found != starts_.end()
                                 ? found->second.toNSec()
                                 : std::numeric_limits<std::int64_t>::min();
  const std::int64_t end = end_stamp_.toNSec();
  const ros::WallTime wait = ros::WallTime::now();
  while (ros::ok() && options_.episode_length > 0 &&
         tally_.CountIn(begin, end) < options_.episode_length &&
         (ros::WallTime::now() - wait).toSec() < 1.0) {
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
  }
  const auto [episode_return, length] = tally_.Take(begin, end);
  if (found == starts_.end() ||
      (options_.episode_length > 0 && length != options_.episode_length)) {
    ROS_WARN(
        "episode_runner: episode %s: %d task_status steps of %d "
        "(START %s); its return may be incomplete",
        id.c_str(), length, options_.episode_length,
        found == starts_.end() ? "missed" : "seen");
  }
  oril_episodes::EpisodeResult result;
  result.index = i;
  result.episode_id = id;
  result.task = options_.task;
  result.source = plan_[i];
  result.seed = seed;
  result.length = length;
  result.episode_return = episode_return;
  result.success = outcome_ == EpisodeEvent::OUTCOME_SUCCESS;
  results_.push_back(result);
  *return_text = " return " +
                 std::to_string(static_cast<int>(std::lround(episode_return)));
}

bool EpisodeRunner::Report() {
  for (const auto& [source, t] : successes_) {
    ROS_INFO("episode_runner: %-22s %d/%d successful", source.c_str(), t.first,
             t.second);
  }
  if (status_sub_ && ros::ok() &&
      static_cast<int>(results_.size()) == options_.episodes) {
    const oril_episodes::ReportInfo info{options_.report_label, options_.task,
                                         options_.base_seed,
                                         options_.episode_length};
    try {
      oril_episodes::WriteReport(options_.report_dir, info, results_);
    } catch (const std::exception& error) {
      ROS_FATAL("episode_runner: %s", error.what());
      return false;
    }
    ROS_INFO(
        "episode_runner: %s; report in %s/{episodes.csv,summary.json}",
        oril_episodes::SummaryLine(info, oril_episodes::Summarize(results_))
            .c_str(),
        options_.report_dir.c_str());
  }
  return true;
}

void EpisodeRunner::Finish() {
  pnh_.setParam("done", true);
  if (options_.shutdown_delay > 0) {
    ros::WallDuration(options_.shutdown_delay).sleep();
  }
  if (options_.shutdown_when_done) {
    ros::shutdown();
  } else {
    ros::spin();
  }
}

}  // namespace oril_sim_bridge
