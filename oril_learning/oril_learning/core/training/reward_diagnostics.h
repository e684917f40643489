// How well a learned reward measures task progress, against the simulator's
// ground truth. A diagnostic only: training, model choice and stopping never
// read it (the ground truth of a real lab's data does not exist). ROS-free.
//
// - auc: ranking of D_U's episodes by their mean learned reward, successes
//   against failures (the area under the ROC curve; 0.5 = chance, 1 = every
//   success above every failure). A reward that tells episodes apart by
//   something other than progress (e.g. the target's pose, constant in an
//   episode) ranks near chance.
// - within_episode_correlation: Pearson correlation between the learned and
//   the true reward of each transition inside one episode, averaged over
//   the episodes where both vary: does the reward rise when the task is
//   being solved, not only differ between episodes.
#ifndef ORIL_LEARNING_CORE_TRAINING_REWARD_DIAGNOSTICS_H_
#define ORIL_LEARNING_CORE_TRAINING_REWARD_DIAGNOSTICS_H_

#include <string>
#include <vector>

namespace oril_learning {

struct EpisodeRewards {
  bool unlabeled = true;       // D_U (the AUC ranks these only)
  int outcome = -1;            // 1 success, 0 failure, -1 unknown
  std::vector<float> learned;  // R(s_{t+1}) per transition
  std::vector<float> truth;    // ground-truth reward per transition; may be
                               // empty (no reward topic)
};

struct RewardDiagnostics {
  // NaN when D_U lacks successes or failures of known outcome.
  double auc = 0.0;
  int successes = 0, failures = 0;  // D_U episodes ranked
  // NaN when no episode has varying learned and true rewards.
  double within_episode_correlation = 0.0;
  int correlated_episodes = 0;
};

RewardDiagnostics ComputeRewardDiagnostics(
    const std::vector<EpisodeRewards>& episodes);

// One JSON object with the fields above (NaN as null) and a note that the
// figures are a diagnostic of the ground truth.
std::string RewardDiagnosticsToJson(const RewardDiagnostics& diagnostics);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_TRAINING_REWARD_DIAGNOSTICS_H_
