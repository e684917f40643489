#include "oril_learning/reward_model.h"

#include <torch/nn/utils/clip_grad.h>

#include <cmath>
#include <stdexcept>
#include <utility>

namespace oril_learning {

RewardModel::RewardModel(RewardLoss loss, const RewardConfig& config,
                         const ObservationSpec& spec,
                         const NetworkConfig& network,
                         const c10::Device& device, GradientHook sync_gradients)
    : loss_(loss), config_(config), sync_gradients_(std::move(sync_gradients)) {
  net_ = RewardNet(spec, network);
  target_ = RewardNet(spec, network);
  net_->to(device);
  target_->to(device);
  CopyParameters(*net_, *target_);
  optimizer_ = std::make_unique<torch::optim::Adam>(
      net_->parameters(), torch::optim::AdamOptions(config.learning_rate));
}

torch::Tensor RewardModel::Loss(const NetworkInput& expert,
                                const NetworkInput& unlabeled,
                                const NetworkInput& early_expert,
                                const NetworkInput& early_unlabeled) {
  const torch::Tensor expert_logits = net_->forward(expert.state, expert.image);
  const torch::Tensor unlabeled_logits =
      net_->forward(unlabeled.state, unlabeled.image);
  last_expert_logits_ = expert_logits.detach();
  last_unlabeled_logits_ = unlabeled_logits.detach();
  switch (loss_) {
    case RewardLoss::kClassifier:
      return ClassifierLoss(expert_logits, unlabeled_logits);
    case RewardLoss::kPositiveUnlabeled:
      return PuLoss(expert_logits, unlabeled_logits, config_.eta,
                    config_.non_negative);
    case RewardLoss::kTrail:
      return TrailLoss(
          expert_logits, unlabeled_logits,
          net_->forward(early_expert.state, early_expert.image),
          net_->forward(early_unlabeled.state, early_unlabeled.image));
  }
  throw std::logic_error("unknown reward loss");
}

std::map<std::string, double> RewardModel::Update(
    const NetworkInput& expert, const NetworkInput& unlabeled,
    const NetworkInput& early_expert, const NetworkInput& early_unlabeled,
    at::Generator host_generator, at::Generator generator) {
  const AugmentationConfig& augmentation = config_.augmentation;
  const NetworkInput aug_expert =
      Augment(expert, augmentation, host_generator, generator);
  const NetworkInput aug_unlabeled =
      Augment(unlabeled, augmentation, host_generator, generator);
  NetworkInput aug_early_expert, aug_early_unlabeled;
  if (loss_ == RewardLoss::kTrail) {
    aug_early_expert =
        Augment(early_expert, augmentation, host_generator, generator);
    aug_early_unlabeled =
        Augment(early_unlabeled, augmentation, host_generator, generator);
  }
  const torch::Tensor loss =
      Loss(aug_expert, aug_unlabeled, aug_early_expert, aug_early_unlabeled);
  const double value = loss.item<double>();
  if (!std::isfinite(value)) {
    throw std::runtime_error("reward model: non-finite loss " +
                             std::to_string(value));
  }
  optimizer_->zero_grad();
  loss.backward();
  if (sync_gradients_) sync_gradients_(net_->parameters());
  torch::nn::utils::clip_grad_norm_(net_->parameters(), config_.gradient_clip);
  optimizer_->step();
  std::map<std::string, double> metrics;
  metrics["reward_loss"] = value;
  // Mean R on this update's (augmented) inputs, before the step.
  metrics["reward_expert"] =
      torch::sigmoid(last_expert_logits_).mean().item<double>();
  metrics["reward_unlabeled"] =
      torch::sigmoid(last_unlabeled_logits_).mean().item<double>();
  return metrics;
}

torch::Tensor RewardModel::Reward(const NetworkInput& input, bool use_target) {
  torch::NoGradGuard no_grad;
  RewardNet& net = use_target ? target_ : net_;
  return torch::sigmoid(net->forward(input.state, input.image));
}

}  // namespace oril_learning
