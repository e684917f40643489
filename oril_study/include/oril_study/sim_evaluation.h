// Closed-loop evaluation of a policy artifact in the simulator, in one
// process: the study evaluates hundreds of policy snapshots, and a roslaunch
// per evaluation would cost more than the episodes themselves.
//
// The loop is the deployed one: each step the simulator's state becomes the
// bridge's messages (oril_sim_bridge/msg_conversion.h), the policy node's
// own PolicyRunner (oril_learning/policy_runner.h, observation trigger)
// assembles, infers and filters them (deploy.yaml's limits), and the
// bridge's ParseCommand applies the command. The demo pipeline's system
// test checks that it gives the same returns as evaluate.launch.
#ifndef ORIL_STUDY_SIM_EVALUATION_H_
#define ORIL_STUDY_SIM_EVALUATION_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "oril_episodes/evaluation_report.h"
#include "oril_learning/safety/command_safety.h"
#include "oril_sim_bridge/simulator.h"

namespace oril_study {

struct SimEvaluationOptions {
  // Physics, control period, image size and outcome rule (sim.yaml keys).
  oril_sim_bridge::SimOptions sim;
  std::string task = "reach";
  int episodes = 10;
  std::int64_t base_seed = 100000;  // episode i uses seed base_seed + i
  int episode_length = 200;         // [control steps]
  // Policy: mode of the most likely component, or sampled actions.
  bool deterministic = true;
  std::uint64_t policy_seed = 0;
  std::string device = "cpu";
  // Velocity limit and per-step change limit (deploy.yaml keys); the
  // policy's recorded action range is added from its artifact.
  oril_learning::SafetyOptions safety;
  // Scripted agents only: pass their commands through the deployed safety
  // filter (`safety`'s velocity and change limits), to see whether the
  // filter alone keeps the task from being done.
  bool filter_scripted = false;
  // Per-step CSV of the policy's episodes (reward, tool and first object
  // position, the command sent) for debugging; empty = none.
  std::string trace_path;
};

// Reads the sim keys (oril_sim_bridge::VisitSimKeys, as the bridge node
// reads them; episode_length is then the option's) of a bridge config like
// oril_bringup/config/sim.yaml and the safety keys
// (oril_learning::VisitSafetyKeys, as the policy node reads them) of a
// policy node config like deploy.yaml into `options`; missing keys keep
// their values. Throws std::runtime_error naming the file and key.
void ReadSimConfig(const std::string& path, SimEvaluationOptions* options);
void ReadDeployConfig(const std::string& path, SimEvaluationOptions* options);

// Called after each episode.
using EpisodeCallback =
    std::function<void(const oril_episodes::EpisodeResult&)>;

// Runs `options.episodes` seeded episodes with the policy artifact in
// `policy_dir` (policy.json, policy.pt, dataset.yaml) acting. The source
// written in the results is "policy/<name>". Throws std::runtime_error
// naming the file when the artifact cannot be loaded, and
// std::invalid_argument when its dataset config asks for an observation
// the simulator does not publish (a topic other than joint_states,
// object_poses, the camera image and /tf).
std::vector<oril_episodes::EpisodeResult> EvaluatePolicyInSim(
    const std::string& policy_dir, const std::string& name,
    const SimEvaluationOptions& options,
    const EpisodeCallback& on_episode = nullptr);

// The same episodes acted by a scripted agent ("scripted/expert", ...): the
// reference row of a results table. With `options.filter_scripted` its
// commands go through CommandSafety first, one filter for the whole run as
// for a policy.
std::vector<oril_episodes::EpisodeResult> EvaluateScriptedInSim(
    const std::string& source, const SimEvaluationOptions& options,
    const EpisodeCallback& on_episode = nullptr);

}  // namespace oril_study

#endif  // ORIL_STUDY_SIM_EVALUATION_H_
