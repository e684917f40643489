// episode_ctl: command line for the episode operator.
//   episode_ctl start [--id ID] [--task T] [--source S]
//   episode_ctl end [--outcome success|failure|unknown] [--source S]
//   episode_ctl discard   (the running episode, else the last one ended)
#include <oril_recorder/EndEpisode.h>
#include <oril_recorder/StartEpisode.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "oril_recorder/episode_summary.h"

namespace {
constexpr double kServiceWaitS = 5.0;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Start and end recorded episodes (talks to episode_operator)"};
  app.require_subcommand(1);
  std::string op = "/episode_operator";
  app.add_option("--operator", op, "name of the episode_operator node");
  std::string id, task, source, outcome = "unknown";
  auto* start = app.add_subcommand("start", "start an episode");
  start->add_option("--id", id, "episode id (default: made up)");
  start->add_option("--task", task, "task name");
  start->add_option("--source", source, "who acts: teleop, scripted/...");
  auto* end = app.add_subcommand("end", "end the running episode");
  end->add_option("--outcome", outcome, "success, failure or unknown")
      ->check(CLI::IsMember({"success", "failure", "unknown"}));
  end->add_option("--source", source, "overrides the source given at start");
  auto* discard = app.add_subcommand(
      "discard", "discard the running episode, else the last one ended");
  CLI11_PARSE(app, argc, argv);

  ros::init(argc, argv, "episode_ctl",
            ros::init_options::AnonymousName | ros::init_options::NoRosout);
  ros::NodeHandle nh;
  const std::string service = op + (start->parsed()     ? "/start"
                                    : discard->parsed() ? "/discard"
                                                        : "/end");
  if (!ros::service::waitForService(
          service, ros::Duration(kServiceWaitS).toNSec() / 1000000)) {
    std::cerr << "episode_ctl: service " << service << " not available after "
              << kServiceWaitS << " s (is episode_operator running?)\n";
    return 2;
  }
  bool ok = false;
  std::string message, episode_id;
  if (discard->parsed()) {
    std_srvs::Trigger srv;
    if (ros::service::call(service, srv)) {
      ok = srv.response.success;
      message = srv.response.message;
    }
  } else if (start->parsed()) {
    oril_recorder::StartEpisode srv;
    srv.request.episode_id = id;
    srv.request.task = task;
    srv.request.source = source;
    if (ros::service::call(service, srv)) {
      ok = srv.response.ok;
      message = srv.response.message;
      episode_id = srv.response.episode_id;
    }
  } else {
    oril_recorder::EndEpisode srv;
    srv.request.outcome =
        static_cast<int8_t>(oril_recorder::OutcomeFromName(outcome));
    srv.request.source = source;
    if (ros::service::call(service, srv)) {
      ok = srv.response.ok;
      message = srv.response.message;
      episode_id = srv.response.episode_id;
    }
  }
  if (message.empty()) message = "call to " + service + " failed";
  (ok ? std::cout : std::cerr)
      << (ok ? "" : "episode_ctl: ") << message << "\n";
  if (ok) std::cout << episode_id << "\n";
  return ok ? 0 : 1;
}
