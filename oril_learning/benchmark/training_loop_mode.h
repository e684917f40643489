// The learner benchmark's second mode (`--config train.yaml`): on the real
// dataset of a training config, each agent's update-only rate (Agent::Step
// in a tight loop, as the synthetic mode times it) beside the rate of the
// real loop `train` runs (TrainingRun::Run with the config's metrics,
// logging and checkpoints), and their ratio, so the loop around the update
// cannot grow unnoticed.
#ifndef ORIL_LEARNING_BENCHMARK_TRAINING_LOOP_MODE_H_
#define ORIL_LEARNING_BENCHMARK_TRAINING_LOOP_MODE_H_

#include <string>
#include <vector>

namespace oril_learning {

struct TrainingLoopModeOptions {
  std::string config;               // a training config (train.yaml)
  std::vector<std::string> agents;  // empty = the config's agent
  int update_steps = 200;           // timed update-only steps
  int loop_steps = 600;             // steps of the real loop
  int warmup = 3;                   // untimed update-only steps first
  int update_threads = -1;          // -1 = the config's update_threads
  bool block_cache = true;          // RuntimeOptions::block_cache
};

// Prints the table; returns the process exit code.
int RunTrainingLoopMode(const TrainingLoopModeOptions& options);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_BENCHMARK_TRAINING_LOOP_MODE_H_
