#include "oril_learning/learner.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "oril_learning/annotated_bag.h"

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
  auto data =
      std::make_shared<CachedDataset>(LoadBagDataset(job.dataset, hooks.log));
  TrainingOptions options = job.training;
  // The policy node reads how observations were built from topics.
  options.artifact_dataset_yaml = DatasetConfigToYaml(job.dataset);
  TrainingRun run(options, job.agent, data);
  if (run.resumed_from() > 0) {
    hooks.log("learner: resuming " + job.agent.agent + " from step " +
              std::to_string(run.resumed_from()) + " in " + run.output_dir());
  } else {
    hooks.log("learner: training " + job.agent.agent + " for " +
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
      hooks.log(std::string("learner: no annotated bag: ") + error.what());
    }
  };
  const bool finished = run.Run(hooks.on_progress, annotate, stop);
  hooks.log(finished
                ? "learner: done; policy in " + run.output_dir() + "/policy"
                : "learner: interrupted at step " +
                      std::to_string(run.agent().step()) +
                      "; checkpoint saved, run again to resume");
  return finished;
}

}  // namespace oril_learning
