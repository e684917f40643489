#include "oril_learning/core/networks/network_input.h"

#include "oril_learning/core/networks/networks.h"

namespace oril_learning {

NetworkInput PrepareInput(const ObservationBatch& batch,
                          const Normalization& normalization,
                          const c10::Device& device) {
  NetworkInput input;
  input.state = normalization.NormalizeState(batch.state.to(device));
  if (batch.image.defined()) input.image = ImageToFloat(batch.image.to(device));
  return input;
}

}  // namespace oril_learning
