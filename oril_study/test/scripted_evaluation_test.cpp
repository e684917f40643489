// The scripted reference through the deployed safety filter: a diagnostic
// the study relies on to rule the filter out as the reason a policy fails.
#include <gtest/gtest.h>

#include <vector>

#include "oril_study/sim_evaluation.h"

namespace oril_study {
namespace {

SimEvaluationOptions ExpertOnReach() {
  SimEvaluationOptions options;
  options.task = "reach";
  options.episodes = 3;
  options.episode_length = 120;
  ReadDeployConfig(ORIL_DEPLOY_YAML, &options);  // the deployed limits
  return options;
}

std::vector<double> Returns(const SimEvaluationOptions& options) {
  std::vector<double> returns;
  for (const auto& r : EvaluateScriptedInSim("scripted/expert", options)) {
    returns.push_back(r.episode_return);
  }
  return returns;
}

TEST(ScriptedEvaluationTest, ExpertStillSucceedsThroughTheDeployedFilter) {
  SimEvaluationOptions options = ExpertOnReach();
  ASSERT_FALSE(options.safety.max_velocity.empty()) << ORIL_DEPLOY_YAML;
  options.filter_scripted = true;
  for (const auto& r : EvaluateScriptedInSim("scripted/expert", options)) {
    EXPECT_TRUE(r.success) << "seed " << r.seed;
    EXPECT_GT(r.episode_return, 0.0) << "seed " << r.seed;
  }
}

TEST(ScriptedEvaluationTest, FilterIsAppliedOnlyWhenAsked) {
  SimEvaluationOptions options = ExpertOnReach();
  // A change limit far below the expert's own changes must show in the
  // returns when the filter is on, and be ignored when it is off.
  options.safety.max_delta = 0.005;
  const std::vector<double> unfiltered = Returns(options);
  EXPECT_EQ(unfiltered, Returns(ExpertOnReach()));
  options.filter_scripted = true;
  EXPECT_NE(Returns(options), unfiltered);
}

}  // namespace
}  // namespace oril_study
