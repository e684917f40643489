#include "oril_learning/core/networks/losses.h"

#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace oril_learning {
namespace {

constexpr double kTolerance = 1e-5;

std::vector<float> ToVector(const at::Tensor& tensor) {
  const at::Tensor flat = tensor.contiguous().to(at::kFloat).view({-1});
  return std::vector<float>(flat.data_ptr<float>(),
                            flat.data_ptr<float>() + flat.numel());
}

void ExpectNear(const at::Tensor& actual, const std::vector<float>& expected) {
  const std::vector<float> values = ToVector(actual);
  ASSERT_EQ(values.size(), expected.size());
  for (size_t i = 0; i < values.size(); ++i) {
    EXPECT_NEAR(values[i], expected[i], kTolerance) << "entry " << i;
  }
}

TEST(CategoricalSupport, EvenlySpacedOverTheBounds) {
  ExpectNear(CategoricalSupport(5, 0.0, 100.0), {0, 25, 50, 75, 100});
  EXPECT_THROW(CategoricalSupport(1, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(CategoricalSupport(5, 1.0, 1.0), std::invalid_argument);
}

TEST(NStepTargetValues, DiscountedRewardsThenTheBootstrapPerAtom) {
  // Row 0: k = 3 of n = 3; row 1: k = 1, its other rewards ignored.
  const at::Tensor rewards =
      at::tensor({1.0f, 1.0f, 1.0f, 1.0f, 5.0f, 5.0f}).view({2, 3});
  const at::Tensor valid =
      at::tensor({1.0f, 1.0f, 1.0f, 1.0f, 0.0f, 0.0f}).view({2, 3});
  const at::Tensor length = at::tensor({3, 1}, at::kLong);
  const at::Tensor support = at::tensor({0.0f, 10.0f});
  // 1 + 0.5 + 0.25 + 0.125 z and 1 + 0.5 z.
  ExpectNear(NStepTargetValues(rewards, valid, length, 0.5, support),
             {1.75f, 3.0f, 1.0f, 6.0f});
}

TEST(ProjectCategorical, SplitsMassBetweenNeighboursAndClipsOutside) {
  const at::Tensor support = CategoricalSupport(5, 0.0, 4.0);
  // 0.0 sits on the lower bound, 2.5 between atoms 2 and 3, 5.0 above the
  // support (goes to the upper atom), -1.0 below it (lower atom).
  const at::Tensor targets = at::tensor({0.0f, 2.5f, 5.0f, -1.0f}).view({1, 4});
  const at::Tensor probs = at::tensor({0.1f, 0.2f, 0.3f, 0.4f}).view({1, 4});
  ExpectNear(ProjectCategorical(targets, probs, support),
             {0.5f, 0.0f, 0.1f, 0.1f, 0.3f});
}

TEST(ProjectCategorical, UnevenSplitAndUpperBoundAtom) {
  const at::Tensor support = CategoricalSupport(5, 0.0, 4.0);
  const at::Tensor targets = at::tensor({1.25f, 4.0f}).view({1, 2});
  const at::Tensor probs = at::tensor({0.6f, 0.4f}).view({1, 2});
  ExpectNear(ProjectCategorical(targets, probs, support),
             {0.0f, 0.45f, 0.15f, 0.0f, 0.4f});
}

TEST(ProjectCategorical, TdTargetOnWideSupportKeepsMassAndMean) {
  // r + gamma z on [0, 100] with 51 atoms (spacing 2): the projection keeps
  // total mass and, away from the bounds, the expected value.
  const at::Tensor support = CategoricalSupport(51, 0.0, 100.0);
  const at::Tensor probs =
      at::softmax(at::linspace(-2.0, 2.0, 51), 0).view({1, 51}).to(at::kFloat);
  const double reward = 0.7;
  const double discount = 0.9;
  const at::Tensor targets = reward + discount * support.view({1, 51});
  const at::Tensor projected = ProjectCategorical(targets, probs, support);
  EXPECT_NEAR(projected.sum().item<double>(), 1.0, kTolerance);
  const double expected_mean =
      reward + discount * (probs * support).sum().item<double>();
  EXPECT_NEAR((projected * support).sum().item<double>(), expected_mean, 1e-4);
  // A single atom at 3.0 lands half on z=2, half on z=4.
  ExpectNear(ProjectCategorical(at::tensor({3.0f}).view({1, 1}),
                                at::ones({1, 1}), support)
                 .narrow(1, 0, 4),
             {0.0f, 0.5f, 0.5f, 0.0f});
}

TEST(ProjectCategorical, EqualsTheHatFunctionDefinition) {
  // The projection's definition, O(B N M): mass p at t gives atom j
  // p max(0, 1 - |clip(t) - z_j| / dz). Random targets inside, on and
  // outside the support, a NaN-free batch of 8 rows.
  at::manual_seed(3);
  const at::Tensor support = CategoricalSupport(51, 0.0, 100.0);
  const at::Tensor targets = at::rand({8, 51}) * 140.0 - 20.0;
  at::Tensor on_atoms = targets.narrow(1, 0, 5);
  on_atoms.copy_(support.narrow(0, 20, 5).expand({8, 5}));
  const at::Tensor probs = at::softmax(at::randn({8, 51}), -1);
  const at::Tensor clipped = targets.clamp(0.0, 100.0).unsqueeze(-1);
  const at::Tensor definition =
      (probs.unsqueeze(-1) *
       (1.0 - (clipped - support).abs() / 2.0).clamp_min(0.0))
          .sum(-2);
  EXPECT_TRUE(at::allclose(ProjectCategorical(targets, probs, support),
                           definition, 1e-5, 1e-6));
}

TEST(ProjectCategorical, ANanTargetGivesNanMassNotACrash) {
  const at::Tensor support = CategoricalSupport(5, 0.0, 4.0);
  const at::Tensor targets = at::tensor({NAN, 1.0f}).view({1, 2});
  const at::Tensor probs = at::tensor({0.5f, 0.5f}).view({1, 2});
  EXPECT_TRUE(
      ProjectCategorical(targets, probs, support).isnan().any().item<bool>());
}

GaussianMixture TwoComponents() {
  // Weights 0.3 / 0.7, means 0 / 2, scales 1 / 0.5, one action dimension.
  GaussianMixture mixture;
  mixture.logits = at::tensor({std::log(0.3f), std::log(0.7f)}).view({1, 2});
  mixture.means = at::tensor({0.0f, 2.0f}).view({1, 2, 1});
  mixture.scales = at::tensor({1.0f, 0.5f}).view({1, 2, 1});
  return mixture;
}

double NormalDensity(double x, double mean, double scale) {
  const double z = (x - mean) / scale;
  return std::exp(-0.5 * z * z) / (scale * std::sqrt(2.0 * M_PI));
}

TEST(GmmLogProb, MatchesClosedForm) {
  const GaussianMixture mixture = TwoComponents();
  for (double x : {-1.0, 1.0, 2.3}) {
    const double expected = std::log(0.3 * NormalDensity(x, 0.0, 1.0) +
                                     0.7 * NormalDensity(x, 2.0, 0.5));
    const at::Tensor actions = at::full({1, 1}, x, at::kFloat);
    EXPECT_NEAR(GmmLogProb(mixture, actions).item<double>(), expected, 1e-5)
        << "x = " << x;
  }
}

TEST(GmmLogProb, DiagonalDimensionsMultiply) {
  GaussianMixture mixture;
  mixture.logits = at::zeros({1, 1});
  mixture.means = at::tensor({1.0f, -1.0f}).view({1, 1, 2});
  mixture.scales = at::tensor({0.5f, 2.0f}).view({1, 1, 2});
  const at::Tensor action = at::tensor({0.5f, 0.0f}).view({1, 2});
  const double expected =
      std::log(NormalDensity(0.5, 1.0, 0.5) * NormalDensity(0.0, -1.0, 2.0));
  EXPECT_NEAR(GmmLogProb(mixture, action).item<double>(), expected, 1e-5);
}

TEST(GmmSample, MomentsMatchClosedForm) {
  const GaussianMixture mixture = TwoComponents();
  constexpr int64_t kDraws = 200000;
  at::Generator generator = at::detail::createCPUGenerator(7);
  const at::Tensor draws = GmmSample(mixture, kDraws, generator);
  ASSERT_EQ(draws.sizes(), (at::IntArrayRef{kDraws, 1, 1}));
  // Mean 0.3 * 0 + 0.7 * 2; variance sum w (s^2 + mu^2) - mean^2.
  const double mean = 1.4;
  const double variance = 0.3 * 1.0 + 0.7 * (0.25 + 4.0) - mean * mean;
  EXPECT_NEAR(draws.mean().item<double>(), mean, 0.01);
  EXPECT_NEAR(draws.var().item<double>(), variance, 0.02);
  // Share of draws near the narrow component's mean vs closed form.
  const double share =
      (draws - 2.0).abs().lt(0.5).to(at::kDouble).mean().item<double>();
  const double expected_share =
      0.3 * (std::erf(2.5 / std::sqrt(2.0)) - std::erf(1.5 / std::sqrt(2.0))) /
          2.0 +
      0.7 * std::erf(1.0 / std::sqrt(2.0));
  EXPECT_NEAR(share, expected_share, 0.01);
}

TEST(GmmSample, SameSeedSameDraws) {
  const GaussianMixture mixture = TwoComponents();
  at::Generator first = at::detail::createCPUGenerator(3);
  at::Generator second = at::detail::createCPUGenerator(3);
  EXPECT_TRUE(
      at::equal(GmmSample(mixture, 16, first), GmmSample(mixture, 16, second)));
}

TEST(GmmMode, MeanOfMostLikelyComponent) {
  ExpectNear(GmmMode(TwoComponents()), {2.0f});
}

TEST(GmmMean, WeightsTheComponentMeans) {
  ExpectNear(GmmMean(TwoComponents()), {0.3f * 0.0f + 0.7f * 2.0f});
}

TEST(GmmNllWeights, ResponsibilityWeightedVarianceToThePowerBeta) {
  const GaussianMixture mixture = TwoComponents();
  const at::Tensor x = at::full({1, 1}, 1.0, at::kFloat);
  ExpectNear(GmmNllWeights(mixture, x, 0.0), {1.0f});
  // Responsibilities at x = 1 from the closed-form densities.
  const double p0 = 0.3 * NormalDensity(1.0, 0.0, 1.0);
  const double p1 = 0.7 * NormalDensity(1.0, 2.0, 0.5);
  const double variance = (p0 * 1.0 + p1 * 0.25) / (p0 + p1);
  ExpectNear(GmmNllWeights(mixture, x, 1.0), {static_cast<float>(variance)});
  ExpectNear(GmmNllWeights(mixture, x, 0.5),
             {static_cast<float>(std::sqrt(variance))});
  // A weight, not a loss term: no gradient flows through it.
  GaussianMixture trainable = mixture;
  trainable.scales = mixture.scales.clone().requires_grad_(true);
  EXPECT_FALSE(GmmNllWeights(trainable, x, 1.0).requires_grad());
}

TEST(ClassifierLoss, MatchesHandComputed) {
  // R = 0.5 on the positive, R = 0.75 on the negative: ln 2 + ln 4.
  const at::Tensor loss =
      ClassifierLoss(at::zeros({1}), at::full({1}, std::log(3.0)));
  EXPECT_NEAR(loss.item<double>(), std::log(2.0) + std::log(4.0), kTolerance);
}

TEST(PuLoss, MatchesHandComputed) {
  // eta 0.5, R_E = 0.5, R_U = 0.75:
  // 0.5 ln 2 + (ln 4 - 0.5 ln 2) = 2 ln 2.
  const at::Tensor expert = at::zeros({1});
  const at::Tensor unlabeled = at::full({1}, std::log(3.0));
  EXPECT_NEAR(PuLoss(expert, unlabeled, 0.5, false).item<double>(),
              2.0 * std::log(2.0), kTolerance);
  EXPECT_NEAR(PuLoss(expert, unlabeled, 0.5, true).item<double>(),
              2.0 * std::log(2.0), kTolerance);
}

TEST(PuLoss, NonNegativeClampsTheNegativeRisk) {
  // R_U = sigmoid(-3): E_U[-log(1-R)] = ln(1 + e^-3) < 0.5 ln 2, so the
  // unclamped negative risk is below 0.
  at::Tensor expert = at::zeros({1});
  expert.set_requires_grad(true);
  const at::Tensor unlabeled = at::full({1}, -3.0);
  const double negative_risk = std::log1p(std::exp(-3.0)) - 0.5 * std::log(2.0);
  ASSERT_LT(negative_risk, 0.0);
  EXPECT_NEAR(PuLoss(expert, unlabeled, 0.5, false).item<double>(),
              0.5 * std::log(2.0) + negative_risk, kTolerance);
  const at::Tensor clamped = PuLoss(expert, unlabeled, 0.5, true);
  EXPECT_NEAR(clamped.item<double>(), 0.5 * std::log(2.0), kTolerance);
  // With the clamp only the positive risk drives the expert logit up.
  clamped.backward();
  EXPECT_LT(expert.grad().item<double>(), 0.0);
  EXPECT_THROW(PuLoss(expert, unlabeled, 1.5, false), std::invalid_argument);
}

TEST(PuLoss, SigmoidSurrogateMatchesHandComputed) {
  // eta 0.5, R_E = 0.5, R_U = 0.75: 0.5 (1 - 0.5) + (0.75 - 0.5 0.5).
  const at::Tensor expert = at::zeros({1});
  const at::Tensor unlabeled = at::full({1}, std::log(3.0));
  EXPECT_NEAR(PuLoss(expert, unlabeled, 0.5, true, PuSurrogate::kSigmoid)
                  .item<double>(),
              0.75, kTolerance);
  // bounded_negative: 0.5 ln 2 + (0.75 - 0.5 0.5).
  EXPECT_NEAR(
      PuLoss(expert, unlabeled, 0.5, true, PuSurrogate::kBoundedNegative)
          .item<double>(),
      0.5 * std::log(2.0) + 0.5, kTolerance);
}

// Why the sigmoid surrogate: with the log loss, experts rated near 1 make
// eta E_E[-log(1 - R)] so large that the clamped negative risk leaves an
// unlabeled state rated 0.9 alone (no gradient); the sigmoid loss is
// bounded (E_U[R] - eta E_E[R] >= 0.9 - 0.5 here) and still pushes it down,
// alone or as the negative class's loss beside the log loss.
TEST(PuLoss, SigmoidSurrogateKeepsPushingUnlabeledDownBesideSureExperts) {
  for (const PuSurrogate surrogate : {PuSurrogate::kLog, PuSurrogate::kSigmoid,
                                      PuSurrogate::kBoundedNegative}) {
    const at::Tensor expert = at::full({1}, 10.0);
    at::Tensor unlabeled = at::full({1}, std::log(9.0));  // R_U = 0.9
    unlabeled.set_requires_grad(true);
    PuLoss(expert, unlabeled, 0.5, true, surrogate).backward();
    const double gradient = unlabeled.grad().item<double>();
    if (surrogate == PuSurrogate::kLog) {
      EXPECT_EQ(gradient, 0.0);
    } else {
      EXPECT_GT(gradient, 0.05);  // R (1 - R) = 0.09
    }
  }
}

TEST(TrailIndicator, OnWhenEarlyExpertStatesRateHigher) {
  const at::Tensor high = at::full({4}, 2.0);
  const at::Tensor low = at::full({4}, -2.0);
  EXPECT_EQ(TrailIndicator(high, low).item<float>(), 1.0f);
  EXPECT_EQ(TrailIndicator(low, high).item<float>(), 0.0f);
  EXPECT_EQ(TrailIndicator(low, low).item<float>(), 0.0f);
}

TEST(TrailLoss, SubtractsTheEarlyLossOnlyWhenIndicated) {
  const at::Tensor expert = at::full({2}, 1.0);
  const at::Tensor unlabeled = at::full({2}, -1.0);
  const double base = ClassifierLoss(expert, unlabeled).item<double>();
  const at::Tensor early_high = at::full({2}, 0.5);
  const at::Tensor early_low = at::full({2}, 0.2);
  const double early = ClassifierLoss(early_high, early_low).item<double>();
  EXPECT_NEAR(
      TrailLoss(expert, unlabeled, early_high, early_low).item<double>(),
      base - early, kTolerance);
  EXPECT_NEAR(
      TrailLoss(expert, unlabeled, early_low, early_high).item<double>(), base,
      kTolerance);
}

TEST(CrrWeights, BinaryIsIndicatorOfPositiveAdvantage) {
  ExpectNear(CrrWeights(at::tensor({-1.0f, 0.0f, 2.0f}), WeightMode::kBinary,
                        1.0, 20.0),
             {0.0f, 0.0f, 1.0f});
}

TEST(CrrWeights, ExpIsClipped) {
  ExpectNear(CrrWeights(at::tensor({0.0f, 1.0f, 5.0f, -1.0f}), WeightMode::kExp,
                        1.0, 20.0),
             {1.0f, static_cast<float>(std::exp(1.0)), 20.0f,
              static_cast<float>(std::exp(-1.0))});
  ExpectNear(CrrWeights(at::tensor({2.0f}), WeightMode::kExp, 2.0, 20.0),
             {static_cast<float>(std::exp(1.0))});
  EXPECT_THROW(CrrWeights(at::zeros({1}), WeightMode::kExp, 0.0, 20.0),
               std::invalid_argument);
}

TEST(IsTargetUpdateStep, EveryPeriodUpdates) {
  EXPECT_FALSE(IsTargetUpdateStep(1, 100));
  EXPECT_FALSE(IsTargetUpdateStep(99, 100));
  EXPECT_TRUE(IsTargetUpdateStep(100, 100));
  EXPECT_FALSE(IsTargetUpdateStep(101, 100));
  EXPECT_TRUE(IsTargetUpdateStep(200, 100));
  EXPECT_TRUE(IsTargetUpdateStep(1, 1));
  EXPECT_THROW(IsTargetUpdateStep(1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace oril_learning
