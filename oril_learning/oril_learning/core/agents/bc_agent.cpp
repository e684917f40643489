// Behaviour cloning baselines: GMM maximum likelihood on D_E (BC_pos) or on
// D_E + D_U (BC_all).
#include <ATen/ATen.h>
#include <torch/types.h>

#include <optional>
#include <stdexcept>

#include "oril_learning/core/agents/agent_base.h"
#include "oril_learning/core/networks/clipped_adam.h"

namespace oril_learning {
namespace {

class BcAgent : public AgentBase {
 public:
  BcAgent(const AgentConfig& config, std::shared_ptr<const Dataset> dataset,
          std::shared_ptr<DataParallel> parallel)
      : AgentBase(config, std::move(dataset), std::move(parallel)) {
    if (kind_.demonstrations_only) {
      if (pools_.expert.numel() == 0) {
        throw std::invalid_argument(
            "agent BC_pos needs demonstrations: D_E is empty");
      }
      sampler_.emplace(pools_.expert, "D_E");
    } else {
      sampler_.emplace(pools_.all, "D_E + D_U");
    }
    std::vector<torch::Tensor> parameters = encoder_->parameters();
    for (const torch::Tensor& p : policy_->parameters()) {
      parameters.push_back(p);
    }
    for (const torch::Tensor& p : AuxiliaryParameters()) {
      parameters.push_back(p);
    }
    optimizer_ = std::make_unique<ClippedAdam>(
        parameters, torch::optim::AdamOptions(config.bc.learning_rate),
        config.bc.gradient_clip);
    RegisterModule("encoder", encoder_.get());
    RegisterModule("policy", policy_.get());
    RegisterOptimizer("policy", optimizer_.get());
  }

  Metrics Step() override {
    ++step_;
    const TransitionBatch batch = dataset_->Transitions(
        sampler_->Sample(config_.bc.batch_size, host_generator_));
    const NetworkInput input = AugmentInput(Prepare(batch.observation));
    const at::Tensor action =
        normalization_.NormalizeAction(batch.action.to(device_));
    const at::Tensor features = encoder_->forward(input.state, input.image);
    const GaussianMixture mixture = policy_->forward(features);
    at::Tensor loss =
        -(GmmLogProb(mixture, action) *
          GmmNllWeights(mixture, action, config_.network.nll_beta))
             .mean();
    const double value = loss.item<double>();
    CheckFinite(value, "bc loss");
    Metrics metrics = {{"step", static_cast<double>(step_)},
                       {"bc_loss", value}};
    const at::Tensor final_state = FinalStateLoss(features, batch);
    if (final_state.defined()) {
      metrics["final_state_loss"] = final_state.item<double>();
      CheckFinite(metrics["final_state_loss"], "final-state loss");
      loss = loss + final_state;
    }
    const at::Tensor contrast = EpisodeContrastLoss();
    if (contrast.defined()) {
      metrics["contrast_loss"] = contrast.item<double>();
      CheckFinite(metrics["contrast_loss"], "episode-contrast loss");
      loss = loss + contrast;
    }
    optimizer_->ClearGradients();
    loss.backward();
    SyncGradients(optimizer_->param_groups()[0].params());
    optimizer_->ClipAndStep();
    UpdatePolicyAverage();
    return metrics;
  }

  double FlopsPerStep() const override {
    return 3.0 * static_cast<double>(config_.bc.batch_size) *
               (encoder_->ForwardFlops() + policy_->ForwardFlops()) +
           AuxiliaryFlopsPerStep();
  }

 private:
  std::optional<Sampler> sampler_;
  std::unique_ptr<ClippedAdam> optimizer_;
};

}  // namespace

std::unique_ptr<AgentBase> MakeBcAgent(const AgentConfig& config,
                                       std::shared_ptr<const Dataset> dataset,
                                       std::shared_ptr<DataParallel> parallel) {
  return std::make_unique<BcAgent>(config, std::move(dataset),
                                   std::move(parallel));
}

}  // namespace oril_learning
