// Configuration of the learner: one struct per part with documented
// defaults (the paper's CRR defaults; oril_learning/README.md,
// "Configuration"), read from YAML. Every key is optional; unknown keys are
// errors (a typo must not silently fall back to a default).
#ifndef ORIL_LEARNING_CORE_CONFIG_CONFIG_H_
#define ORIL_LEARNING_CORE_CONFIG_CONFIG_H_

#include <cstdint>
#include <string>

#include "oril_learning/core/networks/losses.h"
#include "oril_learning/core/networks/network_config.h"
#include "oril_learning/core/runtime/torch_runtime.h"

namespace oril_learning {

// Input augmentation: the reward model's (ORIL_R, ORIL_P, ORIL_T), and the
// policy's and critic's (AgentConfig::input_augmentation).
struct AugmentationConfig {
  bool enabled = true;
  int64_t image_shift = 4;      // random shift/crop, up to +/- [px]
  double brightness = 0.1;      // per-image gain jitter, +/- [fraction]
  double channel_shift = 0.05;  // per-image, per-channel offset, +/- [0..1]
  double state_noise = 0.01;    // Gaussian noise on the normalised state [std]
};

// Reward models (ORIL_R, ORIL_P, ORIL_T).
struct RewardConfig {
  double eta = 0.5;  // ORIL_P class prior of D_E in D_U
  // ORIL_P: log, sigmoid or bounded_negative losses (PuSurrogate).
  PuSurrogate pu_loss = PuSurrogate::kLog;
  // ORIL_P: clamp the negative-class risk at 0 (nnPU). Without it the PU
  // risk is unbounded below and the reward model memorises D_E (measured:
  // loss -> -200, R ~ 1e-4 on every unlabeled success).
  bool non_negative = true;
  // Adam. Every learning rate is 3e-4, not the paper's 1e-4: our budget is
  // 1e4 updates, not 1e6, and at 1e-4 every agent alike learned less in it
  // (README "Training budget"). Changed for all agents together.
  double learning_rate = 3e-4;
  double gradient_clip = 40.0;  // global norm
  bool split_unlabeled = true;  // reward model sees only D_U^1
  int64_t early_steps = 10;     // ORIL_T: early states are t < this
  // Observation keys the reward model sees (vector keys and the image key);
  // empty = all. Policy and critic always see every key. Leaving out what
  // is constant within an episode (a target's pose) keeps a discriminator
  // of a few demonstrations from telling them apart by it alone.
  std::vector<std::string> observation_keys;
  AugmentationConfig augmentation;
  // The target network (what CRR's rewards and the two-phase annotation
  // read) copies a moving average of the online network's weights over the
  // reward updates, this decay per update, instead of its last weights
  // (e.g. 0.999); 0 = off. Training of the online network is unchanged.
  double average = 0.0;
};

enum class AdvantageBaseline { kMean, kMax };
enum class Schedule { kJoint, kTwoPhase };

// Critic-Regularized Regression (every CRR-based agent).
struct CrrConfig {
  double discount = 0.99;              // gamma
  int64_t target_update_period = 100;  // hard copy every N updates
  // TD target over n rewards, then gamma^n z: 5 carries a sparse reward
  // back within 1e4 updates where 1 does not (README, "n-step targets").
  int64_t n_step = 5;
  int64_t action_samples = 4;  // m in the advantage baseline
  AdvantageBaseline baseline = AdvantageBaseline::kMean;
  WeightMode weights = WeightMode::kBinary;  // f(A): binary or exp
  double beta = 1.0;                         // exp weights: exp(A / beta)
  double weight_clip = 20.0;                 // exp weights: min(., clip)
  double learning_rate = 3e-4;               // Adam, critic and policy
  double gradient_clip = 40.0;               // global norm per network
  Schedule schedule = Schedule::kJoint;      // Algorithm 1, or two-phase
  int64_t reward_steps = 5000;               // two-phase: reward updates first
  // Joint: keep each state's target reward until the reward target network
  // changes (TargetRewardCache), instead of recomputing it per sample.
  bool reward_cache = false;
};

// Behaviour cloning (BC_pos, BC_all).
struct BcConfig {
  double learning_rate = 3e-4;  // Adam
  double gradient_clip = 40.0;
  int64_t batch_size = 96;  // transitions per update
};

// Auxiliary losses on the image encoder, every agent alike.
struct AuxiliaryConfig {
  // Hindsight final-state prediction: from the image features alone, the
  // normalised last state of the demonstration a D_E transition belongs to
  // (where the arm ends up: for reach, at the target). Its weight beside
  // the agent's loss; 0 = off. Needs an image.
  double final_state = 0.0;
  // Episode contrast (InfoNCE): the image features of two random steps of
  // one episode must pick each other out among `contrast_pairs` episodes
  // drawn from the whole dataset (D_E + D_U, no labels needed). What stays
  // the same within an episode and differs between episodes is where the
  // task's objects are, so the encoder learns to see them from every
  // episode, not from the demonstrations alone. Its weight beside the
  // agent's loss; 0 = off. Needs an image.
  double episode_contrast = 0.0;
  int64_t contrast_pairs = 32;  // episodes per update (fewer if fewer exist)
};

// Batch parts of Algorithm 1: B_E + B_U^1 + B_U^2.
struct BatchConfig {
  int64_t expert = 32;       // from D_E
  int64_t unlabeled_1 = 32;  // from D_U^1
  int64_t unlabeled_2 = 32;  // from D_U^2 (from D_U without the split)
  int64_t early = 16;        // ORIL_T: from each early-state set
};

struct AgentConfig {
  // FR, ORIL_R, ORIL_P (alias ORIL), ORIL_T, CRR_GT, BC_pos or BC_all.
  std::string agent = "ORIL_P";
  uint64_t seed = 0;
  // Seed the split of D_U into D_U^1 and D_U^2, and the networks' initial
  // weights, apart from `seed` (which also seeds sampling and
  // augmentation), so that training seeds can share either; -1 = `seed`.
  int64_t unlabeled_split_seed = -1;
  int64_t init_seed = -1;
  // One ATen thread: a second one is 1.7x on an idle machine's pixel
  // training but 5x slower beside any other load (README, "Benchmark").
  // intra_op_threads 0 = by input (2 with an image, 1 for state; the agent
  // resolves it, agent_base.cpp).
  RuntimeOptions runtime{"cpu", /*intra_op_threads=*/1, /*blas_threads=*/1};
  // CRR agents: 2 runs the rewards, the TD target and the reward model's
  // step on a second thread beside the critic and policy step, with the
  // same random draws in the same order, so the same numbers as 1. 0 =
  // auto: 2 in a single process when 2 x intra-op threads <= the usable
  // cores, else 1. BC: no effect.
  int update_threads = 0;
  // The exported policy (encoder + GMM head): an exponential moving average
  // of their weights over the policy updates with this decay per update
  // (Polyak averaging; training is unchanged), 0 = the last weights.
  double policy_average = 0.0;
  std::string network_preset = "cpu";  // base of `network` (cpu | paper)
  NetworkConfig network;
  BatchConfig batch;
  RewardConfig reward;
  CrrConfig crr;
  BcConfig bc;
  AuxiliaryConfig auxiliary;
  // Augmentation of the policy's and the critic's inputs (DrQ's random
  // shift: pad by the border, crop back at a random offset), each state of
  // an update drawn apart: s for the losses, the bootstrap state for the TD
  // target. Rewards are computed from unaugmented states. Off by default;
  // the reward model has its own (reward.augmentation).
  AugmentationConfig input_augmentation{/*enabled=*/false, /*image_shift=*/4,
                                        /*brightness=*/0.0,
                                        /*channel_shift=*/0.0,
                                        /*state_noise=*/0.0};
};

// What an agent name stands for, decided once from the name (agent.h has
// the table): how it learns and, for CRR, where its reward comes from.
struct AgentKind {
  enum class Learner { kBc, kCrr };
  enum class Reward {
    kNone,               // BC: no reward
    kFlat,               // FR: 1 on D_E, 0 on D_U
    kGroundTruth,        // CRR_GT: the dataset's rewards
    kClassifier,         // ORIL_R: learned, D_E vs D_U
    kPositiveUnlabeled,  // ORIL_P: learned, PU risk
    kTrail,              // ORIL_T: learned, PU with early-state constraint
  };
  std::string name;  // canonical: FR, ORIL_R, ORIL_P, ORIL_T, CRR_GT, BC_*
  Learner learner = Learner::kCrr;
  Reward reward = Reward::kNone;
  bool demonstrations_only = false;  // BC_pos: imitates D_E alone
  bool learns_reward() const {
    return reward == Reward::kClassifier ||
           reward == Reward::kPositiveUnlabeled || reward == Reward::kTrail;
  }
};

// Every agent the learner trains, in the table's order (agent.h).
const std::vector<AgentKind>& AgentKinds();
// One YAML line per agent, e.g. "ORIL_P: {learner: crr, learns_reward:
// true, demonstrations_only: false}": `train --list-agents`, for scripts
// that must know which agents learn a reward without repeating the table.
std::string AgentKindsYaml();

// The kind of agent `name` (ORIL is ORIL_P); throws std::invalid_argument
// naming `parameter` for an unknown name.
AgentKind AgentKindOf(const std::string& name,
                      const std::string& parameter = "agent");
// AgentKindOf(name, parameter).name.
std::string CanonicalAgentName(const std::string& name,
                               const std::string& parameter = "agent");

// Reads a config from YAML text; `source` (a file name) goes into errors.
// Throws std::invalid_argument naming the source and key on unknown keys,
// wrong types, or invalid values.
AgentConfig AgentConfigFromYaml(const std::string& yaml,
                                const std::string& source = "<string>");
AgentConfig LoadAgentConfig(const std::string& path);
// Every key with its value (the resolved config of a training run).
std::string AgentConfigToYaml(const AgentConfig& config);

// Throws std::invalid_argument naming the key for values out of range.
void ValidateAgentConfig(const AgentConfig& config);

// The seeds of the D_U^1 / D_U^2 split and of the initial weights:
// unlabeled_split_seed and init_seed, or seed where they are -1.
uint64_t UnlabeledSplitSeed(const AgentConfig& config);
uint64_t InitSeed(const AgentConfig& config);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_CONFIG_CONFIG_H_
