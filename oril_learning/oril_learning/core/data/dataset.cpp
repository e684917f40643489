#include "oril_learning/core/data/dataset.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace oril_learning {
namespace {

constexpr int64_t kImageChannels = 3;

std::invalid_argument DatasetError(const std::string& what) {
  return std::invalid_argument("dataset: " + what);
}

at::Tensor IndexTensor(const std::vector<int64_t>& indices) {
  return at::tensor(indices, at::kLong);
}

void CheckFinite(const at::Tensor& tensor, const std::string& name,
                 const std::vector<EpisodeInfo>& episodes) {
  if (!tensor.defined()) return;
  const at::Tensor bad = tensor.isfinite().logical_not();
  if (!bad.any().item<bool>()) return;
  const int64_t row = bad.reshape({bad.size(0), -1})
                          .any(1)
                          .nonzero()
                          .view({-1})[0]
                          .item<int64_t>();
  std::string where = "step " + std::to_string(row);
  for (const EpisodeInfo& episode : episodes) {
    if (row >= episode.begin && row < episode.begin + episode.length) {
      where = "episode '" + episode.id + "' step " +
              std::to_string(row - episode.begin);
    }
  }
  throw DatasetError("non-finite value (NaN or inf) in " + name + " at " +
                     where);
}

}  // namespace

int64_t ObservationSpec::state_size() const {
  int64_t size = 0;
  for (const auto& key : vector_keys) size += key.second;
  return size;
}

bool ObservationSpec::operator==(const ObservationSpec& other) const {
  return vector_keys == other.vector_keys && image_key == other.image_key &&
         image_height == other.image_height && image_width == other.image_width;
}

Dataset::Dataset(ObservationSpec spec, std::vector<std::string> action_names,
                 std::vector<EpisodeInfo> episodes, at::Tensor state,
                 at::Tensor image, at::Tensor actions, at::Tensor rewards)
    : spec_(std::move(spec)),
      action_names_(std::move(action_names)),
      episodes_(std::move(episodes)),
      state_(std::move(state)),
      image_(std::move(image)),
      actions_(std::move(actions)),
      rewards_(std::move(rewards)) {
  if (!actions_.defined() || actions_.dim() != 2 ||
      actions_.scalar_type() != at::kFloat) {
    throw DatasetError("actions must be a float [steps, action_size] tensor");
  }
  const int64_t steps = actions_.size(0);
  if (steps == 0) throw DatasetError("no steps");
  if (static_cast<int64_t>(action_names_.size()) != actions_.size(1)) {
    throw DatasetError("action has " + std::to_string(actions_.size(1)) +
                       " entries but " + std::to_string(action_names_.size()) +
                       " action names");
  }
  if (spec_.state_size() == 0 && !spec_.has_image()) {
    throw DatasetError("observation spec has neither vectors nor an image");
  }
  if (!state_.defined() || state_.dim() != 2 || state_.size(0) != steps ||
      state_.size(1) != spec_.state_size() ||
      state_.scalar_type() != at::kFloat) {
    throw DatasetError("state must be float [" + std::to_string(steps) + ", " +
                       std::to_string(spec_.state_size()) + "]");
  }
  if (spec_.has_image()) {
    if (!image_.defined() || image_.scalar_type() != at::kByte ||
        image_.sizes() !=
            at::IntArrayRef({steps, spec_.image_height, spec_.image_width,
                             kImageChannels}) ||
        !image_.is_contiguous()) {
      throw DatasetError(
          "image '" + spec_.image_key + "' must be contiguous uint8 [" +
          std::to_string(steps) + ", " + std::to_string(spec_.image_height) +
          ", " + std::to_string(spec_.image_width) + ", 3]");
    }
  } else if (image_.defined()) {
    throw DatasetError("image given but the observation spec has none");
  }
  if (rewards_.defined() && (rewards_.dim() != 1 || rewards_.size(0) != steps ||
                             rewards_.scalar_type() != at::kFloat)) {
    throw DatasetError("rewards must be float [" + std::to_string(steps) + "]");
  }
  int64_t next = 0;
  for (const EpisodeInfo& episode : episodes_) {
    if (episode.begin != next || episode.length < 1) {
      throw DatasetError("episode '" + episode.id +
                         "' does not continue the previous one (begin " +
                         std::to_string(episode.begin) + ", length " +
                         std::to_string(episode.length) + ")");
    }
    next += episode.length;
  }
  if (next != steps) {
    throw DatasetError("episodes cover " + std::to_string(next) + " of " +
                       std::to_string(steps) + " steps");
  }
  CheckFinite(state_, "state", episodes_);
  CheckFinite(actions_, "action", episodes_);
  CheckFinite(rewards_, "reward", episodes_);
  is_expert_ = at::zeros({steps}, at::kFloat);
  episode_last_ = at::empty({steps}, at::kLong);
  for (const EpisodeInfo& episode : episodes_) {
    if (episode.label == EpisodeLabel::kDemonstration) {
      is_expert_.narrow(0, episode.begin, episode.length).fill_(1.0);
    }
    episode_last_.narrow(0, episode.begin, episode.length)
        .fill_(episode.begin + episode.length - 1);
  }
}

