// The deployable policy artifact and the class that runs it. A directory
// with policy.json (the spec below) and policy.pt (weights of the
// observation encoder and the GMM policy network). It loads only into the
// known architecture (ObservationEncoder + PolicyNet built from the spec's
// network config): weights that do not fit are an error.
#ifndef ORIL_LEARNING_CORE_AGENTS_POLICY_H_
#define ORIL_LEARNING_CORE_AGENTS_POLICY_H_

#include <ATen/core/Generator.h>
#include <c10/core/Device.h>

#include <cstdint>
#include <string>
#include <vector>

#include "oril_learning/core/data/dataset.h"
#include "oril_learning/core/networks/networks.h"

namespace oril_learning {

constexpr char kPolicySpecFile[] = "policy.json";
constexpr char kPolicyWeightsFile[] = "policy.pt";
constexpr int kPolicyFormatVersion = 1;

struct PolicySpec {
  std::string agent;  // which agent trained it, e.g. ORIL_P
  int64_t step = 0;   // updates done when exported
  ObservationSpec observation;
  std::vector<std::string> action_names;
  std::vector<float> action_low, action_high;  // limits [action units]
  std::vector<float> state_mean, state_std;    // normalisation [obs units]
  std::vector<float> action_mean, action_std;  // [action units]
  NetworkConfig network;
};

std::string PolicySpecToJson(const PolicySpec& spec);
// "proprio 18 + object_poses 7 + image 64x64": what a policy reads, for logs.
std::string Describe(const ObservationSpec& spec);
// Throws std::runtime_error naming `source` and the field on bad input.
PolicySpec PolicySpecFromJson(const std::string& text,
                              const std::string& source);

// Writes policy.pt, policy.json and (when `dataset_yaml` is not empty) the
// policy node's dataset.yaml into `dir` (created if missing), then, last,
// manifest.json with their SHA-256 (artifact_manifest.h).
void WritePolicyArtifact(const std::string& dir, const PolicySpec& spec,
                         const ObservationEncoder& encoder,
                         const PolicyNet& policy,
                         const std::string& dataset_yaml = "");

// Checks the artifact in `dir` against its manifest: every file it lists
// (policy.json, policy.pt and dataset.yaml when present) intact. Throws
// std::runtime_error naming the file. The Policy constructor calls it;
// callers that read dataset.yaml first call it before.
void VerifyPolicyArtifact(const std::string& dir);

class Policy {
 public:
  // Loads an artifact directory. Throws std::runtime_error naming the file
  // when it is missing, corrupt (VerifyPolicyArtifact), holds a non-finite
  // normalisation or limit, or does not fit the architecture.
  Policy(const std::string& dir, const std::string& device = "cpu",
         uint64_t seed = 0);

  // One action [action units] for one observation: the mean of the most
  // likely component (deterministic) or a sample, clipped to the limits.
  // Throws std::invalid_argument naming the entry on missing keys or wrong
  // sizes.
  std::vector<float> Act(const StepObservation& observation,
                         bool deterministic);
  // Actions [B, A] on the CPU [action units] for a raw batch (the dataset's
  // layout, state not normalised), as Act computes each. Throws
  // std::invalid_argument on a state or image of the wrong size, or a
  // non-finite state.
  at::Tensor ActBatch(const ObservationBatch& batch, bool deterministic);
  const PolicySpec& spec() const { return spec_; }

 private:
  PolicySpec spec_;
  c10::Device device_;
  Normalization normalization_;
  ObservationEncoder encoder_{nullptr};
  PolicyNet policy_{nullptr};
  at::Tensor low_, high_;
  at::Generator generator_;
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_AGENTS_POLICY_H_
