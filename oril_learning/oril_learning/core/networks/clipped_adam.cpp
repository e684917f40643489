#include "oril_learning/core/networks/clipped_adam.h"

#include <ATen/Parallel.h>
#include <c10/util/string_utils.h>
#include <torch/csrc/autograd/variable.h>
#include <torch/types.h>
// After torch/types.h: clip_grad.h uses torch::Tensor without including it.
#include <torch/nn/utils/clip_grad.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace oril_learning {
namespace {

// Elements per task of at::parallel_for (ATen's own grain), and per partial
// sum of the norm: fixed blocks sum in a fixed order, so the norm does not
// depend on the thread count.
constexpr int64_t kGrain = 32768;
constexpr int64_t kNormBlock = 8192;
// clip_grad_norm_'s guard against a zero norm.
constexpr double kNormEpsilon = 1e-6;

// Sum of squares of x[0, n) in double, four accumulators for throughput.
__attribute__((target_clones("avx2", "default"))) double SumOfSquares(
    const float* x, int64_t n) {
  double a = 0.0, b = 0.0, c = 0.0, d = 0.0;
  int64_t i = 0;
  for (; i + 4 <= n; i += 4) {
    a += static_cast<double>(x[i]) * x[i];
    b += static_cast<double>(x[i + 1]) * x[i + 1];
    c += static_cast<double>(x[i + 2]) * x[i + 2];
    d += static_cast<double>(x[i + 3]) * x[i + 3];
  }
  for (; i < n; ++i) a += static_cast<double>(x[i]) * x[i];
  return (a + b) + (c + d);
}

struct AdamCoefficients {
  float gradient_scale;  // the clip
  float beta1, one_minus_beta1;
  float beta2, one_minus_beta2;
  float bias_correction2_sqrt;
  float eps;
  float negative_step_size;  // -lr / bias_correction1
};

// LibTorch's Adam::step for one tensor, element by element: the same
// operations in the same order (m = b1 m + (1 - b1) g; v = b2 v + (1 - b2)
// g g; p += -step (m / (sqrt(v) / sqrt(bc2) + eps))), on g = scale * grad.
__attribute__((target_clones("avx2", "default"))) void AdamUpdate(
    float* param, float* exp_avg, float* exp_avg_sq, const float* grad,
    int64_t n, const AdamCoefficients& k) {
  for (int64_t i = 0; i < n; ++i) {
    const float g = grad[i] * k.gradient_scale;
    const float m = exp_avg[i] * k.beta1 + g * k.one_minus_beta1;
    const float v = exp_avg_sq[i] * k.beta2 + k.one_minus_beta2 * g * g;
    exp_avg[i] = m;
    exp_avg_sq[i] = v;
    param[i] += k.negative_step_size *
                (m / (std::sqrt(v) / k.bias_correction2_sqrt + k.eps));
  }
}

bool IsDenseCpuFloat(const at::Tensor& t) {
  return t.defined() && t.is_cpu() && t.scalar_type() == at::kFloat &&
         t.is_contiguous() && !t.is_sparse();
}

}  // namespace

ClippedAdam::ClippedAdam(std::vector<at::Tensor> parameters,
                         const torch::optim::AdamOptions& options,
                         double max_norm)
    : torch::optim::Adam(std::move(parameters), options), max_norm_(max_norm) {
  if (!(max_norm > 0.0)) {
    throw std::invalid_argument("gradient clip must be > 0, got " +
                                std::to_string(max_norm));
  }
}

void ClippedAdam::ClearGradients() {
  for (auto& group : param_groups()) {
    for (auto& p : group.params()) p.mutable_grad().reset();
  }
}

bool ClippedAdam::FusedPathApplies() const {
  for (const auto& group : param_groups()) {
    const auto& options =
        static_cast<const torch::optim::AdamOptions&>(group.options());
    if (options.weight_decay() != 0.0 || options.amsgrad()) return false;
    for (const auto& p : group.params()) {
      if (!p.grad().defined()) continue;
      if (!IsDenseCpuFloat(p) || !IsDenseCpuFloat(p.grad())) return false;
    }
  }
  return true;
}

