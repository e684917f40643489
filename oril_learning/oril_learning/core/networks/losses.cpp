#include "oril_learning/core/networks/losses.h"

#include <ATen/ATen.h>

#include <stdexcept>
#include <string>

namespace oril_learning {

at::Tensor CategoricalSupport(int64_t atoms, double v_min, double v_max) {
  if (atoms < 2 || !(v_max > v_min)) {
    throw std::invalid_argument(
        "categorical support needs atoms >= 2 and v_max > v_min, got atoms=" +
        std::to_string(atoms) + " v_min=" + std::to_string(v_min) +
        " v_max=" + std::to_string(v_max));
  }
  return at::linspace(v_min, v_max, atoms, at::kFloat);
}

at::Tensor NStepTargetValues(const at::Tensor& rewards, const at::Tensor& valid,
                             const at::Tensor& length, double gamma,
                             const at::Tensor& support) {
  const at::Tensor powers = at::arange(rewards.size(1), rewards.options());
  const at::Tensor returns = (rewards * valid * at::pow(gamma, powers)).sum(1);
  const at::Tensor bootstrap = at::pow(gamma, length.to(rewards.scalar_type()));
  return returns.unsqueeze(1) + bootstrap.unsqueeze(1) * support.unsqueeze(0);
}

at::Tensor ProjectCategorical(const at::Tensor& targets,
                              const at::Tensor& probs,
                              const at::Tensor& support) {
  const int64_t atoms = support.size(0);
  // Bounds and spacing stay tensors: no host sync per update on a GPU.
  const at::Tensor v_min = support[0];
  const at::Tensor v_max = support[atoms - 1];
  const at::Tensor spacing = (v_max - v_min) / static_cast<double>(atoms - 1);
  // Each mass at t lands on its lower neighbour l = floor(b), b = (t -
  // v_min) / dz its position in atoms, with weight 1 - (b - l), and on l + 1
  // with weight b - l (the hat function max(0, 1 - |t - z_j| / dz) written
  // for the two atoms it is not zero on: O(B N), not O(B N M)). A t on an
  // atom, the bounds included, gives that atom all of it.
  const at::Tensor position =
      (at::clamp(targets, v_min, v_max) - v_min) / spacing;  // [B, N]
  const at::Tensor lower = position.floor().clamp(0, atoms - 1);
  const at::Tensor upper_weight = position - lower;
  // A NaN target (a diverged reward) indexes atom 0 with NaN weights: the
  // loss turns NaN and the agent's finiteness check names it.
  const at::Tensor lower_index = at::nan_to_num(lower, 0.0).to(at::kLong);
  const at::Tensor upper_index = (lower_index + 1).clamp_max(atoms - 1);
  at::Tensor projected = at::zeros({probs.size(0), atoms}, probs.options());
  projected.scatter_add_(1, lower_index, probs * (1.0 - upper_weight));
  projected.scatter_add_(1, upper_index, probs * upper_weight);
  return projected;
}

at::Tensor CategoricalMean(const at::Tensor& logits,
                           const at::Tensor& support) {
  return (at::softmax(logits, -1) * support).sum(-1);
}

namespace {

// log w_k + log N(a; mu_k, sigma_k) per component: [..., A] -> [..., K].
at::Tensor WeightedComponentLogProbs(const GaussianMixture& mixture,
                                     const at::Tensor& actions) {
  constexpr double kHalfLogTwoPi = 0.91893853320467274178;
  const at::Tensor x = actions.unsqueeze(-2);  // [..., 1, A]
  const at::Tensor z = (x - mixture.means) / mixture.scales;
  return at::log_softmax(mixture.logits, -1) +
         (-0.5 * z * z - mixture.scales.log() - kHalfLogTwoPi).sum(-1);
}

}  // namespace

at::Tensor GmmLogProb(const GaussianMixture& mixture,
                      const at::Tensor& actions) {
  return at::logsumexp(WeightedComponentLogProbs(mixture, actions), -1);
}

at::Tensor GmmSample(const GaussianMixture& mixture, int64_t count,
                     at::Generator generator) {
  const int64_t components = mixture.logits.size(-1);
  const int64_t action_size = mixture.means.size(-1);
  const auto batch_shape =
      mixture.logits.sizes().slice(0, mixture.logits.dim() - 1);  // [...]
  // Flatten the batch so multinomial sees a matrix.
  const at::Tensor probs =
      at::softmax(mixture.logits.detach(), -1).reshape({-1, components});
  const int64_t batch = probs.size(0);
  const at::Tensor chosen =
      at::multinomial(probs, count, /*replacement=*/true, generator)
          .t()
          .contiguous();  // [count, batch]
  const at::Tensor index =
      chosen.view({count, batch, 1, 1}).expand({count, batch, 1, action_size});
  const at::Tensor means =
      mixture.means.reshape({1, batch, components, action_size})
          .expand({count, batch, components, action_size});
  const at::Tensor scales =
      mixture.scales.reshape({1, batch, components, action_size})
          .expand({count, batch, components, action_size});
  const at::Tensor mean = means.gather(2, index).squeeze(2);
  const at::Tensor scale = scales.gather(2, index).squeeze(2);
  const at::Tensor noise =
      at::randn({count, batch, action_size}, generator, mean.options());
  std::vector<int64_t> shape{count};
  shape.insert(shape.end(), batch_shape.begin(), batch_shape.end());
  shape.push_back(action_size);
  return (mean + scale * noise).view(shape);
}

at::Tensor GmmMode(const GaussianMixture& mixture) {
  const int64_t action_size = mixture.means.size(-1);
  at::Tensor index = mixture.logits.argmax(-1, /*keepdim=*/true);  // [..., 1]
  index = index.unsqueeze(-1);
  std::vector<int64_t> shape(index.sizes().begin(), index.sizes().end());
  shape.back() = action_size;
  return mixture.means.gather(-2, index.expand(shape)).squeeze(-2);
}

at::Tensor GmmMean(const GaussianMixture& mixture) {
  return (at::softmax(mixture.logits, -1).unsqueeze(-1) * mixture.means)
      .sum(-2);
}

at::Tensor GmmNllWeights(const GaussianMixture& mixture,
                         const at::Tensor& actions, double beta) {
  c10::NoGradGuard no_grad;
  if (beta == 0.0) return at::ones_like(mixture.logits.select(-1, 0));
  const at::Tensor responsibility =
      at::softmax(WeightedComponentLogProbs(mixture, actions), -1);  // [..., K]
  const at::Tensor variance =
      (responsibility * (mixture.scales * mixture.scales).mean(-1)).sum(-1);
  return variance.pow(beta);
}

at::Tensor ClassifierLoss(const at::Tensor& positive_logits,
                          const at::Tensor& negative_logits) {
  // -log sigmoid(l) = softplus(-l); -log(1 - sigmoid(l)) = softplus(l).
  return at::softplus(-positive_logits).mean() +
         at::softplus(negative_logits).mean();
}

at::Tensor PuLoss(const at::Tensor& expert_logits,
                  const at::Tensor& unlabeled_logits, double eta,
                  bool non_negative, PuSurrogate surrogate) {
  if (!(eta > 0.0 && eta < 1.0)) {
    throw std::invalid_argument("reward.eta must lie in (0, 1), got " +
                                std::to_string(eta));
  }
  // -log R = softplus(-z), -log(1 - R) = softplus(z); 1 - R = sigmoid(-z).
  const auto positive_loss = [surrogate](const at::Tensor& logits) {
    return surrogate == PuSurrogate::kSigmoid ? at::sigmoid(-logits)
                                              : at::softplus(-logits);
  };
  const auto negative_loss = [surrogate](const at::Tensor& logits) {
    return surrogate == PuSurrogate::kLog ? at::softplus(logits)
                                          : at::sigmoid(logits);
  };
  const at::Tensor positive_risk = eta * positive_loss(expert_logits).mean();
  at::Tensor negative_risk = negative_loss(unlabeled_logits).mean() -
                             eta * negative_loss(expert_logits).mean();
  if (non_negative) negative_risk = negative_risk.clamp_min(0.0);
  return positive_risk + negative_risk;
}

at::Tensor TrailIndicator(const at::Tensor& early_expert_logits,
                          const at::Tensor& early_unlabeled_logits) {
  const at::Tensor expert = at::sigmoid(early_expert_logits.detach()).mean();
  const at::Tensor unlabeled =
      at::sigmoid(early_unlabeled_logits.detach()).mean();
  return (expert > unlabeled).to(at::kFloat);
}

at::Tensor TrailLoss(const at::Tensor& expert_logits,
                     const at::Tensor& unlabeled_logits,
                     const at::Tensor& early_expert_logits,
                     const at::Tensor& early_unlabeled_logits) {
  return ClassifierLoss(expert_logits, unlabeled_logits) -
         TrailIndicator(early_expert_logits, early_unlabeled_logits) *
             ClassifierLoss(early_expert_logits, early_unlabeled_logits);
}

at::Tensor CrrWeights(const at::Tensor& advantages, WeightMode mode,
                      double beta, double clip) {
  const at::Tensor a = advantages.detach();
  if (mode == WeightMode::kBinary) return (a > 0).to(a.scalar_type());
  if (!(beta > 0.0)) {
    throw std::invalid_argument("crr.beta must be > 0, got " +
                                std::to_string(beta));
  }
  return at::exp(a / beta).clamp_max(clip);
}

bool IsTargetUpdateStep(int64_t step, int64_t period) {
  if (period < 1) {
    throw std::invalid_argument("target_update_period must be >= 1, got " +
                                std::to_string(period));
  }
  return step > 0 && step % period == 0;
}

}  // namespace oril_learning
