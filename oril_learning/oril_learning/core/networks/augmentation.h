// The reward model's data augmentation (image shift/crop + colour jitter,
// state noise) of network inputs (network_input.h).
#ifndef ORIL_LEARNING_CORE_NETWORKS_AUGMENTATION_H_
#define ORIL_LEARNING_CORE_NETWORKS_AUGMENTATION_H_

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>
#include <c10/core/Device.h>

#include "oril_learning/core/config/config.h"
#include "oril_learning/core/networks/network_input.h"

namespace oril_learning {

// Augmented copy of `input`. Shifts are drawn from `host_generator` (CPU),
// noise from `generator` (on the input's device).
NetworkInput Augment(const NetworkInput& input,
                     const AugmentationConfig& config,
                     at::Generator host_generator, at::Generator generator);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_NETWORKS_AUGMENTATION_H_
