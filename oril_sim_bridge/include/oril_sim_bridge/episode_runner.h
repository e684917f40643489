// The episode runner: drives N episodes through the bridge's reset service
// with a mix of sources, waits for each END (and the recorder's
// acknowledgement of it), and reports success per source; with a report
// folder also the evaluation report (ground-truth return, success, length
// per episode). Its stages are named below; episode_runner_node's main
// only loads the options and runs it.
#ifndef ORIL_SIM_BRIDGE_EPISODE_RUNNER_H_
#define ORIL_SIM_BRIDGE_EPISODE_RUNNER_H_

#include <oril_msgs/EpisodeEvent.h>
#include <ros/ros.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "oril_episodes/evaluation_report.h"
#include "oril_episodes/recorder_acks.h"

namespace oril_sim_bridge {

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
  // acknowledgement of it (<wait_for_recorder>/acks,
  // oril_episodes/recorder_acks.h) before the next reset, so a recorder that
  // falls behind slows the runner down instead of losing an episode's
  // beginning. Only when the recorder publishes acknowledgements; 0 = never
  // wait.
  double recorder_ack_timeout = 10.0;
};

// Checks the options and fills in what defaults to others (the report
// label from the mix). Throws std::invalid_argument naming the parameter.
void CompleteRunnerOptions(RunnerOptions* options);

// The private parameters of the node (~task, ~episodes, ~mix, ...),
// completed. Throws std::invalid_argument naming the parameter.
RunnerOptions LoadRunnerOptions(ros::NodeHandle& pnh);

class EpisodeRunner {
 public:
  // Plans the episodes' sources (warning about sources no scripted agent
  // answers). Throws std::invalid_argument for a mix it cannot plan.
  EpisodeRunner(ros::NodeHandle& nh, RunnerOptions options);

  // Every stage in order; false after a fatal error (logged).
  bool Run();

 private:
  // Before the first reset: the bridge's service, the recorder's and the
  // actors' connections, the recorder's acknowledgements, the task status.
  bool WaitForBridge();
  bool WaitForListeners();
  void ConnectAcknowledgements();
  bool WaitForTaskStatus();
  // One episode: reset with its seed and source, wait for its END and the
  // recorder's acknowledgement, count it and, with a report, its return.
  bool RunEpisode(int index);
  void WaitForAcknowledgement(const std::string& id);
  void RecordResult(int index, const std::string& id, std::uint32_t seed,
                    std::string* return_text);
  // After the last episode: successes per source, the report, "done".
  bool Report();
  void Finish();

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_{"~"};
  RunnerOptions options_;
  std::vector<std::string> plan_;  // the source of each episode
  // Of the latest END; START stamps by episode id.
  std::string ended_;
  std::int8_t outcome_ = oril_msgs::EpisodeEvent::OUTCOME_UNKNOWN;
  ros::Time end_stamp_;
  std::map<std::string, ros::Time> starts_;
  oril_episodes::RewardTally tally_;  // ground-truth rewards by step stamp
  ros::Subscriber event_sub_, status_sub_;
  ros::ServiceClient reset_client_;
  std::unique_ptr<oril_episodes::RecorderAcks> acks_;
  std::map<std::string, std::pair<int, int>> successes_;  // source -> (k, n)
  std::vector<oril_episodes::EpisodeResult> results_;
};

}  // namespace oril_sim_bridge

#endif  // ORIL_SIM_BRIDGE_EPISODE_RUNNER_H_
