// episode_operator: starts and ends episodes on a real robot, from services
// (~start, ~end, ~discard; episode_ctl calls them) or a joystick's buttons.
// It publishes oril_msgs/EpisodeEvent on `episode`; a START waits until the
// recorder and the actors listen, and until the recorder has acknowledged
// the last END. Around each episode it can switch motion gates on and off
// (~motion_services: the policy node's and the driver bridge's ~enable),
// send the arm home (~driver), and write the operator's outcomes as an
// evaluation report (~report_dir): then it is the rollout runner of a
// deployed policy on the arm. See README.md.
#include <oril_msgs/EpisodeEvent.h>
#include <oril_recorder/EndEpisode.h>
#include <oril_recorder/StartEpisode.h>
#include <ros/ros.h>
#include <sensor_msgs/Joy.h>
#include <std_srvs/Trigger.h>
#include <topic_tools/shape_shifter.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "oril_episodes/evaluation_report.h"
#include "oril_episodes/listener_wait.h"
#include "oril_recorder/arm_motion.h"
#include "oril_recorder/episode_event_msg.h"
#include "oril_recorder/episode_labels.h"
#include "oril_recorder/episode_operator.h"
#include "oril_recorder/episode_summary.h"
#include "oril_recorder/joystick_episode_buttons.h"
#include "oril_recorder/last_end_ack_wait.h"

namespace {

constexpr int kQueueSize = 10;

int64_t NowNs() { return static_cast<int64_t>(ros::Time::now().toNSec()); }

struct Options {
  std::string prefix = "episode", task, source = "teleop", dir;
  oril_episodes::Listeners listeners;
  double wait_timeout = 10.0;  // [s, wall]
  double ack_timeout = 10.0;   // [s, wall]; 0 = never wait
  std::vector<std::string> motion_services;
  std::string driver;            // "" = no homing
  double service_timeout = 5.0;  // [s, wall]
  std::string report_dir, report_label;
  int episodes = 0;            // 0 = no limit
  double max_duration = 0.0;   // [s]; 0 = none
  std::string joystick_topic;  // "" = no joystick
  oril_recorder::JoystickButtonMap buttons;
};

Options LoadOptions(ros::NodeHandle& pnh) {
  Options o;
  pnh.param("id_prefix", o.prefix, o.prefix);
  pnh.param("task", o.task, o.task);
  pnh.param("source", o.source, o.source);
  pnh.param("dir", o.dir, o.dir);
  // Nobody misses the start of an episode: a START waits (up to
  // ~wait_timeout) until the recorder and the actors listen.
  o.listeners.recorder = "/recorder";
  o.listeners.episode_topic = "episode";
  o.listeners.command_topic = "command";
  pnh.param("wait_for_recorder", o.listeners.recorder, o.listeners.recorder);
  pnh.param("wait_for_actors", o.listeners.actors, o.listeners.actors);
  pnh.param("command_topic", o.listeners.command_topic,
            o.listeners.command_topic);
  pnh.param("command_listener", o.listeners.command_listener,
            o.listeners.command_listener);
  pnh.param("wait_timeout", o.wait_timeout, o.wait_timeout);
  pnh.param("recorder_ack_timeout", o.ack_timeout, o.ack_timeout);
  pnh.param("motion_services", o.motion_services, o.motion_services);
  pnh.param("driver", o.driver, o.driver);
  pnh.param("service_timeout", o.service_timeout, o.service_timeout);
  pnh.param("report_dir", o.report_dir, o.report_dir);
  pnh.param("report_label", o.report_label, o.source);
  pnh.param("episodes", o.episodes, o.episodes);
  pnh.param("max_duration", o.max_duration, o.max_duration);
  pnh.param("joystick/topic", o.joystick_topic, o.joystick_topic);
  pnh.param("joystick/start", o.buttons.start, o.buttons.start);
  pnh.param("joystick/success", o.buttons.success, o.buttons.success);
  pnh.param("joystick/failure", o.buttons.failure, o.buttons.failure);
  pnh.param("joystick/discard", o.buttons.discard, o.buttons.discard);
  return o;
}

class EpisodeOperatorNode {
 public:
  EpisodeOperatorNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, Options o)
      : o_(std::move(o)),
        op_(o_.prefix, o_.task, o_.source,
            o_.dir.empty()
                ? 0
                : oril_recorder::NextEpisodeNumber(o_.dir, o_.prefix)),
        last_end_(o_.listeners.recorder, o_.ack_timeout, o_.wait_timeout),
        motion_(o_.motion_services, o_.driver, o_.service_timeout),
        buttons_(o_.buttons) {
    pub_ = nh.advertise<oril_msgs::EpisodeEvent>("episode", kQueueSize);
    start_srv_ =
        pnh.advertiseService("start", &EpisodeOperatorNode::OnStart, this);
    end_srv_ = pnh.advertiseService("end", &EpisodeOperatorNode::OnEnd, this);
    discard_srv_ =
        pnh.advertiseService("discard", &EpisodeOperatorNode::OnDiscard, this);
    poll_acks_ = nh.createWallTimer(ros::WallDuration(0.5),
                                    [this](const ros::WallTimerEvent&) {
                                      last_end_.Poll();
                                      CheckDuration();
                                    });
    if (!o_.joystick_topic.empty()) {
      if (!o_.buttons.any()) {
        throw std::invalid_argument(
            "~joystick/topic is set but no ~joystick/{start,success,failure,"
            "discard} button is mapped");
      }
      joy_sub_ = nh.subscribe(o_.joystick_topic, kQueueSize,
                              &EpisodeOperatorNode::OnJoy, this);
    }
    if (motion_.has_gates() || !o_.report_dir.empty()) {
      // Steps of a rollout: the actor's commands during the episode.
      command_sub_ = nh.subscribe<topic_tools::ShapeShifter>(
          o_.listeners.command_topic, 100,
          [this](const topic_tools::ShapeShifter::ConstPtr&) {
            if (!op_.running().empty() && !time_up_) ++commands_;
          });
    }
    ROS_INFO_STREAM("episode operator ready: "
                    << start_srv_.getService() << ", " << end_srv_.getService()
                    << ", " << discard_srv_.getService());
    if (motion_.has_gates()) {
      ROS_INFO_STREAM(
          "rollouts: motion services switched on after START and "
          "off before END: "
          << Join(o_.motion_services));
    }
    if (motion_.homes()) {
      ROS_INFO_STREAM("the arm goes home after every END (" << o_.driver
                                                            << "/in/home_arm)");
    }
  }

