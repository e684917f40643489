// Input augmentation: a random shift is a crop of the border-padded image,
// the output keeps the input's memory layout, and off means untouched.
#include "oril_learning/core/networks/augmentation.h"

#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

namespace oril_learning {
namespace {

NetworkInput CameraBatch() {
  // As ImageToFloat makes them: [B, 3, H, W] views of [B, H, W, 3] bytes.
  NetworkInput input;
  input.state = at::rand({4, 5});
  input.image = at::rand({4, 8, 8, 3}).permute({0, 3, 1, 2});
  return input;
}

TEST(Augment, AShiftIsACropOfTheBorderPaddedImage) {
  const NetworkInput input = CameraBatch();
  AugmentationConfig config{true, /*image_shift=*/2, 0.0, 0.0, 0.0};
  const NetworkInput out =
      Augment(input, config, at::make_generator<at::CPUGeneratorImpl>(3),
              at::make_generator<at::CPUGeneratorImpl>(4));
  ASSERT_EQ(out.image.sizes(), input.image.sizes());
  EXPECT_TRUE(at::equal(out.state, input.state));
  const at::Tensor padded =
      at::replication_pad2d(input.image.contiguous(), {2, 2, 2, 2});
  bool shifted = false;
  for (int64_t b = 0; b < 4; ++b) {
    bool found = false;
    for (int64_t dy = 0; dy <= 4 && !found; ++dy) {
      for (int64_t dx = 0; dx <= 4 && !found; ++dx) {
        found = at::equal(out.image[b],
                          padded[b].narrow(1, dy, 8).narrow(2, dx, 8));
        if (found) shifted = shifted || dy != 2 || dx != 2;
      }
    }
    EXPECT_TRUE(found) << "image " << b << " is no crop";
  }
  EXPECT_TRUE(shifted) << "no image moved";
}

TEST(Augment, KeepsTheInputsMemoryLayout) {
  const NetworkInput input = CameraBatch();
  ASSERT_TRUE(input.image.is_contiguous(at::MemoryFormat::ChannelsLast));
  for (const AugmentationConfig& config :
       {AugmentationConfig{true, 4, 0.0, 0.0, 0.0},
        AugmentationConfig{true, 4, 0.1, 0.05, 0.01}}) {
    const NetworkInput out =
        Augment(input, config, at::make_generator<at::CPUGeneratorImpl>(1),
                at::make_generator<at::CPUGeneratorImpl>(2));
    EXPECT_TRUE(out.image.is_contiguous(at::MemoryFormat::ChannelsLast));
  }
}

TEST(Augment, OffLeavesTheInputAsItIs) {
  const NetworkInput input = CameraBatch();
  AugmentationConfig config{false, 4, 0.1, 0.05, 0.01};
  const NetworkInput out =
      Augment(input, config, at::make_generator<at::CPUGeneratorImpl>(1),
              at::make_generator<at::CPUGeneratorImpl>(2));
  EXPECT_TRUE(out.image.is_same(input.image));
  EXPECT_TRUE(out.state.is_same(input.state));
}

}  // namespace
}  // namespace oril_learning
