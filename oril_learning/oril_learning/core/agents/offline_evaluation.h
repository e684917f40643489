// How closely a policy's deterministic action follows the actions recorded
// in episodes it did not train on: the offline check of an imitation (the
// camera learning test compares a camera policy with a blind one by it).
#ifndef ORIL_LEARNING_CORE_AGENTS_OFFLINE_EVALUATION_H_
#define ORIL_LEARNING_CORE_AGENTS_OFFLINE_EVALUATION_H_

#include <cstdint>
#include <string>
#include <vector>

#include "oril_learning/core/agents/policy.h"
#include "oril_learning/core/data/dataset.h"

namespace oril_learning {

struct EpisodeActionError {
  std::string id;
  EpisodeLabel label = EpisodeLabel::kUnlabeled;
  int64_t steps = 0;
  // Mean over steps and action entries of the squared error, each entry in
  // units of the policy's action standard deviation (its normalisation), so
  // joints of different speed ranges weigh alike.
  double mean_squared_error = 0.0;
};

struct ActionErrorReport {
  std::vector<EpisodeActionError> episodes;  // the dataset's order
  int64_t steps = 0;
  // Over all steps of all episodes: each step weighs the same.
  double mean_squared_error = 0.0;
};

// The policy's action (deterministic or sampled) on every step of every
// episode against the recorded action. Throws std::invalid_argument when
// the dataset's observation or actions are not the policy's (naming both).
ActionErrorReport EvaluateActionError(Policy& policy, const Dataset& dataset,
                                      bool deterministic = true,
                                      int64_t batch_size = 256);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_AGENTS_OFFLINE_EVALUATION_H_
