#include "oril_learning/core/data/observation_layout.h"

namespace oril_learning {

ObservationSpec SpecFor(const DatasetConfig& config,
                        const std::vector<int64_t>& vector_sizes) {
  ObservationSpec spec;
  spec.vector_keys.emplace_back(
      kProprioKey, static_cast<int64_t>(config.proprio.joints.size() *
                                        config.proprio.fields.size()));
  for (size_t i = 0; i < config.vectors.size(); ++i) {
    spec.vector_keys.emplace_back(config.vectors[i].key, vector_sizes.at(i));
  }
  for (const TransformConfig& transform : config.transforms) {
    spec.vector_keys.emplace_back(transform.key, transform.size());
  }
  if (!config.image.topic.empty()) {
    spec.image_key = "image";
    spec.image_height = config.image.height;
    spec.image_width = config.image.tiled_width();
  }
  return spec;
}

}  // namespace oril_learning
