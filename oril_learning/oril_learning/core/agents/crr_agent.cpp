// CRR with a categorical critic (oril_learning/README.md, "The learning core")
// and the rewards of FR, ORIL_R/P/T (learned, joint Algorithm 1 or two-phase)
// or CRR_GT.
#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <torch/types.h>

#include <optional>
#include <stdexcept>

#include "oril_learning/core/agents/agent_base.h"
#include "oril_learning/core/agents/target_reward_cache.h"
#include "oril_learning/core/networks/clipped_adam.h"
#include "oril_learning/core/networks/reward_model.h"
#include "oril_learning/core/runtime/torch_runtime.h"
#include "oril_learning/core/training/background_task.h"

namespace oril_learning {
namespace {

enum class RewardSource { kFlat, kLearned, kGroundTruth };

RewardSource SourceOf(const AgentKind& kind) {
  if (kind.reward == AgentKind::Reward::kFlat) return RewardSource::kFlat;
  if (kind.reward == AgentKind::Reward::kGroundTruth) {
    return RewardSource::kGroundTruth;
  }
  return RewardSource::kLearned;
}

// The reward model's loss of an agent that learns its reward.
RewardLoss LossOf(const AgentKind& kind) {
  switch (kind.reward) {
    case AgentKind::Reward::kClassifier:
      return RewardLoss::kClassifier;
    case AgentKind::Reward::kTrail:
      return RewardLoss::kTrail;
    default:
      return RewardLoss::kPositiveUnlabeled;
  }
}

// Transitions per annotation forward pass (two-phase schedule).
constexpr int64_t kAnnotationBatch = 256;

class CrrAgent : public AgentBase {
 public:
  CrrAgent(const AgentConfig& config, std::shared_ptr<const Dataset> dataset,
           std::shared_ptr<DataParallel> parallel)
      : AgentBase(config, std::move(dataset), std::move(parallel)) {
    const int64_t action_size = dataset_->action_size();
    const int64_t features = encoder_->output_size();
    source_ = SourceOf(kind_);
    // 0 = auto: a second thread in a single process when each of the two
    // threads has a core of its own for its intra-op threads (`train` of
    // ORIL_P 1.68x on an idle 2-core machine, no loss beside other load:
    // README, "Both cores"); one with ranks. One, too, without the block
    // cache (RuntimeOptions::block_cache) when a learned reward reads the
    // camera over an n-step window: two threads faulting in its 100+ MB
    // blocks were 0.36x one thread; with the cache they are 1.27x.
    int threads = config.update_threads;
    if (threads == 0) {
      const bool windowed_image_reward =
          source_ == RewardSource::kLearned && config.crr.n_step > 1 &&
          RewardObservationSpec(dataset_->spec(), config.reward).has_image();
      const bool blocks_kept =
          config.runtime.block_cache || !windowed_image_reward;
      threads = world_size_ == 1 && blocks_kept &&
                        2 * at::get_num_threads() <= UsableCores()
                    ? 2
                    : 1;
    }
    concurrent_ = threads == 2;
    if (concurrent_ && world_size_ > 1) {
      // Ranks already use the cores; the combination is neither measured
      // nor tested.
      throw std::invalid_argument(
          "agent " + name_ + ": update_threads 2 needs a single process (" +
          std::to_string(world_size_) + " ranks here); use 1 with ranks");
    }
    if (source_ == RewardSource::kGroundTruth && !dataset_->has_rewards()) {
      throw std::invalid_argument(
          "agent CRR_GT needs ground-truth rewards in the dataset; it has "
          "none");
    }
    if (source_ == RewardSource::kGroundTruth) {
      // The upper bound learns from all data alike.
      all_.emplace(pools_.all, "D_E + D_U");
    } else {
      if (pools_.expert.numel() == 0) {
        throw std::invalid_argument("agent " + name_ +
                                    " needs demonstrations: D_E is empty");
      }
      if (pools_.unlabeled.numel() == 0) {
        throw std::invalid_argument("agent " + name_ +
                                    " needs unlabeled data: D_U is empty");
      }
      expert_.emplace(pools_.expert, "B_E (D_E)");
      splits_unlabeled_ =
          source_ == RewardSource::kLearned && config.reward.split_unlabeled;
      if (splits_unlabeled_ && pools_.unlabeled_2.numel() == 0) {
        throw std::invalid_argument(
            "agent " + name_ +
            ": the D_U half split needs at least 2 unlabeled episodes with "
            "transitions (or set reward.split_unlabeled: false)");
      }
      unlabeled_1_.emplace(
          splits_unlabeled_ ? pools_.unlabeled_1 : pools_.unlabeled,
          "B_U^1 (D_U^1)");
      unlabeled_2_.emplace(
          splits_unlabeled_ ? pools_.unlabeled_2 : pools_.unlabeled,
          "B_U^2 (D_U^2)");
    }
    if (source_ == RewardSource::kLearned) {
      const RewardLoss loss = LossOf(kind_);
      reward_.emplace(loss, config.reward, dataset_->spec(), config.network,
                      device_, GradientHook());
      if (loss == RewardLoss::kTrail) {
        early_expert_.emplace(pools_.early_expert, "early D_E'");
        early_unlabeled_.emplace(pools_.early_unlabeled_1, "early D_U'");
      }
    }
    critic_ = CriticNet(features, action_size, config.network);
    target_encoder_ = ObservationEncoder(dataset_->spec(), config.network);
    target_policy_ = PolicyNet(features, action_size, config.network);
    target_critic_ = CriticNet(features, action_size, config.network);
    for (torch::nn::Module* m :
         {static_cast<torch::nn::Module*>(critic_.get()),
          static_cast<torch::nn::Module*>(target_encoder_.get()),
          static_cast<torch::nn::Module*>(target_policy_.get()),
          static_cast<torch::nn::Module*>(target_critic_.get())}) {
      m->to(device_);
    }
    UpdateTargets();
    support_ = CategoricalSupport(config.network.atoms, config.network.v_min,
                                  config.network.v_max)
                   .to(device_);
    // The shared encoder learns from both losses; it steps with the critic.
    std::vector<torch::Tensor> critic_parameters = critic_->parameters();
    for (const torch::Tensor& p : encoder_->parameters()) {
      critic_parameters.push_back(p);
    }
    for (const torch::Tensor& p : AuxiliaryParameters()) {
      critic_parameters.push_back(p);
    }
    critic_optimizer_ = std::make_unique<ClippedAdam>(
        critic_parameters, torch::optim::AdamOptions(config.crr.learning_rate),
        config.crr.gradient_clip);
    policy_optimizer_ = std::make_unique<ClippedAdam>(
        policy_->parameters(),
        torch::optim::AdamOptions(config.crr.learning_rate),
        config.crr.gradient_clip);
    // Critic, encoder and policy gradients: one all-reduce per update.
    synced_parameters_ = critic_parameters;
    for (const torch::Tensor& p : policy_->parameters()) {
      synced_parameters_.push_back(p);
    }

    RegisterModule("encoder", encoder_.get());
    RegisterModule("policy", policy_.get());
    RegisterModule("critic", critic_.get());
    RegisterModule("target_encoder", target_encoder_.get());
    RegisterModule("target_policy", target_policy_.get());
    RegisterModule("target_critic", target_critic_.get());
    RegisterOptimizer("critic", critic_optimizer_.get());
    RegisterOptimizer("policy", policy_optimizer_.get());
    if (reward_) {
      RegisterModule("reward", reward_->net().get());
      RegisterModule("target_reward", reward_->target().get());
      RegisterOptimizer("reward", &reward_->optimizer());
      if (reward_->average()) {
        RegisterModule("reward_average", reward_->average().get());
        RegisterTensor("reward_average_updates", &reward_->average_updates());
      }
      RegisterTensor("annotations", &annotations_);
      if (config.crr.reward_cache && config.crr.schedule == Schedule::kJoint) {
        reward_cache_.emplace(dataset_->num_steps(), device_);
        RegisterTensor("reward_cache", reward_cache_->values());
      }
    }
  }

