#include "oril_learning/ros/learner.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "oril_learning/core/data/sharding.h"
#include "oril_learning/core/training/distributed.h"
#include "oril_learning/ros/annotated_bag.h"

namespace oril_learning {

std::string FormatProgress(const TrainingProgress& p) {
  const int eta = static_cast<int>(p.eta_seconds + 0.5);
  char head[160];
  std::snprintf(head, sizeof(head),
                "step %lld/%lld (%.0f%%) %.1f steps/s ETA %dh%02dm%02ds",
                static_cast<long long>(p.step), static_cast<long long>(p.total),
                100.0 * p.step / std::max<int64_t>(p.total, 1),
                p.steps_per_second, eta / 3600, eta / 60 % 60, eta % 60);
  std::string line = head;
  for (const auto& [name, value] : p.metrics) {
    if (name == "step") continue;
    char item[96];
    std::snprintf(item, sizeof(item), " %s=%.4g", name.c_str(), value);
    line += item;
  }
  return line;
}

bool RunLearner(const TrainingJobConfig& job, const LearnerHooks& hooks,
                const std::atomic<bool>* stop) {
  const DistributedOptions& dist = job.distributed;
  ValidateDistributedOptions(dist);
  // Fails before joining the group or loading data: each batch size must
  // divide by the number of ranks.
  PerRankBatch(job.agent, dist.world_size);
  std::shared_ptr<DataParallel> parallel;
  std::string who = "learner";
  if (dist.world_size > 1) {
    who += "[rank " + std::to_string(dist.rank) + "/" +
           std::to_string(dist.world_size) + "]";
    hooks.log(who + ": joining the group at " + dist.master_addr + ":" +
              std::to_string(dist.master_port) + " (timeout " +
              std::to_string(static_cast<int>(dist.timeout)) + " s)");
    parallel = std::make_shared<DataParallel>(dist);
  }
  // Rank 0 converts the bags (or maps the cache) first; the others then
  // map the cache it wrote instead of converting into the same folder at
  // once. Converting takes long; a rank 0 that dies is noticed at once.
  constexpr std::chrono::hours kDatasetTimeout{2};
  std::shared_ptr<CachedDataset> data;
  if (!parallel || parallel->is_primary()) {
    data =
        std::make_shared<CachedDataset>(LoadBagDataset(job.dataset, hooks.log));
  }
  if (parallel) parallel->Barrier(kDatasetTimeout);
  if (!data) {
    data =
        std::make_shared<CachedDataset>(LoadBagDataset(job.dataset, hooks.log));
  }
  TrainingOptions options = job.training;
  // The policy node reads how observations were built from topics; every
  // exported artifact (final and snapshots) gets it.
  options.artifact_dataset_yaml = DatasetConfigToYaml(job.dataset);
  TrainingRun run(options, job.agent, data, parallel);
  for (const std::string& note : run.agent().ShardNotes()) {
    hooks.log(who + ": shard " + note);
  }
  if (run.resumed_from() > 0) {
    hooks.log(who + ": resuming " + job.agent.agent + " from step " +
              std::to_string(run.resumed_from()) + " in " + run.output_dir());
  } else {
    hooks.log(who + ": training " + job.agent.agent + " for " +
              std::to_string(job.training.steps) + " steps into " +
              run.output_dir());
  }
  const std::string annotated_dir =
      (std::filesystem::path(run.output_dir()) / "annotated_bags").string();
  const auto annotate = [&](const EpisodeAnnotation& annotation) {
    if (!job.annotate_bags) return;
    try {
      WriteAnnotatedBag(annotation, annotated_dir);
    } catch (const std::exception& error) {
      hooks.log(who + ": no annotated bag: " + error.what());
    }
  };
  const bool finished = run.Run(hooks.on_progress, annotate, stop);
  if (!run.is_primary()) {
    hooks.log(who + (finished ? ": done (rank 0 writes the run folder)"
                              : ": interrupted at step " +
                                    std::to_string(run.agent().step())));
    return finished;
  }
  hooks.log(finished ? who + ": done; policy in " + run.output_dir() + "/policy"
                     : who + ": interrupted at step " +
                           std::to_string(run.agent().step()) +
                           "; checkpoint saved, run again to resume");
  return finished;
}

}  // namespace oril_learning
