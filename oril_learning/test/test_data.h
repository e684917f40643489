// Small datasets made inside the tests (no files).
#ifndef ORIL_LEARNING_TEST_TEST_DATA_H_
#define ORIL_LEARNING_TEST_TEST_DATA_H_

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "oril_learning/core/config/config.h"
#include "oril_learning/core/data/dataset.h"

namespace oril_learning {
namespace testing {

inline std::vector<std::string> ActionNames(int count) {
  std::vector<std::string> names;
  for (int i = 0; i < count; ++i) names.push_back("a" + std::to_string(i));
  return names;
}

// Episodes whose state is (episode, t) and whose action is (t); rewards
// are 0.1 * t when `with_rewards`.
inline Dataset CountingDataset(int demos, int unlabeled, int length,
                               bool with_rewards = false) {
  ObservationSpec spec;
  spec.vector_keys = {{"id", 1}, {"time", 1}};
  DatasetBuilder builder(spec, ActionNames(1));
  for (int e = 0; e < demos + unlabeled; ++e) {
    builder.BeginEpisode(
        "episode_" + std::to_string(e),
        e < demos ? EpisodeLabel::kDemonstration : EpisodeLabel::kUnlabeled);
    for (int t = 0; t < length; ++t) {
      StepObservation observation;
      observation.vectors["id"] = {static_cast<float>(e)};
      observation.vectors["time"] = {static_cast<float>(t)};
      std::optional<float> reward;
      if (with_rewards) reward = 0.1f * t;
      builder.AddStep(observation, {static_cast<float>(t)}, reward);
    }
    builder.EndEpisode();
  }
  return builder.Build();
}

// A 1-D point on [-1, 1] driven by velocity: x' = clip(x + kPointStep a).
// The task is to reach x > kPointGoal. Experts push right (a = +1),
// "bad" unlabeled episodes push left (a = -1), "good" ones push right;
// all with action noise. Ground-truth reward 1[x' > kPointGoal].
constexpr float kPointStep = 0.1f;
constexpr float kPointGoal = 0.8f;

inline float PointNext(float x, float a) {
  return std::max(-1.0f, std::min(1.0f, x + kPointStep * a));
}

inline Dataset PointDataset(int demos, int good_unlabeled, int bad_unlabeled,
                            int length, uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<float> start(-0.5f, 0.5f);
  std::normal_distribution<float> noise(0.0f, 0.1f);
  ObservationSpec spec;
  spec.vector_keys = {{"position", 1}};
  DatasetBuilder builder(spec, ActionNames(1));
  const int episodes = demos + good_unlabeled + bad_unlabeled;
  for (int e = 0; e < episodes; ++e) {
    const bool demo = e < demos;
    const float direction = e < demos + good_unlabeled ? 1.0f : -1.0f;
    builder.BeginEpisode(
        "point_" + std::to_string(e),
        demo ? EpisodeLabel::kDemonstration : EpisodeLabel::kUnlabeled);
    float x = start(random);
    for (int t = 0; t < length; ++t) {
      const float a =
          std::max(-1.0f, std::min(1.0f, direction + noise(random)));
      const float next = PointNext(x, a);
      builder.AddStep({{{"position", {x}}}, {}}, {a},
                      next > kPointGoal ? 1.0f : 0.0f);
      x = next;
    }
    builder.EndEpisode();
  }
  return builder.Build();
}

// Proprio (4-d) and a side x side camera: `episodes` episodes of `length`
// steps, the first two demonstrations; the image is a pattern that changes
// with the step and the episode.
inline Dataset CameraDataset(int side, int episodes, int length) {
  ObservationSpec spec;
  spec.vector_keys = {{"proprio", 4}};
  spec.image_key = "camera";
  spec.image_height = side;
  spec.image_width = side;
  DatasetBuilder builder(spec, ActionNames(2));
  for (int e = 0; e < episodes; ++e) {
    builder.BeginEpisode(
        "pix_" + std::to_string(e),
        e < 2 ? EpisodeLabel::kDemonstration : EpisodeLabel::kUnlabeled);
    for (int t = 0; t < length; ++t) {
      StepObservation observation;
      observation.vectors["proprio"] = {0.1f * t, 0.2f * e, -0.1f * t, 1.0f};
      observation.image.resize(static_cast<size_t>(side) * side * 3);
      for (size_t i = 0; i < observation.image.size(); ++i) {
        observation.image[i] = static_cast<uint8_t>((i * 7 + t * 13 + e) % 256);
      }
      builder.AddStep(observation, {0.1f * e, -0.05f * t}, 0.1f * t);
    }
    builder.EndEpisode();
  }
  return builder.Build();
}

// Tiny networks and fast learning rates for tests of a few hundred steps.
inline AgentConfig TinyConfig(const std::string& agent) {
  AgentConfig config;
  config.agent = agent;
  config.seed = 5;
  config.network.state_embedding = 16;
  config.network.image_embedding = 16;
  config.network.cnn_channels = {4, 4};
  config.network.torso_width = 32;
  config.network.torso_blocks = 1;
  config.network.atoms = 21;
  config.network.v_max = 10.0;
  config.batch = {16, 16, 16, 8};
  config.reward.learning_rate = 3e-3;
  config.crr.learning_rate = 3e-3;
  config.crr.discount = 0.9;
  config.crr.target_update_period = 10;
  config.bc.learning_rate = 3e-3;
  config.bc.batch_size = 32;
  return config;
}

}  // namespace testing
}  // namespace oril_learning

#endif  // ORIL_LEARNING_TEST_TEST_DATA_H_
