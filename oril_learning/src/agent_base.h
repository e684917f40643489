// What every agent shares (private to the package): data pools and
// samplers, normalisation, RNGs, the step counter, the observation encoder
// and GMM policy that the artifact holds, and checkpointing of whatever
// modules, optimisers and tensors the agent registers.
#ifndef ORIL_LEARNING_SRC_AGENT_BASE_H_
#define ORIL_LEARNING_SRC_AGENT_BASE_H_

#include <ATen/core/Generator.h>
#include <c10/core/Device.h>
#include <torch/optim/optimizer.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "oril_learning/agent.h"
#include "oril_learning/augmentation.h"
#include "oril_learning/networks.h"

namespace oril_learning {

class AgentBase : public Agent {
 public:
  int64_t step() const override { return step_; }
  const std::string& name() const override { return name_; }
  void SaveCheckpoint(const std::string& dir) const override;
  void LoadCheckpoint(const std::string& dir) override;
  void ExportPolicy(const std::string& dir) const override;
  bool has_reward_model() const override { return false; }
  at::Tensor RewardOf(const ObservationBatch& observations) override;

 protected:
  AgentBase(const AgentConfig& config, std::shared_ptr<const Dataset> dataset);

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
  // Checks sizes of observations handed in from outside.
  void CheckObservations(const ObservationBatch& observations) const;
  // Throws std::runtime_error naming the step unless finite.
  void CheckFinite(double value, const std::string& what) const;

  std::string name_;
  AgentConfig config_;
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

 private:
  std::string Signature() const;

  std::vector<std::pair<std::string, torch::nn::Module*>> modules_;
  std::vector<std::pair<std::string, torch::optim::Optimizer*>> optimizers_;
  std::vector<std::pair<std::string, at::Tensor*>> tensors_;
};

// Builders of the concrete agents (crr_agent.cpp, bc_agent.cpp).
std::unique_ptr<Agent> MakeCrrAgent(const AgentConfig& config,
                                    std::shared_ptr<const Dataset> dataset);
std::unique_ptr<Agent> MakeBcAgent(const AgentConfig& config,
                                   std::shared_ptr<const Dataset> dataset);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_SRC_AGENT_BASE_H_