  Metrics Step() override {
    try {
      return StepUnchecked();
    } catch (const c10::Error& error) {
      // E.g. multinomial on NaN probabilities once the networks diverged.
      throw std::runtime_error("agent " + name_ +
                               ": numerical failure (non-finite values?) at "
                               "step " +
                               std::to_string(step_) + ": " +
                               error.what_without_backtrace());
    }
  }

 private:
  Metrics StepUnchecked() {
    const CrrConfig& crr = config_.crr;
    const bool two_phase = reward_ && crr.schedule == Schedule::kTwoPhase;
    ++step_;
    Metrics metrics;
    metrics["step"] = static_cast<double>(step_);
    if (two_phase && step_ <= crr.reward_steps) {
      metrics["phase"] = 1;
      const at::Tensor expert =
          expert_->Sample(config_.batch.expert, host_generator_);
      const at::Tensor unlabeled =
          unlabeled_1_->Sample(config_.batch.unlabeled_1, host_generator_);
      Merge(metrics, UpdateReward(expert + 1, unlabeled + 1));
      const bool update = IsTargetUpdateStep(step_, crr.target_update_period);
      if (update) reward_->UpdateTarget();
      metrics["target_update"] = update ? 1.0 : 0.0;
      return metrics;
    }
    if (two_phase) {
      metrics["phase"] = 2;
      if (!annotations_.defined()) Annotate();
    }
    at::Tensor steps;
    at::Tensor expert, unlabeled;
    if (all_) {
      steps = all_->Sample(config_.batch.expert + config_.batch.unlabeled_1 +
                               config_.batch.unlabeled_2,
                           host_generator_);
    } else {
      expert = expert_->Sample(config_.batch.expert, host_generator_);
      unlabeled =
          unlabeled_1_->Sample(config_.batch.unlabeled_1, host_generator_);
      steps = at::cat(
          {expert, unlabeled,
           unlabeled_2_->Sample(config_.batch.unlabeled_2, host_generator_)});
    }
    const TransitionBatch batch = dataset_->Transitions(steps);
    const NetworkInput input = AugmentInput(Prepare(batch.observation));
    // n-step: the rewards of t .. t+k-1. `next` is the state the TD target
    // bootstraps from: s_{t+k}, or s_{t+1} when n = 1. The one-step reward
    // R(s_{t+1}) reads it unaugmented; the target critic and policy read
    // `bootstrap_input`.
    std::optional<NStepWindow> window;
    if (crr.n_step > 1) window = dataset_->NStepWindows(steps, crr.n_step);
    const NetworkInput next =
        Prepare(window ? dataset_->Observations(window->bootstrap)
                       : batch.next_observation);
    const NetworkInput bootstrap_input = AugmentInput(next);
    // The random draws keep the serial update's order whatever the threads:
    // the input augmentation and the reward model's (here), a' of the TD
    // target (the side task), then the m actions of the advantage
    // (UpdateCrr, after `drawn`).
    std::optional<RewardModel::UpdateInputs> reward_inputs;
    if (source_ == RewardSource::kLearned && !two_phase) {
      // Algorithm 1: the reward model steps on the same B_E, B_U^1.
      reward_inputs = RewardUpdateInputs(expert + 1, unlabeled + 1);
    }
    // What needs neither the online critic nor the policy: the rewards,
    // the TD target and the reward model's step. The caller waits for a'
    // (`drawn`) and for the target (`targeted`), not for the reward step,
    // which overlaps the critic and policy's backward pass and Adam.
    SideResults side;
    Signal drawn, targeted;
    BackgroundTask side_task(
        [this, &batch, &steps, &next, &bootstrap_input, &window, &reward_inputs,
         &side, &drawn, &targeted, two_phase] {
          try {
            // a' first: the caller waits for it before its own draw, and
            // the rewards (n reward passes per transition) need no draw.
            const Bootstrap bootstrap = DrawBootstrap(bootstrap_input, drawn);
            if (window) {
              const at::Tensor rewards =
                  WindowRewards(*window, batch, two_phase);
              side.rewards = rewards.select(1, 0);
              side.target = NStepTdTarget(*window, rewards, bootstrap);
            } else {
              side.rewards = Rewards(batch, steps, next, two_phase);
              side.target = TdTarget(bootstrap, side.rewards);
            }
            targeted.Set();
            if (reward_inputs) side.metrics = reward_->Step(*reward_inputs);
          } catch (...) {
            drawn.Fail(std::current_exception());
            targeted.Fail(std::current_exception());
            throw;
          }
        },
        concurrent_);
    Merge(metrics, UpdateCrr(batch, input, drawn, targeted, side));
    // A failed reward step throws here, after the critic and policy have
    // stepped (on one thread: before them). Either way the update throws
    // and training stops; no caller goes on with the agent.
    side_task.Join();
    Merge(metrics, side.metrics);
    UpdatePolicyAverage();
    const bool update = IsTargetUpdateStep(step_, crr.target_update_period);
    if (update) {
      UpdateTargets();
      if (reward_ && !two_phase) reward_->UpdateTarget();
      if (reward_cache_) reward_cache_->Clear();
    }
    metrics["target_update"] = update ? 1.0 : 0.0;
    return metrics;
  }

