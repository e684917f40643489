// Network inputs from raw observation batches, and the reward model's data
// augmentation (image shift/crop + colour jitter, state noise).
#ifndef ORIL_LEARNING_AUGMENTATION_H_
#define ORIL_LEARNING_AUGMENTATION_H_

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>
#include <c10/core/Device.h>

#include "oril_learning/config.h"
#include "oril_learning/dataset.h"

namespace oril_learning {

struct NetworkInput {
  at::Tensor state;  // normalised [B, D]
  at::Tensor image;  // float [B, 3, H, W] in [0, 1], undefined without
};

// Moves a raw batch to `device`, normalises the state, converts the image.
NetworkInput PrepareInput(const ObservationBatch& batch,
                          const Normalization& normalization,
                          const c10::Device& device);

// Augmented copy of `input`. Shifts are drawn from `host_generator` (CPU),
// noise from `generator` (on the input's device).
NetworkInput Augment(const NetworkInput& input,
                     const AugmentationConfig& config,
                     at::Generator host_generator, at::Generator generator);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_AUGMENTATION_H_
