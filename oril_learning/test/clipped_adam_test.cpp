#include "oril_learning/core/networks/clipped_adam.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>
#include <torch/serialize.h>
// After torch/types.h: clip_grad.h uses torch::Tensor without including it.
#include <torch/nn/utils/clip_grad.h>

#include <sstream>
#include <vector>

namespace oril_learning {
namespace {

// Parameters of a few shapes (a weight, a bias, a tensor smaller than a
// vector register, one larger than a parallel_for grain).
std::vector<at::Tensor> MakeParameters(int64_t seed) {
  at::manual_seed(seed);
  std::vector<at::Tensor> parameters;
  for (const auto& shape :
       std::vector<std::vector<int64_t>>{{64, 40}, {64}, {3}, {300, 257}}) {
    parameters.push_back(at::randn(shape).set_requires_grad(true));
  }
  return parameters;
}

std::vector<at::Tensor> Clone(const std::vector<at::Tensor>& parameters) {
  std::vector<at::Tensor> out;
  for (const auto& p : parameters) {
    out.push_back(p.detach().clone().set_requires_grad(true));
  }
  return out;
}

void SetGradients(std::vector<at::Tensor>& parameters, int64_t seed,
                  double scale) {
  at::manual_seed(seed);
  for (auto& p : parameters) p.mutable_grad() = at::randn(p.sizes()) * scale;
}

double MaxRelativeDifference(const std::vector<at::Tensor>& a,
                             const std::vector<at::Tensor>& b) {
  double worst = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const at::Tensor difference = (a[i] - b[i]).abs();
    const at::Tensor size = a[i].abs().clamp_min(1e-3);
    worst = std::max(worst, (difference / size).max().item<double>());
  }
  return worst;
}

// The reference: LibTorch's clip_grad_norm_ then Adam::step().
class ClippedAdamTest : public ::testing::TestWithParam<double> {};

TEST_P(ClippedAdamTest, TakesLibTorchsClipAndAdamStepsUpToRounding) {
  const double gradient_scale = GetParam();  // 0.01: no clip; 100: clipped
  const double max_norm = 40.0;
  std::vector<at::Tensor> ours = MakeParameters(1);
  std::vector<at::Tensor> reference = Clone(ours);
  const auto options = torch::optim::AdamOptions(3e-4);
  ClippedAdam fused(ours, options, max_norm);
  torch::optim::Adam plain(reference, options);
  for (int step = 0; step < 20; ++step) {
    SetGradients(ours, 100 + step, gradient_scale);
    SetGradients(reference, 100 + step, gradient_scale);
    const double norm = fused.ClipAndStep();
    const double reference_norm =
        torch::nn::utils::clip_grad_norm_(reference, max_norm);
    plain.step();
    EXPECT_NEAR(norm, reference_norm, 1e-4 * reference_norm) << step;
  }
  // Float rounding only: the reference itself differs this much from a
  // double-precision Adam.
  EXPECT_LT(MaxRelativeDifference(ours, reference), 1e-4);
}

INSTANTIATE_TEST_SUITE_P(GradientSizes, ClippedAdamTest,
                         ::testing::Values(0.01, 100.0));

TEST(ClippedAdam, ClearedGradientsAreUndefinedAndSkipped) {
  std::vector<at::Tensor> parameters = MakeParameters(2);
  const at::Tensor before = parameters[1].detach().clone();
  ClippedAdam optimizer(parameters, torch::optim::AdamOptions(1e-2), 1.0);
  SetGradients(parameters, 3, 1.0);
  optimizer.ClearGradients();
  for (const auto& p : parameters) EXPECT_FALSE(p.grad().defined());
  // Only the first parameter gets a gradient: the others stay as they are.
  parameters[0].mutable_grad() = at::ones_like(parameters[0]);
  optimizer.ClipAndStep();
  EXPECT_TRUE(at::equal(parameters[1], before));
  EXPECT_FALSE(at::equal(parameters[0], MakeParameters(2)[0]));
}

TEST(ClippedAdam, CheckpointsAreLibTorchAdamCheckpoints) {
  std::vector<at::Tensor> ours = MakeParameters(4);
  std::vector<at::Tensor> reference = Clone(ours);
  const auto options = torch::optim::AdamOptions(1e-3);
  ClippedAdam fused(ours, options, 40.0);
  for (int step = 0; step < 3; ++step) {
    SetGradients(ours, step, 0.1);
    fused.ClipAndStep();
  }
  std::stringstream buffer;
  {
    torch::serialize::OutputArchive archive;
    fused.save(archive);
    archive.save_to(buffer);
  }
  // A LibTorch Adam resumes from it, and steps as the fused one does.
  torch::optim::Adam plain(reference, options);
  torch::serialize::InputArchive archive;
  archive.load_from(buffer);
  plain.load(archive);
  for (size_t i = 0; i < ours.size(); ++i) {
    torch::NoGradGuard no_grad;
    reference[i].copy_(ours[i]);
  }
  SetGradients(ours, 9, 0.1);
  SetGradients(reference, 9, 0.1);
  fused.ClipAndStep();
  plain.step();
  EXPECT_LT(MaxRelativeDifference(ours, reference), 1e-5);
}

TEST(ClippedAdam, RejectsANonPositiveClip) {
  EXPECT_THROW(ClippedAdam(MakeParameters(5), torch::optim::AdamOptions(), 0.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace oril_learning