 public:
  bool has_reward_model() const override { return reward_.has_value(); }

  at::Tensor RewardOf(const ObservationBatch& observations) override {
    if (!reward_) return AgentBase::RewardOf(observations);
    CheckObservations(observations);
    return reward_->Reward(Prepare(observations), /*use_target=*/true);
  }

  // Annotate() copies the online reward network into the target, which
  // RewardOf reads, and phase 2 updates neither: the annotation made when
  // phase 2 began is what RewardOf gives after it.
  at::Tensor HeldRewards(const Dataset& dataset, int64_t begin,
                         int64_t end) const override {
    if (!annotations_.defined() || &dataset != dataset_.get() ||
        annotations_.size(0) != dataset_->num_steps() || begin < 0 ||
        end > annotations_.size(0) || begin > end) {
      return {};
    }
    return annotations_.slice(0, begin, end).to(at::kCPU).clone();
  }

  int update_threads() const override { return concurrent_ ? 2 : 1; }

  // TRAIL's early negatives are D_U^1's even without the halved batches.
  const UnlabeledSplit* unlabeled_split() const override {
    return splits_unlabeled_ || early_unlabeled_ ? &split_ : nullptr;
  }

  double FlopsPerStep() const override {
    const CrrConfig& crr = config_.crr;
    const double batch =
        static_cast<double>(config_.batch.expert + config_.batch.unlabeled_1 +
                            config_.batch.unlabeled_2);
    const double encoder = encoder_->ForwardFlops();
    const double policy = policy_->ForwardFlops();
    const double critic = critic_->ForwardFlops();
    // Online nets forward + backward (2x), target nets and the m sampled
    // actions forward only.
    double flops = 3.0 * batch * (encoder + policy + critic) +
                   batch * (encoder + policy + critic) +
                   crr.action_samples * batch * critic;
    if (reward_) {
      double reward_batch =
          static_cast<double>(config_.batch.expert + config_.batch.unlabeled_1);
      if (early_expert_) reward_batch += 2.0 * config_.batch.early;
      flops += 3.0 * reward_batch * reward_->ForwardFlops();
      // Joint: R(s_{t+1}) of every transition of the batch's n-step windows
      // (two-phase looks its rewards up); with the cache, the states it has
      // computed per update so far.
      if (crr.schedule == Schedule::kJoint) {
        const double per_update =
            reward_cache_ && step_ > 0
                ? static_cast<double>(reward_cache_->computed()) / step_
                : batch * crr.n_step;
        flops += per_update * reward_->ForwardFlops();
      }
    }
    return flops + AuxiliaryFlopsPerStep();
  }

