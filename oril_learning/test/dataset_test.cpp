#include "oril_learning/core/data/dataset.h"

#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "test_data.h"

namespace oril_learning {
namespace {

using testing::ActionNames;
using testing::CountingDataset;

bool Mentions(const std::exception& error, const std::string& what) {
  return std::string(error.what()).find(what) != std::string::npos;
}

ObservationSpec ImageSpec() {
  ObservationSpec spec;
  spec.vector_keys = {{"proprio", 2}, {"object_poses", 3}};
  spec.image_key = "camera";
  spec.image_height = 2;
  spec.image_width = 3;
  return spec;
}

StepObservation ImageStep(float value) {
  StepObservation observation;
  observation.vectors["object_poses"] = {value, value + 1, value + 2};
  observation.vectors["proprio"] = {-value, -value - 1};
  observation.image.assign(2 * 3 * 3, static_cast<uint8_t>(value));
  return observation;
}

TEST(DatasetBuilder, ConcatenatesEntriesInSpecOrder) {
  DatasetBuilder builder(ImageSpec(), ActionNames(2));
  builder.BeginEpisode("e0", EpisodeLabel::kDemonstration);
  builder.AddStep(ImageStep(1), {0.5f, -0.5f});
  builder.AddStep(ImageStep(2), {1.5f, -1.5f});
  builder.EndEpisode();
  const Dataset dataset = builder.Build();
  ASSERT_EQ(dataset.num_steps(), 2);
  EXPECT_TRUE(at::equal(dataset.state()[1],
                        at::tensor({-2.0f, -3.0f, 2.0f, 3.0f, 4.0f})));
  EXPECT_EQ(dataset.image().scalar_type(), at::kByte);
  EXPECT_EQ(dataset.image()[1][1][2][0].item<int>(), 2);
  EXPECT_FALSE(dataset.has_rewards());
  const TransitionBatch batch = dataset.Transitions(at::tensor({0L}));
  EXPECT_TRUE(
      at::equal(batch.next_observation.state, dataset.state()[1].view({1, 5})));
  EXPECT_EQ(batch.action[0][1].item<float>(), -0.5f);
  EXPECT_EQ(batch.is_expert[0].item<float>(), 1.0f);
}

TEST(DatasetBuilder, RejectsWrongSizesNamingTheEntry) {
  DatasetBuilder builder(ImageSpec(), ActionNames(2));
  builder.BeginEpisode("bag_7", EpisodeLabel::kUnlabeled);
  try {
    builder.AddStep(ImageStep(1), {0.5f});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "bag_7")) << error.what();
    EXPECT_TRUE(Mentions(error, "action has 1 entries, expected 2"))
        << error.what();
  }
  StepObservation short_poses = ImageStep(1);
  short_poses.vectors["object_poses"].pop_back();
  try {
    builder.AddStep(short_poses, {0.5f, 0.5f});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "object_poses")) << error.what();
  }
  StepObservation no_image = ImageStep(1);
  no_image.image.clear();
  EXPECT_THROW(builder.AddStep(no_image, {0.5f, 0.5f}), std::invalid_argument);
  StepObservation extra = ImageStep(1);
  extra.vectors["unknown"] = {1.0f};
  EXPECT_THROW(builder.AddStep(extra, {0.5f, 0.5f}), std::invalid_argument);
}

TEST(DatasetBuilder, RejectsNaNNamingEpisodeAndStep) {
  DatasetBuilder builder(ImageSpec(), ActionNames(2));
  builder.BeginEpisode("bag_3", EpisodeLabel::kUnlabeled);
  builder.AddStep(ImageStep(1), {0.5f, 0.5f});
  StepObservation bad = ImageStep(2);
  bad.vectors["proprio"][1] = std::numeric_limits<float>::quiet_NaN();
  builder.AddStep(bad, {0.5f, 0.5f});
  builder.EndEpisode();
  try {
    builder.Build();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "episode 'bag_3' step 1")) << error.what();
  }
}

