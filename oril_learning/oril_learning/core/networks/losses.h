// The learner's math as free functions on tensors (oril_learning/README.md,
// "The learning core"): the categorical critic's projection, the
// Gaussian-mixture policy's density and sampling, the reward models' losses
// (classifier, positive-unlabeled, TRAIL) and CRR's advantage weights. No
// state, no modules: each function is tested against hand-computed values in
// test/losses_test.cpp.
#ifndef ORIL_LEARNING_CORE_NETWORKS_LOSSES_H_
#define ORIL_LEARNING_CORE_NETWORKS_LOSSES_H_

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include <cstdint>

namespace oril_learning {

// Atoms z_0..z_{n-1} evenly spaced over [v_min, v_max] (float, [n]).
at::Tensor CategoricalSupport(int64_t atoms, double v_min, double v_max);

// The values of an n-step TD target before projection, [B, atoms]:
// sum_{i<k} gamma^i r_i + gamma^k z_j for each atom z_j. rewards [B, n];
// valid [B, n] float, 1 for i < k (entries past k are ignored); length [B]
// int64, k in 1..n.
at::Tensor NStepTargetValues(const at::Tensor& rewards, const at::Tensor& valid,
                             const at::Tensor& length, double gamma,
                             const at::Tensor& support);

// Projects the distribution that puts probs[b, i] on value targets[b, i]
// onto `support` (C51 / D4PG): targets are clipped into [z_0, z_{n-1}] and
// each mass is split between its two neighbouring atoms in proportion to
// closeness. targets, probs: [B, N]; support: [M] evenly spaced. Returns
// [B, M], rows summing to the rows of probs.
at::Tensor ProjectCategorical(const at::Tensor& targets,
                              const at::Tensor& probs,
                              const at::Tensor& support);

// Expected value sum_j p_j z_j of categorical logits [..., M] -> [...].
at::Tensor CategoricalMean(const at::Tensor& logits, const at::Tensor& support);

// A mixture of K diagonal Gaussians over A-dimensional actions, batched
// over leading dimensions [...].
struct GaussianMixture {
  at::Tensor logits;  // [..., K] unnormalised mixture weights
  at::Tensor means;   // [..., K, A]
  at::Tensor scales;  // [..., K, A] standard deviations, > 0
};

// log pi(a) for actions [..., A] -> [...].
at::Tensor GmmLogProb(const GaussianMixture& mixture,
                      const at::Tensor& actions);

// `count` independent draws per batch entry -> [count, ..., A], using only
// `generator` (component by multinomial, then mean + scale * N(0, 1)).
at::Tensor GmmSample(const GaussianMixture& mixture, int64_t count,
                     at::Generator generator);

// The deterministic action: the mean of the most likely component [..., A].
at::Tensor GmmMode(const GaussianMixture& mixture);
// The mean of the whole mixture, sum_k w_k mu_k [..., A].
at::Tensor GmmMean(const GaussianMixture& mixture);

// beta-NLL weights of `actions` [..., A] -> [...] without gradient: the
// variance of the mixture at each sample (mean over action dimensions of
// sum_k r_k sigma_k^2, r_k = the component's posterior responsibility) to
// the power beta. Multiplying the log-likelihood by it stops the samples
// the policy is most certain of (e.g. an arm at rest) from dominating the
// gradient of the means (their gradient goes as 1 / sigma^2). All ones
// for beta = 0.
at::Tensor GmmNllWeights(const GaussianMixture& mixture,
                         const at::Tensor& actions, double beta);

// Binary classifier risk on logits l (R = sigmoid(l)):
// E_pos[-log R] + E_neg[-log(1 - R)].
at::Tensor ClassifierLoss(const at::Tensor& positive_logits,
                          const at::Tensor& negative_logits);

// ORIL_P's surrogate losses on a logit, l+ for the positive class and l- for
// the negative: the log loss for both (-log R, -log(1 - R); the paper's), the
// sigmoid loss for both (1 - R, R; Kiryo et al. 2017's), or the log loss for
// the positive class and the sigmoid loss for the negative. The sigmoid loss
// is bounded, so that rating D_E's states ever higher cannot make room in the
// negative-class risk for rating D_U high too; the log loss of the positive
// class keeps a gradient where the sigmoid's vanishes (R -> 0).
enum class PuSurrogate { kLog, kSigmoid, kBoundedNegative };

// Positive-unlabeled risk (ORIL_P) with class prior eta and a surrogate
// loss l+ for the positive class, l- for the negative:
// eta E_E[l+] + (E_U[l-] - eta E_E[l-]); with `non_negative` the bracket
// (the negative-class risk) is clamped at 0 (Kiryo et al. 2017). The risk
// is unbiased for any pair (l+, l-).
at::Tensor PuLoss(const at::Tensor& expert_logits,
                  const at::Tensor& unlabeled_logits, double eta,
                  bool non_negative, PuSurrogate surrogate = PuSurrogate::kLog);

// The TRAIL indicator as a float scalar without gradient: 1 when the model
// rates the early expert states higher on average than the early unlabeled
// states (it is then telling episodes apart by something every episode's
// start shares, not by task progress), else 0. oril_learning/README.md, "Reward
// model": the paper's equation writes the sides the other way round; its text
// is the intent.
at::Tensor TrailIndicator(const at::Tensor& early_expert_logits,
                          const at::Tensor& early_unlabeled_logits);

// ORIL_T: L_R(D_E, D_U) - indicator * L_R(D_E', D_U').
at::Tensor TrailLoss(const at::Tensor& expert_logits,
                     const at::Tensor& unlabeled_logits,
                     const at::Tensor& early_expert_logits,
                     const at::Tensor& early_unlabeled_logits);

enum class WeightMode { kBinary, kExp };

// CRR's f(A): 1[A > 0] (binary) or min(exp(A / beta), clip) (exp). No
// gradient flows through the result.
at::Tensor CrrWeights(const at::Tensor& advantages, WeightMode mode,
                      double beta, double clip);

// True when the target networks are copied after update number `step`
// (counted from 1): every `period` updates.
bool IsTargetUpdateStep(int64_t step, int64_t period);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_NETWORKS_LOSSES_H_
