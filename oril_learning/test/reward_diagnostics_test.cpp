#include "oril_learning/core/training/reward_diagnostics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace oril_learning {
namespace {

EpisodeRewards Episode(int outcome, std::vector<float> learned,
                       std::vector<float> truth = {}, bool unlabeled = true) {
  EpisodeRewards e;
  e.unlabeled = unlabeled;
  e.outcome = outcome;
  e.learned = std::move(learned);
  e.truth = std::move(truth);
  return e;
}

TEST(RewardDiagnostics, AucRanksUnlabeledSuccessesAboveFailures) {
  // Means: successes 0.9, 0.5; failures 0.6, 0.1 -> 3 of 4 pairs won.
  const RewardDiagnostics d = ComputeRewardDiagnostics(
      {Episode(1, {0.9f}), Episode(1, {0.5f}), Episode(0, {0.6f}),
       Episode(0, {0.1f}),
       // Demonstrations and unknown outcomes are not ranked.
       Episode(1, {0.0f}, {}, /*unlabeled=*/false), Episode(-1, {1.0f})});
  EXPECT_DOUBLE_EQ(d.auc, 0.75);
  EXPECT_EQ(d.successes, 2);
  EXPECT_EQ(d.failures, 2);
}

TEST(RewardDiagnostics, TiesCountHalfAndAOneClassAucIsUndefined) {
  EXPECT_DOUBLE_EQ(
      ComputeRewardDiagnostics({Episode(1, {0.5f}), Episode(0, {0.5f})}).auc,
      0.5);
  EXPECT_TRUE(std::isnan(ComputeRewardDiagnostics({Episode(1, {0.5f})}).auc));
}

TEST(RewardDiagnostics, CorrelationWithinEpisodesSkipsConstantSeries) {
  const RewardDiagnostics d = ComputeRewardDiagnostics(
      {Episode(1, {0.1f, 0.2f, 0.9f}, {0, 0, 1}),    // rises with the truth
       Episode(0, {0.9f, 0.8f, 0.1f}, {0, 0, 1}),    // falls as much
       Episode(0, {0.3f, 0.4f, 0.5f}, {0, 0, 0})});  // truth constant
  EXPECT_EQ(d.correlated_episodes, 2);
  EXPECT_NEAR(d.within_episode_correlation, 0.0, 1e-6);
  const RewardDiagnostics rising =
      ComputeRewardDiagnostics({Episode(1, {0.1f, 0.2f, 0.9f}, {0, 0, 1})});
  EXPECT_GT(rising.within_episode_correlation, 0.9);
  EXPECT_NE(RewardDiagnosticsToJson(rising).find("\"auc_unlabeled_success_"
                                                 "vs_failure\": null"),
            std::string::npos);
}

}  // namespace
}  // namespace oril_learning
