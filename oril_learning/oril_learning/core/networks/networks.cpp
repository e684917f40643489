#include "oril_learning/core/networks/networks.h"

#include <ATen/Context.h>
#include <c10/core/GradMode.h>
#include <torch/nn/functional/activation.h>
#include <torch/nn/functional/padding.h>
#include <torch/nn/functional/pooling.h>

#include <algorithm>
#include <stdexcept>

namespace oril_learning {
namespace {

namespace F = torch::nn::functional;

constexpr int64_t kImageChannels = 3;
constexpr int64_t kKernel = 3;
constexpr int64_t kResidualConvsPerStage = 4;  // two blocks of two convs
constexpr double kFlopsPerMultiplyAdd = 2.0;

double LinearFlops(int64_t in, int64_t out) {
  return kFlopsPerMultiplyAdd * static_cast<double>(in) * out;
}

constexpr int64_t kPadding = 1;  // 3x3 convolutions keep the size

torch::nn::Conv2d Conv3x3(int64_t in, int64_t out) {
  return torch::nn::Conv2d(
      torch::nn::Conv2dOptions(in, out, kKernel).padding(kPadding));
}

// ATen sends a CPU float convolution to oneDNN only when it deems the input
// large (batch > 1 or C*H*W > 20480, its ConvParams::use_mkldnn), so the
// batch-1 inference of the policy took the im2col + sgemm path: 1.45x the
// time of oneDNN for this CNN on our 2-core machine (README "Benchmark").
// Training batches get oneDNN either way; inference (no autograd) now runs
// the same kernels.
torch::Tensor Convolve(torch::nn::Conv2d& conv, const torch::Tensor& x) {
  if (!c10::GradMode::is_enabled() && x.is_cpu() &&
      x.scalar_type() == at::kFloat && at::hasMKLDNN()) {
    return at::mkldnn_convolution(x, conv->weight, conv->bias,
                                  {kPadding, kPadding}, /*stride=*/{1, 1},
                                  /*dilation=*/{1, 1}, /*groups=*/1);
  }
  return conv->forward(x);
}

}  // namespace

bool NetworkConfig::operator==(const NetworkConfig& other) const {
  bool equal = true;
  ForEachNetworkField([&](const auto& field) {
    equal = equal && this->*field.member == other.*field.member;
  });
  return equal;
}

NetworkConfig NetworkPreset(const std::string& name,
                            const std::string& parameter) {
  NetworkConfig config;
  if (name == "cpu") return config;
  if (name == "paper") {
    config.state_embedding = 256;
    config.image_embedding = 256;
    config.torso_width = 1024;
    config.torso_blocks = 4;
    return config;
  }
  throw std::invalid_argument("parameter '" + parameter +
                              "': unknown network preset '" + name +
                              "' (expected cpu or paper)");
}

torch::Tensor ImageToFloat(const torch::Tensor& image) {
  constexpr double kByteScale = 1.0 / 255.0;
  return image.permute({0, 3, 1, 2}).to(torch::kFloat).mul_(kByteScale);
}

ImpalaCnnImpl::ImpalaCnnImpl(const std::vector<int64_t>& channels,
                             int64_t height, int64_t width, int64_t embedding,
                             ImageHead head)
    : head_(head) {
  int64_t in = kImageChannels;
  for (size_t s = 0; s < channels.size(); ++s) {
    const int64_t out = channels[s];
    Stage stage;
    stage.conv = register_module("conv" + std::to_string(s), Conv3x3(in, out));
    flops_ +=
        kFlopsPerMultiplyAdd * in * out * kKernel * kKernel * height * width;
    // maxpool 3, stride 2, padding 1: ceil(n / 2).
    height = (height + 1) / 2;
    width = (width + 1) / 2;
    for (int64_t r = 0; r < kResidualConvsPerStage; ++r) {
      stage.residual[r] =
          register_module("res" + std::to_string(s) + "_" + std::to_string(r),
                          Conv3x3(out, out));
      flops_ +=
          kFlopsPerMultiplyAdd * out * out * kKernel * kKernel * height * width;
    }
    stages_.push_back(stage);
    in = out;
  }
  if (head_ == ImageHead::kSpatialSoftmax) {
    // Pixel centres of the last map in [-1, 1], x along the width.
    keypoint_x_ = register_buffer(
        "keypoint_x",
        torch::linspace(-1.0, 1.0, width).repeat({height}).unsqueeze(1));
    keypoint_y_ =
        register_buffer("keypoint_y", torch::linspace(-1.0, 1.0, height)
                                          .repeat_interleave(width)
                                          .unsqueeze(1));
  }
  const int64_t flat =
      head_ == ImageHead::kSpatialSoftmax ? 2 * in : in * height * width;
  output_ = register_module("output", torch::nn::Linear(flat, embedding));
  flops_ += LinearFlops(flat, embedding);
}

torch::Tensor ImpalaCnnImpl::forward(const torch::Tensor& image) {
  torch::Tensor x = image;
  for (Stage& stage : stages_) {
    x = Convolve(stage.conv, x);
    x = F::max_pool2d(x, F::MaxPool2dFuncOptions(kKernel).stride(2).padding(1));
    for (int64_t r = 0; r < kResidualConvsPerStage; r += 2) {
      torch::Tensor y = Convolve(stage.residual[r], torch::relu(x));
      y = Convolve(stage.residual[r + 1], torch::relu(y));
      x = x + y;
    }
  }
  x = torch::relu(x);
  if (head_ == ImageHead::kSpatialSoftmax) {
    // [B, C, h * w] -> per channel a distribution over the map -> its
    // expected (x, y): [B, 2C].
    const torch::Tensor attention = torch::softmax(x.flatten(2), 2);
    x = torch::cat({torch::matmul(attention, keypoint_x_).squeeze(2),
                    torch::matmul(attention, keypoint_y_).squeeze(2)},
                   1);
  } else {
    x = x.flatten(1);
  }
  return torch::relu(output_->forward(x));
}

ObservationEncoderImpl::ObservationEncoderImpl(const ObservationSpec& spec,
                                               const NetworkConfig& config) {
  const int64_t state_size = spec.state_size();
  if (state_size > 0) {
    state_linear_ = register_module(
        "state_linear", torch::nn::Linear(state_size, config.state_embedding));
    state_norm_ = register_module(
        "state_norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions(
                          {config.state_embedding})));
    output_size_ += config.state_embedding;
  }
  if (spec.has_image()) {
    cnn_ = register_module(
        "cnn",
        ImpalaCnn(config.cnn_channels, spec.image_height, spec.image_width,
                  config.image_embedding, config.image_head));
    output_size_ += config.image_embedding;
  }
}

