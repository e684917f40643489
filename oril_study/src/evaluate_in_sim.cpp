// evaluate_in_sim: seeded simulator episodes of a policy artifact (or a
// scripted agent) in one process; writes the evaluation report
// (<report_dir>/episodes.csv + summary.json) that evaluate.launch writes.
//
//   rosrun oril_study evaluate_in_sim --policy /tmp/run/policy --task box
//       --episodes 20 --report-dir /tmp/run/eval
//   rosrun oril_study evaluate_in_sim --source scripted/expert --task box
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "oril_episodes/evaluation_report.h"
#include "oril_study/sim_evaluation.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Evaluates a policy artifact (or a scripted agent) in the simulator, "
      "in-process, with the policy node's observation assembly and safety "
      "filter"};
  std::string policy, source, name = "policy", report_dir, sim_config,
                              deploy_config;
  oril_study::SimEvaluationOptions options;
  auto* policy_option =
      app.add_option("--policy", policy, "policy artifact folder");
  app.add_option("--source", source,
                 "scripted agent instead of a policy (scripted/expert, ...)")
      ->excludes(policy_option);
  app.add_option("--name", name,
                 "policy name in the report (source policy/<name>)");
  app.add_option("--task", options.task, "reach, lift, slide, box, ...")
      ->capture_default_str();
  app.add_option("--episodes", options.episodes)->capture_default_str();
  app.add_option("--base-seed", options.base_seed,
                 "episode i uses seed base_seed + i")
      ->capture_default_str();
  app.add_option("--episode-length", options.episode_length,
                 "control steps per episode")
      ->capture_default_str();
  bool sampled = false;
  app.add_flag("--sampled", sampled,
               "sample actions (default: mode of the most likely component)");
  app.add_option("--seed", options.policy_seed, "seed of sampled actions");
  app.add_option("--device", options.device)->capture_default_str();
  app.add_option("--sim-config", sim_config,
                 "bridge config (oril_bringup/config/sim.yaml)");
  app.add_option("--deploy-config", deploy_config,
                 "policy node config for the safety limits "
                 "(oril_bringup/config/deploy.yaml)");
  app.add_option("--report-dir", report_dir,
                 "write episodes.csv and summary.json here");
  app.add_option("--trace", options.trace_path,
                 "write a per-step CSV (reward, tool, object, command)");
  app.add_flag("--safety-filter", options.filter_scripted,
               "with --source: pass the agent's commands through the "
               "deployed safety filter: the velocity and per-step change "
               "limits of --deploy-config (required with it)");
  bool quiet = false;
  app.add_flag("--quiet", quiet, "no line per episode");
  CLI11_PARSE(app, argc, argv);
  if (policy.empty() && source.empty()) {
    std::fprintf(stderr, "evaluate_in_sim: give --policy or --source\n");
    return 2;
  }
  if (options.filter_scripted && source.empty()) {
    std::fprintf(stderr,
                 "evaluate_in_sim: --safety-filter is for --source agents (a "
                 "policy's commands always pass the filter)\n");
    return 2;
  }
  if (options.filter_scripted && deploy_config.empty()) {
    std::fprintf(stderr,
                 "evaluate_in_sim: --safety-filter needs --deploy-config (the "
                 "limits to filter with)\n");
    return 2;
  }
  options.deterministic = !sampled;
  try {
    if (!sim_config.empty()) oril_study::ReadSimConfig(sim_config, &options);
    if (!deploy_config.empty()) {
      oril_study::ReadDeployConfig(deploy_config, &options);
    }
    auto print = [&](const oril_episodes::EpisodeResult& r) {
      if (quiet) return;
      std::printf("episode %d seed %u: return %.0f, %s\n", r.index, r.seed,
                  r.episode_return, r.success ? "success" : "failure");
      std::fflush(stdout);
    };
    const auto results =
        policy.empty()
            ? oril_study::EvaluateScriptedInSim(source, options, print)
            : oril_study::EvaluatePolicyInSim(policy, name, options, print);
    oril_episodes::ReportInfo info;
    info.label = policy.empty() ? source : "policy/" + name;
    info.task = options.task;
    info.base_seed = options.base_seed;
    info.episode_length = options.episode_length;
    if (!report_dir.empty()) {
      oril_episodes::WriteReport(report_dir, info, results);
    }
    std::printf("%s\n", oril_episodes::SummaryLine(
                            info, oril_episodes::Summarize(results))
                            .c_str());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "evaluate_in_sim: %s\n", error.what());
    return 1;
  }
  return 0;
}
