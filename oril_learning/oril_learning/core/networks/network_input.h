// What the networks take: a raw observation batch moved to the device, its
// state normalised and its image in [0, 1]. Training (with augmentation.h
// on top) and the deployed policy build it the same way.
#ifndef ORIL_LEARNING_CORE_NETWORKS_NETWORK_INPUT_H_
#define ORIL_LEARNING_CORE_NETWORKS_NETWORK_INPUT_H_

#include <ATen/core/Tensor.h>
#include <c10/core/Device.h>

#include "oril_learning/core/data/dataset.h"

namespace oril_learning {

struct NetworkInput {
  at::Tensor state;  // normalised [B, D]
  at::Tensor image;  // float [B, 3, H, W] in [0, 1], undefined without
};

// Moves a raw batch to `device`, normalises the state, converts the image.
NetworkInput PrepareInput(const ObservationBatch& batch,
                          const Normalization& normalization,
                          const c10::Device& device);

}  // namespace oril_learning

#endif  // ORIL_LEARNING_CORE_NETWORKS_NETWORK_INPUT_H_
