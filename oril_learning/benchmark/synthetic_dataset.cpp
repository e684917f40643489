#include "synthetic_dataset.h"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace oril_learning {
namespace {

constexpr int64_t kActionSize = 9;  // Jaco: 6 arm joints + 3 fingers

}  // namespace

std::shared_ptr<const Dataset> BenchmarkDataset(bool pixels, int episodes,
                                                int length) {
  ObservationSpec spec;
  if (pixels) {
    spec.vector_keys = {{"proprio", 18}};
    spec.image_key = "camera";
    spec.image_height = 64;
    spec.image_width = 64;
  } else {
    spec.vector_keys = {{"proprio", 18}, {"object_poses", 22}};  // 40-d
  }
  std::vector<std::string> names;
  for (int64_t i = 0; i < kActionSize; ++i) {
    names.push_back("a" + std::to_string(i));
  }
  std::mt19937_64 random(1);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  DatasetBuilder builder(spec, names);
  for (int e = 0; e < episodes; ++e) {
    builder.BeginEpisode(
        "episode_" + std::to_string(e),
        e % 5 == 0 ? EpisodeLabel::kDemonstration : EpisodeLabel::kUnlabeled);
    for (int t = 0; t < length; ++t) {
      StepObservation observation;
      for (const auto& key : spec.vector_keys) {
        std::vector<float>& values = observation.vectors[key.first];
        for (int64_t i = 0; i < key.second; ++i)
          values.push_back(normal(random));
      }
      if (pixels) {
        observation.image.resize(64 * 64 * 3);
        for (uint8_t& pixel : observation.image) pixel = random() & 0xff;
      }
      std::vector<float> action(kActionSize);
      for (float& a : action) a = 0.3f * normal(random);
      builder.AddStep(observation, action, (random() % 4 == 0) ? 1.0f : 0.0f);
    }
    builder.EndEpisode();
  }
  return std::make_shared<Dataset>(builder.Build());
}

}  // namespace oril_learning