TEST(DatasetBuilder, RewardsForAllStepsOrNone) {
  ObservationSpec spec;
  spec.vector_keys = {{"x", 1}};
  DatasetBuilder builder(spec, ActionNames(1));
  builder.BeginEpisode("e", EpisodeLabel::kUnlabeled);
  builder.AddStep({{{"x", {1.0f}}}, {}}, {0.0f}, 1.0f);
  builder.AddStep({{{"x", {1.0f}}}, {}}, {0.0f});
  builder.EndEpisode();
  EXPECT_THROW(builder.Build(), std::invalid_argument);
  EXPECT_TRUE(CountingDataset(1, 1, 3, true).has_rewards());
}

TEST(Dataset, WrapsExternalImageMemoryWithoutCopy) {
  // A converter may hand in a memory-mapped cache: the dataset must use it
  // in place.
  constexpr int64_t kSteps = 4;
  std::vector<uint8_t> external(kSteps * 2 * 3 * 3, 7);
  const at::Tensor image =
      at::from_blob(external.data(), {kSteps, 2, 3, 3}, at::kByte);
  ObservationSpec spec = ImageSpec();
  const Dataset dataset(
      spec, ActionNames(1), {{"e", EpisodeLabel::kUnlabeled, 0, kSteps}},
      at::zeros({kSteps, 5}), image, at::zeros({kSteps, 1}), at::Tensor());
  EXPECT_EQ(dataset.image().data_ptr<uint8_t>(), external.data());
  external[2 * 3 * 3] = 9;  // step 1, pixel 0
  EXPECT_EQ(
      dataset.Observations(at::tensor({1L})).image[0][0][0][0].item<int>(), 9);
}

TEST(Dataset, RejectsInconsistentTensors) {
  ObservationSpec spec;
  spec.vector_keys = {{"x", 2}};
  EXPECT_THROW(
      Dataset(spec, ActionNames(1), {{"e", EpisodeLabel::kUnlabeled, 0, 3}},
              at::zeros({3, 3}), at::Tensor(), at::zeros({3, 1}), at::Tensor()),
      std::invalid_argument);
  EXPECT_THROW(
      Dataset(spec, ActionNames(1), {{"e", EpisodeLabel::kUnlabeled, 0, 2}},
              at::zeros({3, 2}), at::Tensor(), at::zeros({3, 1}), at::Tensor()),
      std::invalid_argument);
  at::Tensor nan_actions = at::zeros({3, 1});
  nan_actions[2][0] = std::nan("");
  EXPECT_THROW(
      Dataset(spec, ActionNames(1), {{"e", EpisodeLabel::kUnlabeled, 0, 3}},
              at::zeros({3, 2}), at::Tensor(), nan_actions, at::Tensor()),
      std::invalid_argument);
}

TEST(Normalization, MeanAndStdPerDimensionWithFloor) {
  const Dataset dataset = CountingDataset(1, 1, 4);
  const Normalization stats = Normalization::Compute(dataset);
  // id: 0,0,0,0,1,1,1,1 -> mean 0.5, std 0.5; time 0..3 twice -> 1.5,
  // sqrt(1.25).
  EXPECT_NEAR(stats.state_mean[0].item<float>(), 0.5, 1e-6);
  EXPECT_NEAR(stats.state_std[0].item<float>(), 0.5, 1e-6);
  EXPECT_NEAR(stats.state_std[1].item<float>(), std::sqrt(1.25), 1e-6);
  const at::Tensor normalised = stats.NormalizeState(dataset.state());
  EXPECT_NEAR(normalised.mean().item<float>(), 0.0, 1e-6);
  const at::Tensor action = at::tensor({2.0f}).view({1, 1});
  EXPECT_TRUE(at::allclose(
      stats.DenormalizeAction(stats.NormalizeAction(action)), action));
  const Dataset constant = CountingDataset(1, 0, 1);
  EXPECT_NEAR(Normalization::Compute(constant).state_std[1].item<float>(),
              Normalization::kMinStd, 1e-9);
}

