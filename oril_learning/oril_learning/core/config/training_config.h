// The one YAML file a training run is started from:
//
//   dataset: <path to a dataset config> | { ...dataset config keys... }
//   agent:   { ...agent config keys (config.h)... }
//   training: { output_dir, steps, log_every, checkpoint_every, resume }
//   annotate_bags: true   # write a copy of each bag with a `reward` topic
//   distributed: { world_size, rank, master_addr, master_port, backend,
//                  timeout }  # data-parallel (distributed.h); optional
//
// Relative paths (dataset file, bag globs, cache_dir, output_dir) are taken
// relative to the folder of this file. Unknown keys are errors. ROS-free.
#ifndef ORIL_LEARNING_CORE_CONFIG_TRAINING_CONFIG_H_
#define ORIL_LEARNING_CORE_CONFIG_TRAINING_CONFIG_H_

#include <string>

#include "oril_learning/core/config/config.h"
#include "oril_learning/core/data/dataset_config.h"
#include "oril_learning/core/training/distributed.h"
#include "oril_learning/core/training/training_run.h"

namespace oril_learning {

struct TrainingJobConfig {
  DatasetConfig dataset;
  AgentConfig agent;
  TrainingOptions training;
  bool annotate_bags = true;
  // As in the file; the tools then apply the environment (RANK,
  // WORLD_SIZE, MASTER_ADDR, MASTER_PORT) and their flags/parameters.
  DistributedOptions distributed;
};

// Throws std::invalid_argument naming the file and key.
TrainingJobConfig LoadTrainingJobConfig(const std::string& path);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_CONFIG_TRAINING_CONFIG_H_
