#include "oril_learning/core/networks/reward_model.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace oril_learning {

ObservationSpec RewardObservationSpec(const ObservationSpec& spec,
                                      const RewardConfig& config) {
  const std::vector<std::string>& keys = config.observation_keys;
  if (keys.empty()) return spec;
  auto listed = [&keys](const std::string& key) {
    return std::find(keys.begin(), keys.end(), key) != keys.end();
  };
  std::string known;
  for (const auto& entry : spec.vector_keys) known += " " + entry.first;
  if (spec.has_image()) known += " " + spec.image_key;
  for (const std::string& key : keys) {
    const bool is_vector =
        std::any_of(spec.vector_keys.begin(), spec.vector_keys.end(),
                    [&key](const auto& entry) { return entry.first == key; });
    if (!is_vector && !(spec.has_image() && key == spec.image_key)) {
      throw std::invalid_argument("reward.observation_keys: '" + key +
                                  "' is not an observation key (the "
                                  "dataset's keys:" +
                                  known + ")");
    }
  }
  ObservationSpec out;
  for (const auto& entry : spec.vector_keys) {
    if (listed(entry.first)) out.vector_keys.push_back(entry);
  }
  if (spec.has_image() && listed(spec.image_key)) {
    out.image_key = spec.image_key;
    out.image_height = spec.image_height;
    out.image_width = spec.image_width;
  }
  return out;
}

RewardModel::RewardModel(RewardLoss loss, const RewardConfig& config,
                         const ObservationSpec& spec,
                         const NetworkConfig& network,
                         const c10::Device& device, GradientHook sync_gradients)
    : loss_(loss), config_(config), sync_gradients_(std::move(sync_gradients)) {
  const ObservationSpec seen = RewardObservationSpec(spec, config);
  if (seen != spec) {
    std::vector<int64_t> columns;
    int64_t offset = 0;
    for (const auto& [key, size] : spec.vector_keys) {
      const bool kept = std::any_of(
          seen.vector_keys.begin(), seen.vector_keys.end(),
          [&key = key](const auto& entry) { return entry.first == key; });
      for (int64_t i = 0; kept && i < size; ++i) columns.push_back(offset + i);
      offset += size;
    }
    columns_ = torch::tensor(columns, torch::kLong).to(device);
    keep_image_ = seen.has_image();
  }
  net_ = RewardNet(seen, network);
  target_ = RewardNet(seen, network);
  net_->to(device);
  target_->to(device);
  CopyParameters(*net_, *target_);
  if (config.average > 0.0) {
    // Initialised from the global generator's state as it is now, then
    // restored: every network after this one starts as with the average
    // off. It starts as a copy anyway.
    at::Generator generator = at::detail::getDefaultCPUGenerator();
    const torch::Tensor state = generator.get_state();
    average_ = RewardNet(seen, network);
    generator.set_state(state);
    average_->to(device);
    CopyParameters(*net_, *average_);
    average_updates_ =
        torch::zeros({}, torch::TensorOptions(torch::kLong).device(device));
  }
  optimizer_ = std::make_unique<ClippedAdam>(
      net_->parameters(), torch::optim::AdamOptions(config.learning_rate),
      config.gradient_clip);
}

NetworkInput RewardModel::Select(const NetworkInput& input) const {
  if (!columns_.defined()) return input;
  NetworkInput out;
  out.state = input.state.index_select(1, columns_);
  if (keep_image_) out.image = input.image;
  return out;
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
                    config_.non_negative, config_.pu_loss);
    case RewardLoss::kTrail:
      return TrailLoss(
          expert_logits, unlabeled_logits,
          net_->forward(early_expert.state, early_expert.image),
          net_->forward(early_unlabeled.state, early_unlabeled.image));
  }
  throw std::logic_error("unknown reward loss");
}

RewardModel::UpdateInputs RewardModel::Augmented(
    const NetworkInput& expert, const NetworkInput& unlabeled,
    const NetworkInput& early_expert, const NetworkInput& early_unlabeled,
    at::Generator host_generator, at::Generator generator) const {
  // Only what the model sees is augmented.
  const AugmentationConfig& augmentation = config_.augmentation;
  UpdateInputs inputs;
  inputs.expert =
      Augment(Select(expert), augmentation, host_generator, generator);
  inputs.unlabeled =
      Augment(Select(unlabeled), augmentation, host_generator, generator);
  if (loss_ == RewardLoss::kTrail) {
    inputs.early_expert =
        Augment(Select(early_expert), augmentation, host_generator, generator);
    inputs.early_unlabeled = Augment(Select(early_unlabeled), augmentation,
                                     host_generator, generator);
  }
  return inputs;
}

std::map<std::string, double> RewardModel::Step(const UpdateInputs& inputs) {
  const torch::Tensor loss = Loss(inputs.expert, inputs.unlabeled,
                                  inputs.early_expert, inputs.early_unlabeled);
  const double value = loss.item<double>();
  if (!std::isfinite(value)) {
    throw std::runtime_error("reward model: non-finite loss " +
                             std::to_string(value));
  }
  optimizer_->ClearGradients();
  loss.backward();
  if (sync_gradients_) sync_gradients_(net_->parameters());
  optimizer_->ClipAndStep();
  if (average_) {
    MoveAverage(
        *net_, *average_,
        AverageDecay(config_.average, average_updates_.item<int64_t>()));
    average_updates_ += 1;
  }
  std::map<std::string, double> metrics;
  metrics["reward_loss"] = value;
  // Mean R on this update's (augmented) inputs, before the step.
  metrics["reward_expert"] =
      torch::sigmoid(last_expert_logits_).mean().item<double>();
  metrics["reward_unlabeled"] =
      torch::sigmoid(last_unlabeled_logits_).mean().item<double>();
  return metrics;
}

void RewardModel::UpdateTarget() {
  CopyParameters(average_ ? *average_ : *net_, *target_);
}

torch::Tensor RewardModel::Reward(const NetworkInput& input, bool use_target) {
  torch::NoGradGuard no_grad;
  RewardNet& net = use_target ? target_ : net_;
  const NetworkInput selected = Select(input);
  return torch::sigmoid(net->forward(selected.state, selected.image));
}

}  // namespace oril_learning