 private:
  static void Merge(Metrics& into, const Metrics& from) {
    into.insert(from.begin(), from.end());
  }

  void UpdateTargets() {
    CopyParameters(*encoder_, *target_encoder_);
    CopyParameters(*policy_, *target_policy_);
    CopyParameters(*critic_, *target_critic_);
  }

  // Reward model update on the states s_{t+1} of B_E and B_U^1 (those are
  // the states whose reward CRR asks for): its inputs, augmented (the
  // update's random draws), and the step itself.
  RewardModel::UpdateInputs RewardUpdateInputs(
      const at::Tensor& expert_states, const at::Tensor& unlabeled_states) {
    const NetworkInput expert = Prepare(dataset_->Observations(expert_states));
    const NetworkInput unlabeled =
        Prepare(dataset_->Observations(unlabeled_states));
    NetworkInput early_expert, early_unlabeled;
    if (early_expert_) {
      early_expert = Prepare(dataset_->Observations(
          early_expert_->Sample(config_.batch.early, host_generator_)));
      early_unlabeled = Prepare(dataset_->Observations(
          early_unlabeled_->Sample(config_.batch.early, host_generator_)));
    }
    return reward_->Augmented(expert, unlabeled, early_expert, early_unlabeled,
                              host_generator_, generator_);
  }
  Metrics UpdateReward(const at::Tensor& expert_states,
                       const at::Tensor& unlabeled_states) {
    return reward_->Step(RewardUpdateInputs(expert_states, unlabeled_states));
  }