torch::Tensor ObservationEncoderImpl::forward(const torch::Tensor& state,
                                              const torch::Tensor& image) {
  std::vector<torch::Tensor> parts;
  if (state_linear_) {
    parts.push_back(
        torch::tanh(state_norm_->forward(state_linear_->forward(state))));
  }
  if (cnn_) parts.push_back(cnn_->forward(image));
  return parts.size() == 1 ? parts[0] : torch::cat(parts, 1);
}

torch::Tensor ObservationEncoderImpl::ImageFeatures(
    const torch::Tensor& image) {
  if (!cnn_) {
    throw std::logic_error("ObservationEncoder::ImageFeatures: no image");
  }
  return cnn_->forward(image);
}

double ObservationEncoderImpl::ForwardFlops() const {
  double flops = 0.0;
  if (state_linear_) {
    flops += LinearFlops(state_linear_->options.in_features(),
                         state_linear_->options.out_features());
  }
  if (cnn_) flops += cnn_->ForwardFlops();
  return flops;
}

ResidualTorsoImpl::ResidualTorsoImpl(int64_t input_size, int64_t width,
                                     int64_t blocks)
    : input_size_(input_size), width_(width), num_blocks_(blocks) {
  input_ = register_module("input", torch::nn::Linear(input_size, width));
  blocks_ = register_module("blocks", torch::nn::ModuleList());
  for (int64_t b = 0; b < blocks; ++b) {
    blocks_->push_back(torch::nn::Linear(width, width));
    blocks_->push_back(torch::nn::Linear(width, width));
    blocks_->push_back(
        torch::nn::LayerNorm(torch::nn::LayerNormOptions({width})));
  }
}

torch::Tensor ResidualTorsoImpl::forward(const torch::Tensor& input) {
  torch::Tensor h = input_->forward(input);
  for (int64_t b = 0; b < num_blocks_; ++b) {
    auto first = blocks_[3 * b]->as<torch::nn::Linear>();
    auto second = blocks_[3 * b + 1]->as<torch::nn::Linear>();
    auto norm = blocks_[3 * b + 2]->as<torch::nn::LayerNorm>();
    h = norm->forward(h + second->forward(torch::relu(first->forward(h))));
  }
  return h;
}

double ResidualTorsoImpl::ForwardFlops() const {
  return LinearFlops(input_size_, width_) +
         num_blocks_ * 2.0 * LinearFlops(width_, width_);
}

PolicyNetImpl::PolicyNetImpl(int64_t feature_size, int64_t action_size,
                             const NetworkConfig& config)
    : action_size_(action_size),
      components_(config.mixture_components),
      min_scale_(config.min_scale) {
  torso_ = register_module(
      "torso",
      ResidualTorso(feature_size, config.torso_width, config.torso_blocks));
  head_ = register_module(
      "head", torch::nn::Linear(config.torso_width,
                                components_ * (1 + 2 * action_size_)));
}