 private:
  static std::string Join(const std::vector<std::string>& items) {
    std::string text;
    for (const std::string& item : items)
      text += (text.empty() ? "" : ", ") + item;
    return text;
  }

  void Publish(const oril_recorder::OperatorResult& r) {
    pub_.publish(oril_recorder::ToEpisodeEventMsg(r.event));
    ROS_INFO_STREAM(r.message);
  }

  oril_recorder::OperatorResult Refused(const std::string& message) {
    ROS_WARN_STREAM("refused: " << message);
    oril_recorder::OperatorResult r;
    r.message = message;
    return r;
  }

  oril_recorder::OperatorResult Start(const std::string& id,
                                      const std::string& task,
                                      const std::string& source) {
    if (!op_.running().empty()) {
      return Refused("episode '" + op_.running() +
                     "' is running; end it before starting another");
    }
    if (o_.episodes > 0 && static_cast<int>(results_.size()) >= o_.episodes) {
      return Refused("all " + std::to_string(o_.episodes) +
                     " episodes are done");
    }
    const std::vector<std::string> missing = oril_episodes::WaitForListeners(
        o_.listeners, o_.wait_timeout, "episode_operator");
    if (!missing.empty()) {
      return Refused("not started, not everyone listens: " + Join(missing));
    }
    const std::string behind = last_end_.WaitForLastEndAck();
    if (!behind.empty()) return Refused("not started: " + behind);
    oril_recorder::OperatorResult r = op_.Start(id, task, source, NowNs());
    if (!r.ok) return Refused(r.message);
    Publish(r);
    started_ = ros::WallTime::now();
    commands_ = 0;
    time_up_ = false;
    running_task_ = r.event.task;
    running_source_ = r.event.source;
    // The recorder has the START before anything moves.
    const std::string why = motion_.SetGates(true);
    if (!why.empty()) {
      ROS_ERROR_STREAM("cannot switch motion on (" << why
                                                   << "); ending the episode "
                                                      "and discarding it");
      End(oril_recorder::kOutcomeUnknown, "", /*discard=*/true);
      return Refused("not started: cannot switch motion on: " + why);
    }
    return r;
  }