  // Two-phase: after the reward phase, R(s_{t+1}) of every transition.
  void Annotate() {
    reward_->UpdateTarget();
    const int64_t steps = dataset_->num_steps();
    annotations_ = at::zeros({steps}, at::TensorOptions(device_));
    for (int64_t begin = 0; begin + 1 < steps; begin += kAnnotationBatch) {
      const int64_t count = std::min(kAnnotationBatch, steps - 1 - begin);
      const at::Tensor next =
          at::arange(begin + 1, begin + 1 + count, at::kLong);
      annotations_.narrow(0, begin, count).copy_(TargetRewardsOf(next));
    }
  }

  // r of each transition: FR's label, the ground truth, the two-phase
  // annotation or R(s_{t+1}) of the target reward model.
  at::Tensor Rewards(const TransitionBatch& batch, const at::Tensor& steps,
                     const NetworkInput& next, bool two_phase) {
    switch (source_) {
      case RewardSource::kFlat:
        return batch.is_expert.to(device_);
      case RewardSource::kGroundTruth:
        return batch.reward.to(device_);
      case RewardSource::kLearned:
        if (two_phase) return annotations_.index_select(0, steps.to(device_));
        if (reward_cache_) return CachedTargetRewards(steps + 1);
        return reward_->Reward(next, /*use_target=*/true);
    }
    throw std::logic_error("unknown reward source");
  }

  // r of each transition of n-step windows, [B, n] (entries past a window's
  // end repeat its last transition; NStepTdTarget masks them out).
  at::Tensor WindowRewards(const NStepWindow& window,
                           const TransitionBatch& batch, bool two_phase) {
    const at::Tensor transitions = window.transitions.reshape({-1});
    const int64_t size = window.transitions.size(0);
    const int64_t n = window.transitions.size(1);
    switch (source_) {
      case RewardSource::kFlat:
        // A window stays inside its episode, and so inside its label.
        return batch.is_expert.to(device_).unsqueeze(1).expand({size, n});
      case RewardSource::kGroundTruth:
        return dataset_->rewards()
            .index_select(0, transitions)
            .to(device_)
            .view({size, n});
      case RewardSource::kLearned:
        if (two_phase) {
          return annotations_.index_select(0, transitions.to(device_))
              .view({size, n});
        }
        if (reward_cache_) {
          return CachedTargetRewards(transitions + 1).view({size, n});
        }
        return TargetRewardsOf(transitions + 1).view({size, n});
    }
    throw std::logic_error("unknown reward source");
  }

