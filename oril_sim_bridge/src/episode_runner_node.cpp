// Drives N episodes through the bridge's reset service with a mix of
// sources, waits for each END, and reports success per source.
#include <oril_msgs/EpisodeEvent.h>
#include <oril_msgs/ResetEpisode.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <map>

#include "oril_sim_bridge/agents.h"
#include "oril_sim_bridge/episode_plan.h"
#include "oril_sim_bridge/msg_conversion.h"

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
  auto sub = nh.subscribe<EpisodeEvent>(oril_sim_bridge::kEpisodeTopic, 10,
                                        [&](const EpisodeEvent::ConstPtr& e) {
                                          if (e->event == EpisodeEvent::END) {
                                            ended = e->episode_id;
                                            outcome = e->outcome;
                                          }
                                        });
  auto client =
      nh.serviceClient<oril_msgs::ResetEpisode>(oril_sim_bridge::kResetService);
  if (!client.waitForExistence(ros::Duration(60.0))) {
    ROS_FATAL("episode_runner: no %s service", oril_sim_bridge::kResetService);
    return 1;
  }
  std::map<std::string, std::pair<int, int>> tally;  // source -> (success, n)
  for (int i = 0; i < options.episodes && ros::ok(); ++i) {
    if (options.episode_length > 0) {
      nh.setParam("/" + options.bridge + "/episode_length",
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
    auto& t = tally[plan[i]];
    t.first += outcome == EpisodeEvent::OUTCOME_SUCCESS ? 1 : 0;
    t.second += 1;
    ROS_INFO("episode_runner: %d/%d %s %s -> %s", i + 1, options.episodes,
             id.c_str(), plan[i].c_str(),
             outcome == EpisodeEvent::OUTCOME_SUCCESS ? "SUCCESS" : "FAILURE");
  }
  for (const auto& [source, t] : tally) {
    ROS_INFO("episode_runner: %-22s %d/%d successful", source.c_str(), t.first,
             t.second);
  }
  pnh.setParam("done", true);
  if (options.shutdown_when_done) {
    ros::shutdown();
  } else {
    ros::spin();
  }
  return 0;
}