double ClippedAdam::ClipAndStep() {
  if (!FusedPathApplies()) {
    std::vector<at::Tensor> all;
    for (const auto& group : param_groups()) {
      all.insert(all.end(), group.params().begin(), group.params().end());
    }
    const double norm = torch::nn::utils::clip_grad_norm_(all, max_norm_);
    step();
    return norm;
  }
  torch::NoGradGuard no_grad;
  // The norm of all gradients: per-block partial sums, added in order.
  double sum = 0.0;
  std::vector<double> partial;  // one buffer for every parameter
  for (const auto& group : param_groups()) {
    for (const auto& p : group.params()) {
      if (!p.grad().defined()) continue;
      const float* grad = p.grad().data_ptr<float>();
      const int64_t n = p.grad().numel();
      const int64_t blocks = (n + kNormBlock - 1) / kNormBlock;
      partial.assign(blocks, 0.0);
      at::parallel_for(
          0, blocks, kGrain / kNormBlock, [&](int64_t begin, int64_t end) {
            for (int64_t b = begin; b < end; ++b) {
              const int64_t first = b * kNormBlock;
              partial[b] =
                  SumOfSquares(grad + first, std::min(kNormBlock, n - first));
            }
          });
      for (double s : partial) sum += s;
    }
  }
  const double norm = std::sqrt(sum);
  const double coefficient = max_norm_ / (norm + kNormEpsilon);
  const float scale = coefficient < 1.0 ? static_cast<float>(coefficient) : 1.f;

  for (auto& group : param_groups()) {
    const auto& options =
        static_cast<const torch::optim::AdamOptions&>(group.options());
    const double beta1 = std::get<0>(options.betas());
    const double beta2 = std::get<1>(options.betas());
    for (auto& p : group.params()) {
      if (!p.grad().defined()) continue;
      const std::string key = c10::guts::to_string(p.unsafeGetTensorImpl());
      auto found = state_.find(key);
      if (found == state_.end()) {
        auto state = std::make_unique<torch::optim::AdamParamState>();
        state->step(0);
        state->exp_avg(at::zeros_like(p, at::MemoryFormat::Contiguous));
        state->exp_avg_sq(at::zeros_like(p, at::MemoryFormat::Contiguous));
        found = state_.emplace(key, std::move(state)).first;
      }
      auto& state = static_cast<torch::optim::AdamParamState&>(*found->second);
      if (!IsDenseCpuFloat(state.exp_avg()) ||
          !IsDenseCpuFloat(state.exp_avg_sq())) {
        // A loaded checkpoint's state in another layout.
        state.exp_avg(state.exp_avg().contiguous());
        state.exp_avg_sq(state.exp_avg_sq().contiguous());
      }
      state.step(state.step() + 1);
      const double bias_correction1 = 1.0 - std::pow(beta1, state.step());
      const double bias_correction2 = 1.0 - std::pow(beta2, state.step());
      AdamCoefficients k;
      k.gradient_scale = scale;
      k.beta1 = static_cast<float>(beta1);
      k.one_minus_beta1 = static_cast<float>(1.0 - beta1);
      k.beta2 = static_cast<float>(beta2);
      k.one_minus_beta2 = static_cast<float>(1.0 - beta2);
      k.bias_correction2_sqrt = static_cast<float>(std::sqrt(bias_correction2));
      k.eps = static_cast<float>(options.eps());
      k.negative_step_size =
          static_cast<float>(-options.lr() / bias_correction1);
      float* param = p.data_ptr<float>();
      float* exp_avg = state.exp_avg().data_ptr<float>();
      float* exp_avg_sq = state.exp_avg_sq().data_ptr<float>();
      const float* grad = p.grad().data_ptr<float>();
      at::parallel_for(0, p.numel(), kGrain, [&](int64_t begin, int64_t end) {
        AdamUpdate(param + begin, exp_avg + begin, exp_avg_sq + begin,
                   grad + begin, end - begin, k);
      });
      // As an in-place ATen op would: a graph that saved p sees the change.
      torch::autograd::impl::bump_version(p);
    }
  }
  return norm;
}

}  // namespace oril_learning