  // R(s) of the target reward model for dataset steps `states`.
  at::Tensor TargetRewardsOf(const at::Tensor& states) {
    return reward_->Reward(Prepare(dataset_->Observations(states)),
                           /*use_target=*/true);
  }

  // The same, each state computed once per target period.
  at::Tensor CachedTargetRewards(const at::Tensor& states) {
    return reward_cache_->Lookup(states, [this](const at::Tensor& missing) {
      return TargetRewardsOf(missing);
    });
  }

  // The state a TD target bootstraps from: the target encoder's features
  // of s' and a' ~ pi_target(s').
  struct Bootstrap {
    at::Tensor features, action;
  };

  // Draws a' (the side task's one use of generator_) and sets `drawn`.
  Bootstrap DrawBootstrap(const NetworkInput& next, Signal& drawn) {
    torch::NoGradGuard no_grad;
    Bootstrap bootstrap;
    bootstrap.features = target_encoder_->forward(next.state, next.image);
    bootstrap.action = GmmSample(target_policy_->forward(bootstrap.features), 1,
                                 generator_)[0];
    drawn.Set();
    return bootstrap;
  }

  // TD target: r + gamma z under the target critic at (s', a'), projected
  // onto the support. Episodes are time-limited: always bootstrap.
  at::Tensor TdTarget(const Bootstrap& bootstrap, const at::Tensor& rewards) {
    torch::NoGradGuard no_grad;
    const at::Tensor values =
        rewards.unsqueeze(1) + config_.crr.discount * support_.unsqueeze(0);
    return ProjectCategorical(values, BootstrapProbs(bootstrap), support_);
  }

  // The n-step TD target: sum_{i<k} gamma^i r_{t+i} + gamma^k z at
  // s_{t+k}, projected (the one-step target for k = 1).
  at::Tensor NStepTdTarget(const NStepWindow& window, const at::Tensor& rewards,
                           const Bootstrap& bootstrap) {
    torch::NoGradGuard no_grad;
    const at::Tensor values = NStepTargetValues(
        rewards, window.valid.to(device_), window.length.to(device_),
        config_.crr.discount, support_);
    return ProjectCategorical(values, BootstrapProbs(bootstrap), support_);
  }

  // The target critic's distribution at (s', a').
  at::Tensor BootstrapProbs(const Bootstrap& bootstrap) {
    return at::softmax(
        target_critic_->forward(bootstrap.features, bootstrap.action), -1);
  }

  // The rewards, the TD target and the reward model's step metrics of one
  // update, from its side task.
  struct SideResults {
    at::Tensor rewards, target;
    Metrics metrics;
  };

