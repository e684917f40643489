// One training run in an output folder (oril_learning/README.md, "From bags to
// a trained policy"): resolved config, metrics CSV, atomic checkpoints for
// exact resume, the policy artifact and learned-reward annotations per episode.
// The learner CLI and the learner node both drive this class; it is ROS-free
// (ROS-side outputs such as the annotated bags hang off the callbacks).
//
// clang-format off
//   <output_dir>/
//     resolved_config.yaml  agent config with every default filled in
//     dataset_report.yaml   episodes used (label, source, length), bags skipped
//     metrics.csv           step,metric,value (long format: agents differ)
//     checkpoint/           latest checkpoint (networks, optimisers, RNG)
//     policy/               policy artifact for the policy node
//     annotations/          <episode_id>.csv, summary.csv and
//                           reward_diagnostics.json (reward agents)
// clang-format on
#ifndef ORIL_LEARNING_CORE_TRAINING_TRAINING_RUN_H_
#define ORIL_LEARNING_CORE_TRAINING_TRAINING_RUN_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "oril_learning/core/agents/agent.h"
#include "oril_learning/core/config/config.h"
#include "oril_learning/core/data/dataset_cache.h"

namespace oril_learning {

class DataParallel;

struct TrainingOptions {
  std::string output_dir;           // created if missing
  int64_t steps = 20000;            // total updates of the run
  int64_t log_every = 100;          // [updates] metrics row + progress callback
  int64_t checkpoint_every = 2000;  // [updates]
  bool resume = true;  // continue from <output_dir>/checkpoint if present
  // [updates] also export the policy as <output_dir>/snapshots/step_<N>
  // every N updates (evaluations during training); 0 = only at the end.
  int64_t snapshot_every = 0;
  // Written as dataset.yaml into every exported policy artifact (final and
  // snapshots): how the policy node builds observations from topics. Empty
  // = none.
  std::string artifact_dataset_yaml;
};

// The schedule's keys (a training config's `training:` map and the run's
// resolved_config.yaml), each named once for reader and writer
// (config_keys.h). The job file also reads output_dir and resume.
template <typename Options, typename Keys>
void VisitTrainingScheduleKeys(Options& options, Keys& keys) {
  keys.Key("steps", options.steps);
  keys.Key("log_every", options.log_every);
  keys.Key("checkpoint_every", options.checkpoint_every);
  keys.Key("snapshot_every", options.snapshot_every);
}

// annotations/<this>: the learned reward's AUC and within-episode
// correlation against the ground truth (reward_diagnostics.h).
constexpr char kRewardDiagnosticsFile[] = "reward_diagnostics.json";

// <output_dir>/snapshots/step_<step> (step zero-padded to 8 digits).
std::string SnapshotDir(const std::string& output_dir, int64_t step);

struct TrainingProgress {
  int64_t step = 0, total = 0;
  double steps_per_second = 0.0;
  double eta_seconds = 0.0;  // at the current rate
  Metrics metrics;           // of the latest update
};

// Learned rewards of one episode: reward[t] = R(s_t+1), the reward of
// transition t (one fewer than stamps: the last step has no successor).
struct EpisodeAnnotation {
  const EpisodeRecord* episode = nullptr;
  std::vector<int64_t> stamps;  // [ns] of each step
  std::vector<float> reward;
};

class TrainingRun {
 public:
  using ProgressCallback = std::function<void(const TrainingProgress&)>;
  using AnnotationCallback = std::function<void(const EpisodeAnnotation&)>;

  // Throws std::invalid_argument on bad options or an agent that cannot
  // train on this dataset (e.g. no demonstrations).
  //
  // Data-parallel (`parallel` with world_size > 1; every rank constructs
  // and runs its TrainingRun on the same output_dir): rank 0 alone writes
  // the folder; every rank resumes from rank 0's checkpoint, so the folder
  // must be shared (or copied to every machine). Throws std::runtime_error
  // when the ranks would resume from different steps.
  TrainingRun(TrainingOptions options, const AgentConfig& config,
              std::shared_ptr<const CachedDataset> data,
              std::shared_ptr<DataParallel> parallel = nullptr);

  // Trains until options.steps or until *stop turns true (then saves a
  // checkpoint and returns false: run again to resume). At the end exports
  // the policy and annotations and returns true. Data-parallel: the ranks
  // agree every update on whether any of them was asked to stop, so all
  // stop after the same update; logged metrics are the mean over ranks and
  // only rank 0 calls the callbacks.
  bool Run(const ProgressCallback& on_progress,
           const AnnotationCallback& on_annotation = {},
           const std::atomic<bool>* stop = nullptr);

  // Update the run resumed from (0 for a fresh run).
  int64_t resumed_from() const { return resumed_from_; }
  Agent& agent() { return *agent_; }
  const std::string& output_dir() const { return options_.output_dir; }
  // True unless this is a rank > 0 of a data-parallel run.
  bool is_primary() const { return primary_; }

 private:
  // Refuses (on every rank) to continue a loaded checkpoint under other
  // learning settings than it was trained with (its settings.yaml).
  void CheckResumedSettings(const std::string& out_dir, bool loaded) const;
  void SaveCheckpoint();
  // The agent's artifact plus options_.artifact_dataset_yaml.
  void ExportPolicy(const std::string& dir) const;
  void WriteAnnotations(const AnnotationCallback& on_annotation);

  TrainingOptions options_;
  AgentConfig config_;
  std::shared_ptr<const CachedDataset> data_;
  std::shared_ptr<DataParallel> parallel_;  // null: single process
  bool primary_ = true;
  std::unique_ptr<Agent> agent_;
  int64_t resumed_from_ = 0;
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_TRAINING_TRAINING_RUN_H_