ObservationBatch Dataset::Observations(const at::Tensor& steps) const {
  ObservationBatch batch;
  batch.state = state_.index_select(0, steps);
  if (image_.defined()) batch.image = image_.index_select(0, steps);
  return batch;
}

TransitionBatch Dataset::Transitions(const at::Tensor& steps) const {
  TransitionBatch batch;
  batch.observation = Observations(steps);
  batch.next_observation = Observations(steps + 1);
  batch.action = actions_.index_select(0, steps);
  if (rewards_.defined()) batch.reward = rewards_.index_select(0, steps);
  batch.step = steps;
  batch.is_expert = is_expert_.index_select(0, steps);
  return batch;
}

at::Tensor Dataset::FinalStates(const at::Tensor& steps) const {
  return state_.index_select(0, episode_last_.index_select(0, steps));
}

NStepWindow Dataset::NStepWindows(const at::Tensor& steps, int64_t n) const {
  if (n < 1) throw DatasetError("n-step windows need n >= 1");
  NStepWindow window;
  const at::Tensor remaining = episode_last_.index_select(0, steps) - steps;
  if (remaining.numel() > 0 && remaining.min().item<int64_t>() < 1) {
    throw DatasetError("n-step window from a step without a successor");
  }
  window.length = remaining.clamp_max(n);
  window.bootstrap = steps + window.length;
  const at::Tensor offsets = at::arange(n, at::kLong).unsqueeze(0);
  const at::Tensor inside = offsets < window.length.unsqueeze(1);
  window.valid = inside.to(at::kFloat);
  window.transitions =
      steps.unsqueeze(1) + at::minimum(offsets, window.length.unsqueeze(1) - 1);
  return window;
}

DatasetBuilder::DatasetBuilder(ObservationSpec spec,
                               std::vector<std::string> action_names)
    : spec_(std::move(spec)), action_names_(std::move(action_names)) {
  if (action_names_.empty()) throw DatasetError("no action names");
  for (const auto& key : spec_.vector_keys) {
    if (key.second < 1) {
      throw DatasetError("observation entry '" + key.first +
                         "' must have size >= 1");
    }
  }
  if (spec_.has_image() && (spec_.image_height < 1 || spec_.image_width < 1)) {
    throw DatasetError("image '" + spec_.image_key + "' needs a size");
  }
}

void DatasetBuilder::BeginEpisode(const std::string& id, EpisodeLabel label) {
  if (in_episode_) {
    throw DatasetError("BeginEpisode('" + id + "') inside episode '" +
                       episodes_.back().id + "'");
  }
  in_episode_ = true;
  episodes_.push_back({id, label, steps_, 0});
}

void DatasetBuilder::AddStep(const StepObservation& observation,
                             const std::vector<float>& action,
                             std::optional<float> reward) {
  if (!in_episode_) throw DatasetError("AddStep outside an episode");
  const std::string where = "episode '" + episodes_.back().id + "' step " +
                            std::to_string(episodes_.back().length);
  if (action.size() != action_names_.size()) {
    throw DatasetError(where + ": action has " + std::to_string(action.size()) +
                       " entries, expected " +
                       std::to_string(action_names_.size()));
  }
  for (const auto& key : spec_.vector_keys) {
    const auto found = observation.vectors.find(key.first);
    if (found == observation.vectors.end()) {
      throw DatasetError(where + ": observation entry '" + key.first +
                         "' missing");
    }
    if (static_cast<int64_t>(found->second.size()) != key.second) {
      throw DatasetError(where + ": observation entry '" + key.first +
                         "' has " + std::to_string(found->second.size()) +
                         " values, expected " + std::to_string(key.second));
    }
  }
  if (observation.vectors.size() != spec_.vector_keys.size()) {
    throw DatasetError(where + ": observation has entries the spec lacks");
  }
  const size_t image_bytes =
      spec_.has_image()
          ? static_cast<size_t>(spec_.image_height * spec_.image_width *
                                kImageChannels)
          : 0;
  if (observation.image.size() != image_bytes) {
    throw DatasetError(where + ": image has " +
                       std::to_string(observation.image.size()) +
                       " bytes, expected " + std::to_string(image_bytes));
  }
  for (const auto& key : spec_.vector_keys) {
    const std::vector<float>& values = observation.vectors.at(key.first);
    state_.insert(state_.end(), values.begin(), values.end());
  }
  image_.insert(image_.end(), observation.image.begin(),
                observation.image.end());
  actions_.insert(actions_.end(), action.begin(), action.end());
  rewards_.push_back(reward.value_or(0.0f));
  if (reward) ++rewarded_steps_;
  ++steps_;
  ++episodes_.back().length;
}

void DatasetBuilder::EndEpisode() {
  if (!in_episode_) throw DatasetError("EndEpisode outside an episode");
  if (episodes_.back().length == 0) {
    throw DatasetError("episode '" + episodes_.back().id + "' has no steps");
  }
  in_episode_ = false;
}