  oril_recorder::OperatorResult End(int outcome, const std::string& source,
                                    bool discard) {
    if (op_.running().empty()) {
      return Refused("no episode is running");
    }
    // Still before END: the arm stops inside the recorded episode.
    const std::string off = motion_.SetGates(false);
    if (!off.empty()) ROS_ERROR_STREAM("switching motion off: " << off);
    oril_recorder::OperatorResult r = op_.End(outcome, source, NowNs());
    if (!r.ok) return Refused(r.message);
    Publish(r);
    last_end_.RememberEnd(r.event.episode_id);
    last_ended_ = r.event.episode_id;
    if (discard) {
      Label(r.event.episode_id, oril_recorder::kRoleDiscard);
    } else {
      Report(r.event.episode_id, r.event.outcome, r.event.source);
    }
    const std::string home = motion_.Home();
    if (!home.empty()) {
      ROS_ERROR_STREAM("the arm did not go home (" << home
                                                   << "); home it before the "
                                                      "next START");
    }
    if (o_.episodes > 0 && static_cast<int>(results_.size()) >= o_.episodes) {
      ROS_INFO_STREAM("all " << o_.episodes << " episodes done; shutting down");
      ros::shutdown();
    }
    return r;
  }

  // Discards the running episode (it ends), else the last one ended.
  oril_recorder::OperatorResult Discard() {
    if (!op_.running().empty()) {
      return End(oril_recorder::kOutcomeUnknown, "", /*discard=*/true);
    }
    if (last_ended_.empty()) return Refused("no episode to discard");
    if (!Label(last_ended_, oril_recorder::kRoleDiscard)) {
      return Refused("could not discard '" + last_ended_ + "'");
    }
    for (auto it = results_.begin(); it != results_.end(); ++it) {
      if (it->episode_id == last_ended_) {
        results_.erase(it);
        WriteReport();
        break;
      }
    }
    oril_recorder::OperatorResult r;
    r.ok = true;
    r.event.episode_id = last_ended_;
    r.message = "discarded episode '" + last_ended_ + "'";
    ROS_INFO_STREAM(r.message);
    return r;
  }

  bool Label(const std::string& episode_id, const std::string& role) {
    if (o_.dir.empty()) {
      ROS_ERROR_STREAM("cannot label episode '"
                       << episode_id << "' " << role
                       << ": ~dir (the recorder's folder) is not set");
      return false;
    }
    try {
      oril_recorder::EpisodeLabels labels =
          oril_recorder::EpisodeLabels::Load(o_.dir);
      oril_recorder::EpisodeLabel label;
      if (const auto* old = labels.Find(episode_id)) label = *old;
      label.role = role;
      labels.Set(episode_id, label);
      labels.Save(o_.dir);
    } catch (const oril_recorder::LabelsError& error) {
      ROS_ERROR_STREAM("cannot label episode '" << episode_id
                                                << "': " << error.what());
      return false;
    }
    ROS_INFO_STREAM("episode '" << episode_id << "' labelled " << role << " in "
                                << oril_recorder::LabelsPath(o_.dir));
    return true;
  }

  void Report(const std::string& episode_id, int outcome,
              const std::string& source) {
    if (o_.report_dir.empty()) return;
    if (outcome == oril_recorder::kOutcomeUnknown) {
      ROS_WARN_STREAM("episode '" << episode_id
                                  << "' ended without an outcome: it counts "
                                     "as no success in the report");
    }
    oril_episodes::EpisodeResult result;
    result.index = static_cast<int>(results_.size());
    result.episode_id = episode_id;
    result.task = running_task_;
    result.source = source.empty() ? running_source_ : source;
    result.length = commands_;
    result.episode_return = std::nan("");  // no ground truth on an arm
    result.success = outcome == oril_recorder::kOutcomeSuccess;
    results_.push_back(result);
    WriteReport();
  }

