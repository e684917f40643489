#include "../benchmark/training_loop_mode.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "oril_learning/core/agents/agent.h"
#include "oril_learning/core/config/training_config.h"
#include "oril_learning/core/training/training_run.h"
#include "oril_learning/ros/bag_dataset.h"
#include "oril_learning/ros/learner.h"

namespace oril_learning {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double SecondsBetween(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

double UpdateOnlyRate(const AgentConfig& config,
                      const std::shared_ptr<const Dataset>& dataset,
                      const TrainingLoopModeOptions& options) {
  auto agent = MakeAgent(config, dataset);
  for (int i = 0; i < options.warmup; ++i) agent->Step();
  const Clock::time_point start = Clock::now();
  for (int i = 0; i < options.update_steps; ++i) agent->Step();
  return options.update_steps / SecondsBetween(start, Clock::now());
}

struct LoopTimes {
  double rate = 0.0;    // [updates/s] start of Run to its last progress
  double finish = 0.0;  // [s] after it: final checkpoint, policy, annotations
};

// The run `train` makes, into a scratch folder: each progress line is
// formatted as the CLI formats it (and dropped), checkpoints are written.
LoopTimes RealLoop(const AgentConfig& config,
                   const std::shared_ptr<const CachedDataset>& data,
                   const TrainingOptions& options) {
  TrainingRun run(options, config, data);
  const Clock::time_point start = Clock::now();
  Clock::time_point last_progress = start;
  size_t characters = 0;
  const bool finished = run.Run([&](const TrainingProgress& progress) {
    characters += FormatProgress(progress).size();
    last_progress = Clock::now();
  });
  if (!finished || characters == 0) {
    throw std::runtime_error("the training loop did not finish");
  }
  LoopTimes times;
  times.rate = options.steps / SecondsBetween(start, last_progress);
  times.finish = SecondsBetween(last_progress, Clock::now());
  return times;
}

}  // namespace

int RunTrainingLoopMode(const TrainingLoopModeOptions& options) {
  const TrainingJobConfig job = LoadTrainingJobConfig(options.config);
  const auto data = std::make_shared<const CachedDataset>(LoadBagDataset(
      job.dataset, [](const std::string& line) { std::cout << line << "\n"; }));
  const std::shared_ptr<const Dataset> dataset(data, &data->dataset);
  std::vector<std::string> agents = options.agents;
  if (agents.empty()) agents.push_back(job.agent.agent);

  // The config's logging and checkpoints; a period longer than the timed
  // loop is shortened to it, so every figure includes at least one of each.
  TrainingOptions training = job.training;
  training.steps = options.loop_steps;
  training.resume = false;
  training.log_every = std::min<int64_t>(training.log_every, training.steps);
  training.checkpoint_every =
      std::min<int64_t>(training.checkpoint_every, training.steps);
  training.snapshot_every = 0;
  training.artifact_dataset_yaml = DatasetConfigToYaml(job.dataset);
  const fs::path scratch =
      fs::temp_directory_path() /
      ("oril_training_loop_benchmark_" + std::to_string(getpid()));

  std::printf(
      "dataset: %zu episodes, %lld steps (%s); loop: %lld steps, log every "
      "%lld, checkpoint every %lld\n",
      data->episodes.size(), static_cast<long long>(dataset->num_steps()),
      options.config.c_str(), static_cast<long long>(training.steps),
      static_cast<long long>(training.log_every),
      static_cast<long long>(training.checkpoint_every));
  std::printf("%-7s %13s %13s %11s %10s\n", "agent", "update-only/s",
              "real loop/s", "loop/update", "finish s");
  for (const std::string& name : agents) {
    AgentConfig config = job.agent;
    config.agent = name;
    if (options.update_threads >= 0)
      config.update_threads = options.update_threads;
    config.runtime.block_cache = options.block_cache;
    const double update = UpdateOnlyRate(config, dataset, options);
    training.output_dir = (scratch / name).string();
    const LoopTimes loop = RealLoop(config, data, training);
    std::printf("%-7s %13.2f %13.2f %10.1f%% %10.1f\n", name.c_str(), update,
                loop.rate, 100.0 * loop.rate / update, loop.finish);
    std::fflush(stdout);
  }
  fs::remove_all(scratch);
  return 0;
}

}  // namespace oril_learning
