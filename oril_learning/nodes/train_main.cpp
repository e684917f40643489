// `rosrun oril_learning train --config train.yaml`: trains from bags with no
// master. Ctrl-C saves a checkpoint; the same command resumes.
#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "oril_learning/learner.h"

namespace {

std::atomic<bool> g_stop{false};

void OnSignal(int) { g_stop = true; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Train an ORIL agent (or a baseline) offline from episode bags."};
  std::string config_path, output_dir;
  int64_t steps = 0;
  std::vector<std::string> demonstrations, unlabeled;
  bool fresh = false;
  app.add_option("-c,--config", config_path, "training config YAML")
      ->required();
  app.add_option("-o,--output", output_dir,
                 "output folder (overrides training.output_dir)");
  app.add_option("-s,--steps", steps,
                 "total updates (overrides training.steps)");
  app.add_option(
      "-d,--demonstrations", demonstrations,
      "demonstration bag globs (override dataset demonstrations.bags)");
  app.add_option("-u,--unlabeled", unlabeled,
                 "unlabeled bag globs (override dataset unlabeled.bags)");
  app.add_flag("--fresh", fresh,
               "ignore an existing checkpoint and start over");
  CLI11_PARSE(app, argc, argv);

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    oril_learning::TrainingJobConfig job =
        oril_learning::LoadTrainingJobConfig(config_path);
    if (!output_dir.empty()) job.training.output_dir = output_dir;
    if (steps > 0) job.training.steps = steps;
    if (fresh) job.training.resume = false;
    if (!demonstrations.empty())
      job.dataset.demonstrations.bags = demonstrations;
    if (!unlabeled.empty()) job.dataset.unlabeled.bags = unlabeled;
    oril_learning::LearnerHooks hooks;
    hooks.log = [](const std::string& line) { std::cout << line << std::endl; };
    hooks.on_progress = [](const oril_learning::TrainingProgress& progress) {
      std::cout << oril_learning::FormatProgress(progress) << std::endl;
    };
    return oril_learning::RunLearner(job, hooks, &g_stop) ? 0 : 130;
  } catch (const std::exception& error) {
    std::cerr << "train: " << error.what() << std::endl;
    return 1;
  }
}
