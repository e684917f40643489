// The offline dataset: episodes of (observation, action) steps labelled as
// demonstration (D_E) or unlabeled (D_U), held as a few contiguous tensors
// over all steps. Vector observation entries are concatenated, in the
// spec's key order, into one float `state` row per step; the optional image
// stays uint8 HxWx3 (it may wrap memory the dataset does not own, e.g. a
// memory-mapped cache) and becomes float only per batch. Transition t is
// (s_t, a_t, s_{t+1}) inside one episode: episodes are time-limited, so the
// last step (no successor) is not a transition but is still a state.
#ifndef ORIL_LEARNING_CORE_DATA_DATASET_H_
#define ORIL_LEARNING_CORE_DATA_DATASET_H_

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace oril_learning {

enum class EpisodeLabel { kDemonstration, kUnlabeled };

// What one observation holds, fixed for a dataset.
struct ObservationSpec {
  // Float vector entries, concatenated in this order into the state, e.g.
  // {{"proprio", 18}, {"object_poses", 7}}.
  std::vector<std::pair<std::string, int64_t>> vector_keys;
  // Name of the one image entry; empty = no image.
  std::string image_key;
  int64_t image_height = 0;  // [px]
  int64_t image_width = 0;   // [px]

  int64_t state_size() const;
  bool has_image() const { return !image_key.empty(); }
  bool operator==(const ObservationSpec& other) const;
  bool operator!=(const ObservationSpec& other) const {
    return !(*this == other);
  }
};

// One observation as a converter or a policy node sees it.
struct StepObservation {
  std::map<std::string, std::vector<float>> vectors;
  std::vector<uint8_t> image;  // HxWx3 rgb8, row-major, top-left first
};

struct EpisodeInfo {
  std::string id;
  EpisodeLabel label = EpisodeLabel::kUnlabeled;
  int64_t begin = 0;   // index of the first step in the step tensors
  int64_t length = 0;  // [steps]
};

// Observations of a batch (raw: not normalised; image uint8).
struct ObservationBatch {
  at::Tensor state;  // [B, state_size] float
  at::Tensor image;  // [B, H, W, 3] uint8, undefined without image
};

struct TransitionBatch {
  ObservationBatch observation;
  ObservationBatch next_observation;
  at::Tensor action;     // [B, action_size] float
  at::Tensor reward;     // [B] ground-truth reward, undefined without
  at::Tensor step;       // [B] int64 step index of s_t
  at::Tensor is_expert;  // [B] float 1 for D_E transitions, else 0
};

// The n transitions an n-step TD target sums rewards over, from start step
// t: t .. t+k-1 with k = min(n, steps from t to its episode's last state),
// then the state s_{t+k} it bootstraps from. Episodes are time-limited, so
// a window cut at the episode's end still bootstraps (gamma^k).
struct NStepWindow {
  at::Tensor transitions;  // [B, n] int64 t+i, repeated as t+k-1 for i >= k
  at::Tensor valid;        // [B, n] float 1 for i < k, else 0
  at::Tensor bootstrap;    // [B] int64 t+k
  at::Tensor length;       // [B] int64 k
};

class Dataset {
 public:
  // Takes the step tensors as they are (no copy): state [N, D] float,
  // image [N, H, W, 3] uint8 contiguous or undefined, actions [N, A] float,
  // rewards [N] float or undefined. `rewards[t]` is the ground-truth reward
  // of transition (s_t, a_t, s_{t+1}). Throws std::invalid_argument naming
  // the episode/entry on inconsistent sizes, episodes that do not tile the
  // steps, or non-finite values.
  Dataset(ObservationSpec spec, std::vector<std::string> action_names,
          std::vector<EpisodeInfo> episodes, at::Tensor state, at::Tensor image,
          at::Tensor actions, at::Tensor rewards);

  const ObservationSpec& spec() const { return spec_; }
  const std::vector<std::string>& action_names() const { return action_names_; }
  const std::vector<EpisodeInfo>& episodes() const { return episodes_; }
  int64_t num_steps() const { return actions_.size(0); }
  int64_t action_size() const { return actions_.size(1); }
  bool has_rewards() const { return rewards_.defined(); }
  const at::Tensor& state() const { return state_; }
  const at::Tensor& image() const { return image_; }
  const at::Tensor& actions() const { return actions_; }
  const at::Tensor& rewards() const { return rewards_; }
  // Per step: 1 when it belongs to a demonstration episode.
  const at::Tensor& is_expert() const { return is_expert_; }

  // Observations of the given step indices (int64 [B]).
  ObservationBatch Observations(const at::Tensor& steps) const;
  // Transitions starting at the given step indices (each must have a
  // successor in its episode).
  TransitionBatch Transitions(const at::Tensor& steps) const;
  // The state [B, D] (raw) at the last step of each given step's episode.
  at::Tensor FinalStates(const at::Tensor& steps) const;
  // n-step windows of the transitions starting at the given step indices
  // (each must have a successor in its episode); n >= 1.
  NStepWindow NStepWindows(const at::Tensor& steps, int64_t n) const;

 private:
  ObservationSpec spec_;
  std::vector<std::string> action_names_;
  std::vector<EpisodeInfo> episodes_;
  at::Tensor state_, image_, actions_, rewards_, is_expert_;
  at::Tensor episode_last_;  // per step: index of its episode's last step
};

// Builds a Dataset step by step, checking every entry against the spec.
// Usage: BeginEpisode(...); AddStep(...) x T; EndEpisode(); ... Build().
class DatasetBuilder {
 public:
  // action_names: one per action dimension (e.g. the 9 Jaco joint names).
  DatasetBuilder(ObservationSpec spec, std::vector<std::string> action_names);

  void BeginEpisode(const std::string& id, EpisodeLabel label);
  // action [action units, e.g. rad/s]; reward: ground truth of this
  // transition when the data has it (all steps or none).
  void AddStep(const StepObservation& observation,
               const std::vector<float>& action,
               std::optional<float> reward = std::nullopt);
  void EndEpisode();
  Dataset Build();

 private:
  ObservationSpec spec_;
  std::vector<std::string> action_names_;
  std::vector<EpisodeInfo> episodes_;
  bool in_episode_ = false;
  std::vector<float> state_, actions_, rewards_;
  std::vector<uint8_t> image_;
  int64_t steps_ = 0;
  int64_t rewarded_steps_ = 0;
};

// Per-dimension statistics over all steps of the dataset (D_E and D_U).
struct Normalization {
  at::Tensor state_mean, state_std;    // [D]
  at::Tensor action_mean, action_std;  // [A]
  // Dimensions that barely vary are divided by this floor instead [units].
  static constexpr double kMinStd = 1e-3;

  static Normalization Compute(const Dataset& dataset);
  at::Tensor NormalizeState(const at::Tensor& state) const;
  at::Tensor NormalizeAction(const at::Tensor& action) const;
  at::Tensor DenormalizeAction(const at::Tensor& action) const;
};

// D_U split in half by episode, seeded: the reward model sees only D_U^1.
struct UnlabeledSplit {
  std::vector<int64_t> first;   // episode indices of D_U^1
  std::vector<int64_t> second;  // episode indices of D_U^2
};
UnlabeledSplit SplitUnlabeled(const Dataset& dataset, uint64_t seed);

// Index pools (int64 step indices) the samplers draw from.
struct TransitionPools {
  at::Tensor expert;             // transitions of D_E
  at::Tensor unlabeled;          // transitions of D_U
  at::Tensor unlabeled_1;        // transitions of D_U^1
  at::Tensor unlabeled_2;        // transitions of D_U^2
  at::Tensor all;                // transitions of D_E and D_U
  at::Tensor early_expert;       // states with t < early_steps in D_E
  at::Tensor early_unlabeled_1;  // states with t < early_steps in D_U^1
};
TransitionPools MakePools(const Dataset& dataset, const UnlabeledSplit& split,
                          int64_t early_steps);

// Draws uniformly with replacement from one pool (B_E, B_U^1, B_U^2, ...).
class Sampler {
 public:
  // Throws std::invalid_argument naming the pool when it is empty.
  Sampler(at::Tensor pool, const std::string& name);
  at::Tensor Sample(int64_t count, at::Generator generator) const;
  int64_t size() const { return pool_.size(0); }

 private:
  at::Tensor pool_;
};

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_DATA_DATASET_H_