  // The critic and policy step. The side task fills `side`; `drawn` tells
  // that it has drawn a', `targeted` that side.rewards and side.target are
  // set.
  Metrics UpdateCrr(const TransitionBatch& batch, const NetworkInput& input,
                    Signal& drawn, Signal& targeted, const SideResults& side) {
    const CrrConfig& crr = config_.crr;
    const at::Tensor action =
        normalization_.NormalizeAction(batch.action.to(device_));
    const int64_t size = action.size(0);
    const at::Tensor features = encoder_->forward(input.state, input.image);
    const at::Tensor q_logits = critic_->forward(features, action);
    const at::Tensor log_q = at::log_softmax(q_logits, -1);

    const GaussianMixture mixture = policy_->forward(features);
    at::Tensor weights, advantages, q_values;
    {
      torch::NoGradGuard no_grad;
      q_values = CategoricalMean(q_logits.detach(), support_);
      // All m sampled actions in one critic pass: [m * B, ...].
      const int64_t m = crr.action_samples;
      const GaussianMixture detached{mixture.logits.detach(),
                                     mixture.means.detach(),
                                     mixture.scales.detach()};
      drawn.Wait();
      const at::Tensor samples = GmmSample(detached, m, generator_);
      const at::Tensor repeated =
          features.detach().unsqueeze(0).expand({m, size, features.size(1)});
      const at::Tensor sampled_q =
          CategoricalMean(critic_->forward(repeated.reshape({m * size, -1}),
                                           samples.reshape({m * size, -1})),
                          support_)
              .view({m, size});
      const at::Tensor baseline = crr.baseline == AdvantageBaseline::kMax
                                      ? std::get<0>(sampled_q.max(0))
                                      : sampled_q.mean(0);
      advantages = q_values - baseline;
      weights = CrrWeights(advantages, crr.weights, crr.beta, crr.weight_clip);
    }
    const at::Tensor policy_loss =
        -(GmmLogProb(mixture, action) * weights *
          GmmNllWeights(mixture, action, config_.network.nll_beta))
             .mean();
    targeted.Wait();
    const at::Tensor critic_loss = -(side.target * log_q).sum(-1).mean();
    const double critic_value = critic_loss.item<double>();
    const double policy_value = policy_loss.item<double>();
    CheckFinite(critic_value, "critic loss");
    CheckFinite(policy_value, "policy loss");

    at::Tensor loss = critic_loss + policy_loss;
    const at::Tensor final_state = FinalStateLoss(features, batch);
    double final_state_value = 0.0;
    if (final_state.defined()) {
      final_state_value = final_state.item<double>();
      CheckFinite(final_state_value, "final-state loss");
      loss = loss + final_state;
    }
    const at::Tensor contrast = EpisodeContrastLoss();
    double contrast_value = 0.0;
    if (contrast.defined()) {
      contrast_value = contrast.item<double>();
      CheckFinite(contrast_value, "episode-contrast loss");
      loss = loss + contrast;
    }
    critic_optimizer_->ClearGradients();
    policy_optimizer_->ClearGradients();
    loss.backward();
    SyncGradients(synced_parameters_);
    // Each network's gradients clipped to crr.gradient_clip, then Adam.
    critic_optimizer_->ClipAndStep();
    policy_optimizer_->ClipAndStep();

    Metrics metrics;
    metrics["critic_loss"] = critic_value;
    metrics["policy_loss"] = policy_value;
    if (final_state.defined()) metrics["final_state_loss"] = final_state_value;
    if (contrast.defined()) metrics["contrast_loss"] = contrast_value;
    metrics["q_mean"] = q_values.mean().item<double>();
    metrics["advantage_mean"] = advantages.mean().item<double>();
    metrics["weight_mean"] = weights.mean().item<double>();
    metrics["reward_mean"] = side.rewards.mean().item<double>();
    return metrics;
  }

  RewardSource source_ = RewardSource::kFlat;
  bool concurrent_ = false;        // the side task on a second thread
  bool splits_unlabeled_ = false;  // B_U^1, B_U^2 from the halves of D_U
  std::optional<Sampler> expert_, unlabeled_1_, unlabeled_2_, all_;
  std::optional<Sampler> early_expert_, early_unlabeled_;
  std::optional<RewardModel> reward_;
  CriticNet critic_{nullptr};
  ObservationEncoder target_encoder_{nullptr};
  PolicyNet target_policy_{nullptr};
  CriticNet target_critic_{nullptr};
  at::Tensor support_;
  at::Tensor annotations_;  // two-phase: R(s_{t+1}) per step t
  std::optional<TargetRewardCache> reward_cache_;  // joint, crr.reward_cache
  std::unique_ptr<ClippedAdam> critic_optimizer_, policy_optimizer_;
  std::vector<at::Tensor> synced_parameters_;  // critic + encoder + policy
};

}  // namespace

std::unique_ptr<AgentBase> MakeCrrAgent(
    const AgentConfig& config, std::shared_ptr<const Dataset> dataset,
    std::shared_ptr<DataParallel> parallel) {
  return std::make_unique<CrrAgent>(config, std::move(dataset),
                                    std::move(parallel));
}

}  // namespace oril_learning
