// Learned reward models R(s) in (0, 1) contrasting demonstration states
// with unlabeled ones (oril_learning/README.md, "The learning core"): ORIL_R
// (classifier), ORIL_P (positive-unlabeled, eta, optionally non-negative),
// ORIL_T (TRAIL early state constraint). FR has no model (the agent labels by
// episode).
#ifndef ORIL_LEARNING_CORE_NETWORKS_REWARD_MODEL_H_
#define ORIL_LEARNING_CORE_NETWORKS_REWARD_MODEL_H_

#include <ATen/core/Generator.h>
#include <c10/core/Device.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "oril_learning/core/config/config.h"
#include "oril_learning/core/networks/augmentation.h"
#include "oril_learning/core/networks/clipped_adam.h"
#include "oril_learning/core/networks/networks.h"

namespace oril_learning {

enum class RewardLoss { kClassifier, kPositiveUnlabeled, kTrail };

// Called with the network's parameters between backward() and clipping
// (data-parallel: averages their gradients over the ranks).
using GradientHook = std::function<void(const std::vector<torch::Tensor>&)>;

// The part of an observation the reward model sees: config.observation_keys
// of `spec` (all of it when empty), in the spec's order. Throws
// std::invalid_argument naming the key and the observation's keys when a
// listed key is not in `spec`, or when nothing is left.
ObservationSpec RewardObservationSpec(const ObservationSpec& spec,
                                      const RewardConfig& config);

class RewardModel {
 public:
  // `spec`: the agent's whole observation; the model keeps the columns and
  // image RewardObservationSpec selects. Every NetworkInput below is of the
  // whole observation.
  RewardModel(RewardLoss loss, const RewardConfig& config,
              const ObservationSpec& spec, const NetworkConfig& network,
              const c10::Device& device, GradientHook sync_gradients = {});

  // The inputs of one update, augmented: the update's only random draws,
  // kept apart from its arithmetic so that an agent can draw them in its
  // own order and run Step on another thread (update_threads).
  struct UpdateInputs {
    NetworkInput expert, unlabeled, early_expert, early_unlabeled;
  };
  UpdateInputs Augmented(const NetworkInput& expert,
                         const NetworkInput& unlabeled,
                         const NetworkInput& early_expert,
                         const NetworkInput& early_unlabeled,
                         at::Generator host_generator,
                         at::Generator generator) const;
  // One Adam step on Loss over `inputs`; returns metrics (reward_loss,
  // reward_expert, reward_unlabeled [mean R]). Throws std::runtime_error on
  // a non-finite loss. Touches only the online network, its optimiser and
  // the logits it keeps for these metrics (and calls the gradient hook).
  std::map<std::string, double> Step(const UpdateInputs& inputs);
  // R(s) in (0, 1) without gradient, from the target (or online) network.
  torch::Tensor Reward(const NetworkInput& input, bool use_target);

  // The target copies the online network, or its average (reward.average).
  void UpdateTarget();
  RewardNet& net() { return net_; }
  RewardNet& target() { return target_; }
  // reward.average: the averaged network and the updates averaged so far
  // (int64 scalar); null / undefined when off.
  RewardNet& average() { return average_; }
  torch::Tensor& average_updates() { return average_updates_; }
  torch::optim::Adam& optimizer() { return *optimizer_; }
  double ForwardFlops() const { return net_->ForwardFlops(); }

 private:
  // The selected columns of the state, and the image when kept.
  NetworkInput Select(const NetworkInput& input) const;
  // The loss on (augmented, selected) expert vs unlabeled states; `early_*`
  // are used by ORIL_T only (may be empty otherwise).
  torch::Tensor Loss(const NetworkInput& expert, const NetworkInput& unlabeled,
                     const NetworkInput& early_expert,
                     const NetworkInput& early_unlabeled);

  RewardLoss loss_;
  torch::Tensor columns_;  // state columns kept; undefined = all
  bool keep_image_ = true;
  RewardConfig config_;
  GradientHook sync_gradients_;
  RewardNet net_{nullptr};
  RewardNet target_{nullptr};
  RewardNet average_{nullptr};
  torch::Tensor average_updates_;
  std::unique_ptr<ClippedAdam> optimizer_;
  torch::Tensor last_expert_logits_, last_unlabeled_logits_;
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_NETWORKS_REWARD_MODEL_H_
