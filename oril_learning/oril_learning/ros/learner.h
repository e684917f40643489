// What `train` (CLI) and `learner_node` share: dataset from bags, one
// training run, annotated bags. No master needed; the node only adds topics.
#ifndef ORIL_LEARNING_ROS_LEARNER_H_
#define ORIL_LEARNING_ROS_LEARNER_H_

#include <atomic>
#include <functional>
#include <string>

#include "oril_learning/core/config/training_config.h"
#include "oril_learning/core/training/training_run.h"
#include "oril_learning/ros/bag_dataset.h"

namespace oril_learning {

struct LearnerHooks {
  LogFunction log;
  TrainingRun::ProgressCallback on_progress;
};

// One line for the console: step, percent, rate, ETA and the main losses.
std::string FormatProgress(const TrainingProgress& progress);

// Runs the job; returns true when training finished, false when *stop
// interrupted it (a checkpoint was saved: run again to resume). Throws on
// bad config or data, before any training. With job.distributed.world_size
// > 1 this process is one rank of a data-parallel job (distributed.h):
// it joins the group, rank 0 loads the dataset first (building the cache),
// then the others; rank 0 alone writes the run folder.
bool RunLearner(const TrainingJobConfig& job, const LearnerHooks& hooks,
                const std::atomic<bool>* stop);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_ROS_LEARNER_H_