TEST(SplitUnlabeled, SeededHalvesByEpisode) {
  const Dataset dataset = CountingDataset(2, 7, 3);
  const UnlabeledSplit split = SplitUnlabeled(dataset, 11);
  EXPECT_EQ(split.first.size(), 4u);
  EXPECT_EQ(split.second.size(), 3u);
  std::set<int64_t> all(split.first.begin(), split.first.end());
  all.insert(split.second.begin(), split.second.end());
  EXPECT_EQ(all, (std::set<int64_t>{2, 3, 4, 5, 6, 7, 8}));
  const UnlabeledSplit again = SplitUnlabeled(dataset, 11);
  EXPECT_EQ(split.first, again.first);
  bool differs = false;
  for (uint64_t seed = 0; seed < 5; ++seed) {
    differs |= SplitUnlabeled(dataset, seed).first != split.first;
  }
  EXPECT_TRUE(differs);
}

TEST(MakePools, TransitionsHaveSuccessorsAndEarlySetsAreEarly) {
  const Dataset dataset = CountingDataset(1, 2, 12);
  UnlabeledSplit split;
  split.first = {1};
  split.second = {2};
  const TransitionPools pools = MakePools(dataset, split, 10);
  EXPECT_EQ(pools.expert.numel(), 11);
  EXPECT_EQ(pools.unlabeled.numel(), 22);
  EXPECT_EQ(pools.unlabeled_1.numel(), 11);
  EXPECT_EQ(pools.all.numel(), 33);
  // No transition starts at an episode's last step.
  EXPECT_FALSE(pools.all.eq(11).any().item<bool>());
  EXPECT_EQ(pools.early_expert.numel(), 10);
  EXPECT_EQ(pools.early_expert.max().item<int64_t>(), 9);
  EXPECT_EQ(pools.early_unlabeled_1.min().item<int64_t>(), 12);
  EXPECT_EQ(pools.early_unlabeled_1.max().item<int64_t>(), 21);
}

TEST(NStepWindows, CutAtTheEpisodesLastStateAndBootstrapFromIt) {
  // Two episodes of 4 steps: steps 0..3 and 4..7.
  const Dataset dataset = CountingDataset(1, 1, 4);
  const NStepWindow window =
      dataset.NStepWindows(at::tensor({0, 2, 4}, at::kLong), 3);
  auto values = [](const at::Tensor& tensor) {
    const at::Tensor flat = tensor.contiguous().to(at::kLong).view({-1});
    return std::vector<int64_t>(flat.data_ptr<int64_t>(),
                                flat.data_ptr<int64_t>() + flat.numel());
  };
  // From 0: all 3 transitions; from 2: one (state 3 ends the episode); from
  // 4: the full window inside the second episode.
  EXPECT_EQ(values(window.length), (std::vector<int64_t>{3, 1, 3}));
  EXPECT_EQ(values(window.bootstrap), (std::vector<int64_t>{3, 3, 7}));
  EXPECT_EQ(values(window.transitions),
            (std::vector<int64_t>{0, 1, 2, 2, 2, 2, 4, 5, 6}));
  EXPECT_EQ(values(window.valid),
            (std::vector<int64_t>{1, 1, 1, 1, 0, 0, 1, 1, 1}));
  // n = 1 is the one-step transition.
  const NStepWindow one = dataset.NStepWindows(at::tensor({1}, at::kLong), 1);
  EXPECT_EQ(values(one.bootstrap), (std::vector<int64_t>{2}));
  // A window never starts at an episode's last state, nor has n < 1.
  EXPECT_THROW(dataset.NStepWindows(at::tensor({3}, at::kLong), 2),
               std::invalid_argument);
  EXPECT_THROW(dataset.NStepWindows(at::tensor({0}, at::kLong), 0),
               std::invalid_argument);
}

TEST(Sampler, DrawsFromItsPoolOnlyAndRejectsEmpty) {
  const at::Tensor pool = at::tensor({3L, 5L, 8L});
  Sampler sampler(pool, "B_E");
  at::Generator generator = at::detail::createCPUGenerator(1);
  const at::Tensor draws = sampler.Sample(300, generator);
  EXPECT_TRUE(at::isin(draws, pool).all().item<bool>());
  EXPECT_TRUE(at::isin(pool, draws).all().item<bool>());
  try {
    Sampler empty(at::zeros({0}, at::kLong), "B_E");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Mentions(error, "B_E")) << error.what();
  }
}

}  // namespace
}  // namespace oril_learning
