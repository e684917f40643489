// Network blocks of the learner (oril_learning/README.md, "The learning core").
// Each block: a constructor from sizes, `forward`, and ForwardFlops() =
// floating-point operations of one forward pass per sample (2 per multiply-add
// of Linear and Conv layers; used by the benchmark to report achieved GFLOP/s).
//
//   state [B, D] --Linear-LN-tanh------------------------.
//                                                         concat -> features
//   image [B,3,H,W] --ImpalaCnn--flatten--Linear--relu---'
//                      (or spatial softmax: 2 x channels keypoints)
//
//   torso: x --Linear--> h;  h = LN(h + Linear(relu(Linear(h))))  x blocks
//
//   policy: features -> torso -> GMM head (K logits, K x A means,
//                                          K x A softplus scales + floor)
//   critic: [features, action] -> torso -> Linear -> atom logits
//   reward: its own encoder -> torso -> Linear -> 1 logit (sigmoid = R)
#ifndef ORIL_LEARNING_CORE_NETWORKS_NETWORKS_H_
#define ORIL_LEARNING_CORE_NETWORKS_NETWORKS_H_

#include <torch/nn/module.h>
#include <torch/nn/modules/container/modulelist.h>
#include <torch/nn/modules/conv.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/normalization.h>
#include <torch/nn/pimpl.h>
#include <torch/serialize/input-archive.h>

#include <cstdint>
#include <string>
#include <vector>

#include "oril_learning/core/data/dataset.h"
#include "oril_learning/core/networks/losses.h"
#include "oril_learning/core/networks/network_config.h"

namespace oril_learning {

// uint8 [B, H, W, 3] -> float [B, 3, H, W] in [0, 1].
torch::Tensor ImageToFloat(const torch::Tensor& image);

// IMPALA residual CNN: per stage conv3x3 -> maxpool 3/2 -> 2 residual
// blocks [relu, conv3x3, relu, conv3x3] + skip; then relu, the head
// (flatten, or spatial softmax: each channel's expected position), Linear,
// relu.
class ImpalaCnnImpl : public torch::nn::Module {
 public:
  ImpalaCnnImpl(const std::vector<int64_t>& channels, int64_t height,
                int64_t width, int64_t embedding,
                ImageHead head = ImageHead::kFlatten);
  torch::Tensor forward(const torch::Tensor& image);
  double ForwardFlops() const { return flops_; }

 private:
  struct Stage {
    torch::nn::Conv2d conv{nullptr};
    torch::nn::Conv2d residual[4] = {nullptr, nullptr, nullptr, nullptr};
  };
  std::vector<Stage> stages_;
  ImageHead head_;
  // Spatial softmax: x and y of each position of the last map, [h * w, 1].
  torch::Tensor keypoint_x_, keypoint_y_;
  torch::nn::Linear output_{nullptr};
  double flops_ = 0.0;
};
TORCH_MODULE(ImpalaCnn);

// State (and optional image) -> features.
class ObservationEncoderImpl : public torch::nn::Module {
 public:
  ObservationEncoderImpl(const ObservationSpec& spec,
                         const NetworkConfig& config);
  // state: normalised [B, D]; image: float [B, 3, H, W] or undefined.
  torch::Tensor forward(const torch::Tensor& state, const torch::Tensor& image);
  // The image part of forward's output alone: [B, image_embedding]. Needs
  // an image in the spec.
  torch::Tensor ImageFeatures(const torch::Tensor& image);
  int64_t output_size() const { return output_size_; }
  double ForwardFlops() const;
  // The image part's share of ForwardFlops (0 without an image).
  double ImageFlops() const { return cnn_ ? cnn_->ForwardFlops() : 0.0; }

 private:
  torch::nn::Linear state_linear_{nullptr};
  torch::nn::LayerNorm state_norm_{nullptr};
  ImpalaCnn cnn_{nullptr};
  int64_t output_size_ = 0;
};
TORCH_MODULE(ObservationEncoder);

class ResidualTorsoImpl : public torch::nn::Module {
 public:
  ResidualTorsoImpl(int64_t input_size, int64_t width, int64_t blocks);
  torch::Tensor forward(const torch::Tensor& input);
  double ForwardFlops() const;

 private:
  torch::nn::Linear input_{nullptr};
  torch::nn::ModuleList blocks_;
  int64_t input_size_, width_, num_blocks_;
};
TORCH_MODULE(ResidualTorso);

// Features -> Gaussian mixture over normalised actions.
class PolicyNetImpl : public torch::nn::Module {
 public:
  PolicyNetImpl(int64_t feature_size, int64_t action_size,
                const NetworkConfig& config);
  GaussianMixture forward(const torch::Tensor& features);
  double ForwardFlops() const;

 private:
  ResidualTorso torso_{nullptr};
  torch::nn::Linear head_{nullptr};
  int64_t action_size_, components_;
  double min_scale_;
};
TORCH_MODULE(PolicyNet);

// (features, normalised action) -> logits over the critic's atoms.
class CriticNetImpl : public torch::nn::Module {
 public:
  CriticNetImpl(int64_t feature_size, int64_t action_size,
                const NetworkConfig& config);
  torch::Tensor forward(const torch::Tensor& features,
                        const torch::Tensor& action);
  double ForwardFlops() const;

 private:
  ResidualTorso torso_{nullptr};
  torch::nn::Linear head_{nullptr};
};
TORCH_MODULE(CriticNet);

// Its own encoder -> torso -> one logit per sample ([B]); R = sigmoid.
class RewardNetImpl : public torch::nn::Module {
 public:
  RewardNetImpl(const ObservationSpec& spec, const NetworkConfig& config);
  torch::Tensor forward(const torch::Tensor& state, const torch::Tensor& image);
  double ForwardFlops() const;

 private:
  ObservationEncoder encoder_{nullptr};
  ResidualTorso torso_{nullptr};
  torch::nn::Linear head_{nullptr};
};
TORCH_MODULE(RewardNet);

// Copies parameters and buffers of `source` into `target` (same
// architecture): the hard target-network update.
void CopyParameters(const torch::nn::Module& source, torch::nn::Module& target);

// average <- decay * average + (1 - decay) * live, parameter by parameter (by
// name); buffers are copied. Polyak averaging of weights.
void MoveAverage(const torch::nn::Module& live, torch::nn::Module& average,
                 double decay);

// The decay of a weight average's update after `updates` updates: as
// TensorFlow's ExponentialMovingAverage with num_updates, min(cap, (1 + n) /
// (10 + n)), a short memory over the first updates so that the initial
// weights fade out of it. The cap binds from n = (10 cap - 1) / (1 - cap)
// (0.999: ~9000 updates); before, the average is the warm-up's.
double AverageDecay(double cap, int64_t updates);

// module->load(archive), then checks that every parameter and buffer kept
// its shape: LibTorch's loader silently resizes to whatever the file holds.
// Throws std::runtime_error naming `what` and the first tensor that does
// not fit (missing entries throw c10::Error from the loader).
void LoadModuleChecked(torch::nn::Module& module,
                       torch::serialize::InputArchive& archive,
                       const std::string& what);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_NETWORKS_NETWORKS_H_
