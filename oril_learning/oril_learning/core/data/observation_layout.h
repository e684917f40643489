// The observation layout a dataset config produces: which vector entries,
// in which order and size, and the image. The bag converter writes it into
// a dataset, the policy node checks a policy's spec against it.
#ifndef ORIL_LEARNING_CORE_DATA_OBSERVATION_LAYOUT_H_
#define ORIL_LEARNING_CORE_DATA_OBSERVATION_LAYOUT_H_

#include <cstdint>
#include <vector>

#include "oril_learning/core/data/dataset.h"
#include "oril_learning/core/data/dataset_config.h"

namespace oril_learning {

// The observation key of the proprioceptive entry.
constexpr char kProprioKey[] = "proprio";

// The layout of `config`'s observations; `vector_sizes` are the sizes of
// config.vectors, resolved from the data where the config leaves them to it
// (VectorTopicConfig size 0).
ObservationSpec SpecFor(const DatasetConfig& config,
                        const std::vector<int64_t>& vector_sizes);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_DATA_OBSERVATION_LAYOUT_H_