Dataset DatasetBuilder::Build() {
  if (in_episode_) {
    throw DatasetError("Build inside episode '" + episodes_.back().id + "'");
  }
  if (rewarded_steps_ != 0 && rewarded_steps_ != steps_) {
    throw DatasetError("rewards given for " + std::to_string(rewarded_steps_) +
                       " of " + std::to_string(steps_) +
                       " steps (all or none)");
  }
  const int64_t action_size = static_cast<int64_t>(action_names_.size());
  at::Tensor state =
      at::tensor(state_, at::kFloat).view({steps_, spec_.state_size()});
  at::Tensor image;
  if (spec_.has_image()) {
    image = at::tensor(at::ArrayRef<uint8_t>(image_), at::kByte)
                .view({steps_, spec_.image_height, spec_.image_width,
                       kImageChannels});
  }
  at::Tensor actions =
      at::tensor(actions_, at::kFloat).view({steps_, action_size});
  at::Tensor rewards;
  if (rewarded_steps_ > 0) rewards = at::tensor(rewards_, at::kFloat);
  return Dataset(spec_, action_names_, episodes_, state, image, actions,
                 rewards);
}

Normalization Normalization::Compute(const Dataset& dataset) {
  Normalization stats;
  stats.state_mean = dataset.state().mean(0);
  stats.state_std =
      dataset.state().std(0, /*unbiased=*/false).clamp_min(kMinStd);
  stats.action_mean = dataset.actions().mean(0);
  stats.action_std =
      dataset.actions().std(0, /*unbiased=*/false).clamp_min(kMinStd);
  return stats;
}

at::Tensor Normalization::NormalizeState(const at::Tensor& state) const {
  return (state - state_mean) / state_std;
}

at::Tensor Normalization::NormalizeAction(const at::Tensor& action) const {
  return (action - action_mean) / action_std;
}

at::Tensor Normalization::DenormalizeAction(const at::Tensor& action) const {
  return action * action_std + action_mean;
}

UnlabeledSplit SplitUnlabeled(const Dataset& dataset, uint64_t seed) {
  std::vector<int64_t> unlabeled;
  for (size_t e = 0; e < dataset.episodes().size(); ++e) {
    if (dataset.episodes()[e].label == EpisodeLabel::kUnlabeled) {
      unlabeled.push_back(static_cast<int64_t>(e));
    }
  }
  std::mt19937_64 random(seed);
  // Fisher-Yates with our own draws: std::shuffle's result differs between
  // standard libraries, this does not.
  for (size_t i = unlabeled.size(); i > 1; --i) {
    const size_t j = static_cast<size_t>(random() % i);
    std::swap(unlabeled[i - 1], unlabeled[j]);
  }
  UnlabeledSplit split;
  const size_t half = (unlabeled.size() + 1) / 2;
  split.first.assign(unlabeled.begin(), unlabeled.begin() + half);
  split.second.assign(unlabeled.begin() + half, unlabeled.end());
  std::sort(split.first.begin(), split.first.end());
  std::sort(split.second.begin(), split.second.end());
  return split;
}

TransitionPools MakePools(const Dataset& dataset, const UnlabeledSplit& split,
                          int64_t early_steps) {
  const auto& episodes = dataset.episodes();
  std::vector<int> part(episodes.size(), 0);  // 0 = D_E, 1 = D_U^1, 2 = D_U^2
  for (int64_t e : split.first) part[e] = 1;
  for (int64_t e : split.second) part[e] = 2;
  std::vector<int64_t> expert, unlabeled, first, second, all, early_expert,
      early_first;
  for (size_t e = 0; e < episodes.size(); ++e) {
    const EpisodeInfo& episode = episodes[e];
    const bool is_expert = episode.label == EpisodeLabel::kDemonstration;
    for (int64_t t = 0; t < episode.length; ++t) {
      const int64_t step = episode.begin + t;
      if (t < early_steps) {
        if (is_expert) early_expert.push_back(step);
        if (!is_expert && part[e] == 1) early_first.push_back(step);
      }
      if (t + 1 >= episode.length) continue;  // no successor
      all.push_back(step);
      if (is_expert) {
        expert.push_back(step);
      } else {
        unlabeled.push_back(step);
        (part[e] == 1 ? first : second).push_back(step);
      }
    }
  }
  return {IndexTensor(expert),     IndexTensor(unlabeled),
          IndexTensor(first),      IndexTensor(second),
          IndexTensor(all),        IndexTensor(early_expert),
          IndexTensor(early_first)};
}

Sampler::Sampler(at::Tensor pool, const std::string& name)
    : pool_(std::move(pool)) {
  if (!pool_.defined() || pool_.numel() == 0) {
    throw std::invalid_argument("sampler " + name +
                                ": no transitions to sample from (is the " +
                                name + " set empty?)");
  }
}

at::Tensor Sampler::Sample(int64_t count, at::Generator generator) const {
  const at::Tensor positions =
      at::randint(pool_.size(0), {count}, generator, at::kLong);
  return pool_.index_select(0, positions);
}

}  // namespace oril_learning