GaussianMixture PolicyNetImpl::forward(const torch::Tensor& features) {
  const torch::Tensor out =
      head_->forward(torch::relu(torso_->forward(features)));
  const int64_t batch = out.size(0);
  const int64_t k = components_;
  const int64_t a = action_size_;
  GaussianMixture mixture;
  mixture.logits = out.narrow(1, 0, k);
  mixture.means = out.narrow(1, k, k * a).reshape({batch, k, a});
  mixture.scales =
      F::softplus(out.narrow(1, k + k * a, k * a).reshape({batch, k, a})) +
      min_scale_;
  return mixture;
}

double PolicyNetImpl::ForwardFlops() const {
  return torso_->ForwardFlops() + LinearFlops(head_->options.in_features(),
                                              head_->options.out_features());
}

CriticNetImpl::CriticNetImpl(int64_t feature_size, int64_t action_size,
                             const NetworkConfig& config) {
  torso_ = register_module(
      "torso", ResidualTorso(feature_size + action_size, config.torso_width,
                             config.torso_blocks));
  head_ = register_module("head",
                          torch::nn::Linear(config.torso_width, config.atoms));
}

torch::Tensor CriticNetImpl::forward(const torch::Tensor& features,
                                     const torch::Tensor& action) {
  return head_->forward(
      torch::relu(torso_->forward(torch::cat({features, action}, 1))));
}

double CriticNetImpl::ForwardFlops() const {
  return torso_->ForwardFlops() + LinearFlops(head_->options.in_features(),
                                              head_->options.out_features());
}

RewardNetImpl::RewardNetImpl(const ObservationSpec& spec,
                             const NetworkConfig& config) {
  encoder_ = register_module("encoder", ObservationEncoder(spec, config));
  torso_ = register_module(
      "torso", ResidualTorso(encoder_->output_size(), config.torso_width,
                             config.torso_blocks));
  head_ = register_module("head", torch::nn::Linear(config.torso_width, 1));
}

torch::Tensor RewardNetImpl::forward(const torch::Tensor& state,
                                     const torch::Tensor& image) {
  return head_
      ->forward(torch::relu(torso_->forward(encoder_->forward(state, image))))
      .squeeze(1);
}

double RewardNetImpl::ForwardFlops() const {
  return encoder_->ForwardFlops() + torso_->ForwardFlops() +
         LinearFlops(head_->options.in_features(), 1);
}

void CopyParameters(const torch::nn::Module& source,
                    torch::nn::Module& target) {
  torch::NoGradGuard no_grad;
  const auto from = source.named_parameters(/*recurse=*/true);
  auto to = target.named_parameters(/*recurse=*/true);
  for (const auto& item : from) to[item.key()].copy_(item.value());
  const auto from_buffers = source.named_buffers(/*recurse=*/true);
  auto to_buffers = target.named_buffers(/*recurse=*/true);
  for (const auto& item : from_buffers)
    to_buffers[item.key()].copy_(item.value());
}

void MoveAverage(const torch::nn::Module& live, torch::nn::Module& average,
                 double decay) {
  torch::NoGradGuard no_grad;
  auto averaged = average.named_parameters(/*recurse=*/true);
  for (const auto& item : live.named_parameters(/*recurse=*/true)) {
    averaged[item.key()].lerp_(item.value(), 1.0 - decay);
  }
  auto buffers = average.named_buffers(/*recurse=*/true);
  for (const auto& item : live.named_buffers(/*recurse=*/true)) {
    buffers[item.key()].copy_(item.value());
  }
}

double AverageDecay(double cap, int64_t updates) {
  const double n = static_cast<double>(updates);
  return std::min(cap, (1.0 + n) / (10.0 + n));
}

void LoadModuleChecked(torch::nn::Module& module,
                       torch::serialize::InputArchive& archive,
                       const std::string& what) {
  std::vector<std::pair<std::string, std::vector<int64_t>>> shapes;
  for (const auto& item : module.named_parameters(/*recurse=*/true)) {
    shapes.emplace_back(item.key(), item.value().sizes().vec());
  }
  for (const auto& item : module.named_buffers(/*recurse=*/true)) {
    shapes.emplace_back(item.key(), item.value().sizes().vec());
  }
  module.load(archive);
  auto parameters = module.named_parameters(/*recurse=*/true);
  auto buffers = module.named_buffers(/*recurse=*/true);
  for (const auto& [key, shape] : shapes) {
    const torch::Tensor* tensor = parameters.find(key);
    if (tensor == nullptr) tensor = buffers.find(key);
    if (tensor == nullptr || tensor->sizes().vec() != shape) {
      throw std::runtime_error(what + ": tensor '" + key +
                               "' does not fit the network (size differs)");
    }
  }
}

}  // namespace oril_learning
