#include "oril_learning/core/networks/augmentation.h"

#include <ATen/ATen.h>

#include <vector>

#include "oril_learning/core/networks/networks.h"

namespace oril_learning {

NetworkInput Augment(const NetworkInput& input,
                     const AugmentationConfig& config,
                     at::Generator host_generator, at::Generator generator) {
  if (!config.enabled) return input;
  NetworkInput out;
  const auto options = input.state.options();
  out.state = input.state;
  if (config.state_noise > 0.0 && input.state.numel() > 0) {
    out.state =
        input.state +
        config.state_noise * at::randn(input.state.sizes(), generator, options);
  }
  if (!input.image.defined()) return out;
  at::Tensor image = input.image;
  const int64_t batch = image.size(0);
  const int64_t height = image.size(2);
  const int64_t width = image.size(3);
  const int64_t shift = config.image_shift;
  if (shift > 0) {
    // Pad by repeating the border, then crop each image at its own offset.
    const at::Tensor padded =
        at::replication_pad2d(image, {shift, shift, shift, shift});
    const at::Tensor offsets =
        at::randint(2 * shift + 1, {batch, 2}, host_generator, at::kLong);
    const auto offset = offsets.accessor<int64_t, 2>();
    std::vector<at::Tensor> crops;
    crops.reserve(batch);
    for (int64_t b = 0; b < batch; ++b) {
      crops.push_back(padded[b]
                          .narrow(1, offset[b][0], height)
                          .narrow(2, offset[b][1], width));
    }
    image = at::stack(crops);
  }
  if (config.brightness > 0.0 || config.channel_shift > 0.0) {
    const auto image_options = image.options();
    const at::Tensor gain =
        1.0 +
        config.brightness *
            (2.0 * at::rand({batch, 1, 1, 1}, generator, image_options) - 1.0);
    const at::Tensor offset =
        config.channel_shift *
        (2.0 * at::rand({batch, 3, 1, 1}, generator, image_options) - 1.0);
    image = (image * gain + offset).clamp(0.0, 1.0);
  }
  // In the input's memory layout: camera images arrive channels-last
  // (ImageToFloat), and a batch of stacked crops is channels-first, on
  // which every oneDNN convolution of the encoder ran about 6x slower.
  out.image = image.contiguous(input.image.suggest_memory_format());
  return out;
}

}  // namespace oril_learning
