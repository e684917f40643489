#include "oril_learning/core/networks/networks.h"

#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>
#include <torch/nn/init.h>
#include <torch/utils.h>

namespace oril_learning {
namespace {

ObservationSpec PixelSpec() {
  ObservationSpec spec;
  spec.vector_keys = {{"proprio", 18}};
  spec.image_key = "camera";
  spec.image_height = 64;
  spec.image_width = 64;
  return spec;
}

NetworkConfig Tiny() {
  NetworkConfig config;
  config.state_embedding = 8;
  config.image_embedding = 8;
  config.cnn_channels = {4, 4, 4};
  config.torso_width = 16;
  config.torso_blocks = 1;
  config.atoms = 11;
  return config;
}

TEST(NetworkPreset, CpuAndPaper) {
  EXPECT_EQ(NetworkPreset("cpu").torso_width, 256);
  EXPECT_EQ(NetworkPreset("cpu"), NetworkConfig());
  const NetworkConfig paper = NetworkPreset("paper");
  EXPECT_EQ(paper.torso_width, 1024);
  EXPECT_EQ(paper.torso_blocks, 4);
  EXPECT_EQ(paper.mixture_components, 5);
  EXPECT_THROW(NetworkPreset("gpu"), std::invalid_argument);
}

TEST(Networks, ShapesForPixelsAndState) {
  torch::manual_seed(0);
  const NetworkConfig config = Tiny();
  ObservationEncoder encoder(PixelSpec(), config);
  EXPECT_EQ(encoder->output_size(), 16);
  const torch::Tensor image =
      torch::randint(0, 256, {3, 64, 64, 3}, torch::kByte);
  const torch::Tensor features =
      encoder->forward(torch::randn({3, 18}), ImageToFloat(image));
  ASSERT_EQ(features.sizes(), (at::IntArrayRef{3, 16}));

  PolicyNet policy(16, 9, config);
  const GaussianMixture mixture = policy->forward(features);
  EXPECT_EQ(mixture.logits.sizes(), (at::IntArrayRef{3, 5}));
  EXPECT_EQ(mixture.means.sizes(), (at::IntArrayRef{3, 5, 9}));
  EXPECT_TRUE((mixture.scales >= config.min_scale).all().item<bool>());

  CriticNet critic(16, 9, config);
  EXPECT_EQ(critic->forward(features, torch::randn({3, 9})).sizes(),
            (at::IntArrayRef{3, 11}));

  RewardNet reward(PixelSpec(), config);
  EXPECT_EQ(reward->forward(torch::randn({3, 18}), ImageToFloat(image)).sizes(),
            (at::IntArrayRef{3}));
}

TEST(Networks, ImageToFloatIsChannelsFirstUnitRange) {
  torch::Tensor image = torch::zeros({1, 2, 2, 3}, torch::kByte);
  image[0][1][0][2] = 255;
  const torch::Tensor x = ImageToFloat(image);
  ASSERT_EQ(x.sizes(), (at::IntArrayRef{1, 3, 2, 2}));
  EXPECT_FLOAT_EQ(x[0][2][1][0].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(x.sum().item<float>(), 1.0f);
}

TEST(Networks, FlopCountsFollowTheLayerSizes) {
  ResidualTorso torso(10, 16, 2);
  EXPECT_DOUBLE_EQ(torso->ForwardFlops(), 2.0 * (10 * 16 + 4 * 16 * 16));
  // One stage of 2 channels on 4x4: conv 3->2 at 4x4, four 2->2 at 2x2,
  // then Linear(2*2*2 -> 5).
  ImpalaCnn cnn(std::vector<int64_t>{2}, 4, 4, 5);
  EXPECT_DOUBLE_EQ(cnn->ForwardFlops(),
                   2.0 * (3 * 2 * 9 * 16 + 4 * 2 * 2 * 9 * 4 + 8 * 5));
  EXPECT_EQ(cnn->forward(torch::zeros({1, 3, 4, 4})).sizes(),
            (at::IntArrayRef{1, 5}));
}

TEST(Networks, SpatialSoftmaxHeadTakesTwoCoordinatesPerChannel) {
  // One stage of 2 channels on 4x4 -> a 2x2 map: 2 x 2 coordinates into
  // Linear(4 -> 5).
  ImpalaCnn cnn(std::vector<int64_t>{2}, 4, 4, 5, ImageHead::kSpatialSoftmax);
  EXPECT_DOUBLE_EQ(cnn->ForwardFlops(),
                   2.0 * (3 * 2 * 9 * 16 + 4 * 2 * 2 * 9 * 4 + 4 * 5));
  EXPECT_EQ(cnn->forward(torch::rand({3, 3, 4, 4})).sizes(),
            (at::IntArrayRef{3, 5}));
  // Its input to the Linear: a uniform map (all-zero weights) sits at the
  // centre, (0, 0).
  ImpalaCnn flat_map(std::vector<int64_t>{2}, 8, 8, 2,
                     ImageHead::kSpatialSoftmax);
  {
    torch::NoGradGuard no_grad;
    for (auto& p : flat_map->parameters()) p.zero_();
    auto linear = flat_map->named_modules()["output"]->as<torch::nn::Linear>();
    linear->weight.copy_(
        torch::tensor({{1.0f, 0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f, 0.0f}}));
    linear->bias.fill_(0.5f);
  }
  // relu(x_0 + 0.5) and relu(y_0 + 0.5) of channel 0: 0.5 at the centre.
  const torch::Tensor out = flat_map->forward(torch::rand({1, 3, 8, 8}));
  EXPECT_NEAR(out[0][0].item<float>(), 0.5f, 1e-6);
  EXPECT_NEAR(out[0][1].item<float>(), 0.5f, 1e-6);
  EXPECT_NE(NetworkConfig{}.image_head, ImageHead::kSpatialSoftmax);
}

TEST(CopyParameters, MakesTheTargetComputeTheSame) {
  torch::manual_seed(1);
  CriticNet online(4, 2, Tiny());
  CriticNet target(4, 2, Tiny());
  const torch::Tensor features = torch::randn({5, 4});
  const torch::Tensor action = torch::randn({5, 2});
  EXPECT_FALSE(torch::equal(online->forward(features, action),
                            target->forward(features, action)));
  CopyParameters(*online, *target);
  EXPECT_TRUE(torch::equal(online->forward(features, action),
                           target->forward(features, action)));
}

}  // namespace
}  // namespace oril_learning
