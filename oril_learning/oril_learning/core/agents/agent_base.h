// What every agent shares (private to the package): data pools and
// samplers, normalisation, RNGs, the step counter, the observation encoder
// and GMM policy that the artifact holds (or their moving average, with
// policy_average), and checkpointing of whatever
// modules, optimisers and tensors the agent registers.
#ifndef ORIL_LEARNING_CORE_AGENTS_AGENT_BASE_H_
#define ORIL_LEARNING_CORE_AGENTS_AGENT_BASE_H_

#include <ATen/core/Generator.h>
#include <c10/core/Device.h>
#include <torch/optim/optimizer.h>

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "oril_learning/core/agents/agent.h"
#include "oril_learning/core/networks/augmentation.h"
#include "oril_learning/core/networks/networks.h"

namespace oril_learning {

class AgentBase : public Agent {
 public:
  int64_t step() const override { return step_; }
  const std::string& name() const override { return name_; }
  void SaveCheckpoint(const std::string& dir) const override;
  void LoadCheckpoint(const std::string& dir) override;
  void GatherRankStates() override;
  void ExportPolicy(const std::string& dir,
                    const std::string& dataset_yaml = "") const override;
  bool has_reward_model() const override { return false; }
  at::Tensor RewardOf(const ObservationBatch& observations) override;
  at::Tensor HeldRewards(const Dataset&, int64_t, int64_t) const override {
    return {};
  }
  std::vector<std::string> ShardNotes() const override { return shard_notes_; }

  // Data-parallel: copies rank 0's parameters and buffers of every
  // registered module into this rank's (a collective; MakeAgent calls it).
  void BroadcastInitialState();

 protected:
  // `parallel`: null or world_size 1 for a single-process agent.
  AgentBase(const AgentConfig& config, std::shared_ptr<const Dataset> dataset,
            std::shared_ptr<DataParallel> parallel);

  // State that checkpoints hold besides step and RNGs. Register after the
  // objects are built; they must outlive the agent's use of checkpoints.
  void RegisterModule(const std::string& key, torch::nn::Module* module);
  void RegisterOptimizer(const std::string& key,
                         torch::optim::Optimizer* optimizer);
  // A tensor that may still be undefined (e.g. two-phase annotations).
  void RegisterTensor(const std::string& key, at::Tensor* tensor);

  NetworkInput Prepare(const ObservationBatch& batch) const {
    return PrepareInput(batch, normalization_, device_);
  }
  // The policy's and critic's input as input_augmentation sets it (the
  // input itself when off: no random draw).
  NetworkInput AugmentInput(const NetworkInput& input) {
    return Augment(input, config_.input_augmentation, host_generator_,
                   generator_);
  }
  // auxiliary.final_state: the weighted loss of predicting, from the image
  // part of `features` (the encoder's output for batch.observation), the
  // normalised last state of each D_E transition's episode; the mean over
  // the batch's D_E transitions. Undefined when off.
  at::Tensor FinalStateLoss(const at::Tensor& features,
                            const TransitionBatch& batch);
  // auxiliary.episode_contrast: the weighted InfoNCE loss of its own
  // sample of episode pairs (config.h); undefined when off.
  at::Tensor EpisodeContrastLoss();
  // The auxiliary heads' parameters (to step with the encoder's).
  std::vector<at::Tensor> AuxiliaryParameters() const;
  // Forward + backward FLOPs of the auxiliary losses' own inputs per update.
  double AuxiliaryFlopsPerStep() const;

  // policy_average: after each update of the policy (and encoder), moves
  // the exported copies toward them; a no-op when off.
  void UpdatePolicyAverage();

  // Checks sizes of observations handed in from outside.
  void CheckObservations(const ObservationBatch& observations) const;
  // Throws std::runtime_error naming the step unless finite.
  void CheckFinite(double value, const std::string& what) const;
  // Between backward() and gradient clipping: averages the gradients of
  // `parameters` over the ranks (no-op in a single-process run).
  void SyncGradients(const std::vector<at::Tensor>& parameters);
  // The hook for parts that step their own optimiser (the reward model).
  std::function<void(const std::vector<at::Tensor>&)> GradientHook();

  AgentKind kind_;  // from the name, once
  std::string name_;
  std::shared_ptr<DataParallel> parallel_;  // null: single process
  int rank_ = 0, world_size_ = 1;
  AgentConfig config_;  // batch sizes per rank
  std::shared_ptr<const Dataset> dataset_;
  c10::Device device_;
  Normalization normalization_;  // on device_
  UnlabeledSplit split_;
  TransitionPools pools_;
  at::Generator host_generator_;  // CPU: sampling, crop offsets
  at::Generator generator_;       // device_: policy samples, noise
  int64_t step_ = 0;
  ObservationEncoder encoder_{nullptr};
  PolicyNet policy_{nullptr};
  torch::nn::Linear final_state_head_{nullptr};  // auxiliary.final_state
  torch::nn::Linear contrast_head_{nullptr};     // auxiliary.episode_contrast
  at::Tensor contrast_episodes_;  // [E, 2] int64 begin, length (>= 2 steps)

 private:
  std::string Signature() const;

  std::vector<std::pair<std::string, torch::nn::Module*>> modules_;
  std::vector<std::pair<std::string, torch::optim::Optimizer*>> optimizers_;
  std::vector<std::pair<std::string, at::Tensor*>> tensors_;
  std::vector<std::string> shard_notes_;
  // policy_average: the averaged encoder and policy that ExportPolicy
  // writes, and the updates averaged so far (int64 scalar); null when off.
  ObservationEncoder average_encoder_{nullptr};
  PolicyNet average_policy_{nullptr};
  at::Tensor average_updates_;
  // Rank 0 of a data-parallel run: every rank's host RNG state, gathered
  // at update `gathered_step_` (saved only by a checkpoint of that update).
  std::vector<at::Tensor> rank_rng_states_;
  int64_t gathered_step_ = -1;
};

// Builders of the concrete agents (crr_agent.cpp, bc_agent.cpp).
std::unique_ptr<AgentBase> MakeCrrAgent(const AgentConfig& config,
                                        std::shared_ptr<const Dataset> dataset,
                                        std::shared_ptr<DataParallel> parallel);
std::unique_ptr<AgentBase> MakeBcAgent(const AgentConfig& config,
                                       std::shared_ptr<const Dataset> dataset,
                                       std::shared_ptr<DataParallel> parallel);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_AGENTS_AGENT_BASE_H_