  void WriteReport() {
    if (o_.report_dir.empty()) return;
    const oril_episodes::ReportInfo info{o_.report_label, o_.task, 0, 0};
    try {
      oril_episodes::WriteReport(o_.report_dir, info, results_);
    } catch (const std::runtime_error& error) {
      ROS_ERROR_STREAM(error.what());
      return;
    }
    ROS_INFO_STREAM(
        oril_episodes::SummaryLine(info, oril_episodes::Summarize(results_))
        << "; report in " << o_.report_dir);
  }

  // A rollout past ~max_duration stops moving; the operator still says how
  // it ended.
  void CheckDuration() {
    if (o_.max_duration <= 0.0 || time_up_ || op_.running().empty()) return;
    if ((ros::WallTime::now() - started_).toSec() < o_.max_duration) return;
    time_up_ = true;
    const std::string off = motion_.SetGates(false);
    ROS_WARN_STREAM("episode '" << op_.running() << "' reached ~max_duration ("
                                << o_.max_duration << " s): motion is off"
                                << (off.empty() ? "" : " (" + off + ")")
                                << "; end it as a success or a failure");
  }

  void OnJoy(const sensor_msgs::Joy::ConstPtr& msg) {
    std::vector<int> buttons(msg->buttons.begin(), msg->buttons.end());
    // Presses made while the arm goes home wait in the queue and are handled
    // after it, in order (a START then starts from home).
    const oril_recorder::JoystickRequest request = buttons_.Update(buttons);
    using R = oril_recorder::JoystickRequest;
    if (request == R::kNone) return;
    ROS_INFO_STREAM(
        "joystick: " << oril_recorder::JoystickRequestName(request));
    switch (request) {
      case R::kStart:
        Start("", "", "");
        break;
      case R::kEndSuccess:
        End(oril_recorder::kOutcomeSuccess, "", false);
        break;
      case R::kEndFailure:
        End(oril_recorder::kOutcomeFailure, "", false);
        break;
      case R::kDiscard:
        Discard();
        break;
      case R::kNone:
        break;
    }
  }

  template <typename Response>
  static bool Reply(const oril_recorder::OperatorResult& r, Response* res) {
    res->ok = r.ok;
    res->message = r.message;
    res->episode_id = r.event.episode_id;
    return true;
  }

  bool OnStart(oril_recorder::StartEpisode::Request& req,
               oril_recorder::StartEpisode::Response& res) {
    return Reply(Start(req.episode_id, req.task, req.source), &res);
  }

  bool OnEnd(oril_recorder::EndEpisode::Request& req,
             oril_recorder::EndEpisode::Response& res) {
    return Reply(End(req.outcome, req.source, false), &res);
  }

  bool OnDiscard(std_srvs::Trigger::Request&,
                 std_srvs::Trigger::Response& res) {
    const oril_recorder::OperatorResult r = Discard();
    res.success = r.ok;
    res.message = r.message;
    return true;
  }

  Options o_;
  oril_recorder::EpisodeOperator op_;
  oril_recorder::LastEndAckWait last_end_;
  oril_recorder::ArmMotion motion_;
  oril_recorder::JoystickEpisodeButtons buttons_;
  ros::Publisher pub_;
  ros::ServiceServer start_srv_, end_srv_, discard_srv_;
  ros::Subscriber joy_sub_, command_sub_;
  ros::WallTimer poll_acks_;
  ros::WallTime started_;
  int commands_ = 0;
  bool time_up_ = false;
  std::string running_task_, running_source_, last_ended_;
  std::vector<oril_episodes::EpisodeResult> results_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "episode_operator");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    EpisodeOperatorNode node(nh, pnh, LoadOptions(pnh));
    ros::spin();
  } catch (const std::exception& error) {
    ROS_FATAL_STREAM("episode_operator: " << error.what());
    return 1;
  }
  return 0;
}
