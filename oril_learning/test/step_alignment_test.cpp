#include "oril_learning/core/data/step_alignment.h"

#include <gtest/gtest.h>

namespace oril_learning {
namespace {

const std::vector<int64_t> kStamps = {100, 200, 300};

TEST(LatestAtOrBefore, ExactStampMatches) {
  EXPECT_EQ(LatestAtOrBefore(kStamps, 200, 0), 1);
}

TEST(LatestAtOrBefore, TakesTheLatestEarlierStampWithinTolerance) {
  EXPECT_EQ(LatestAtOrBefore(kStamps, 250, 50), 1);
  EXPECT_EQ(LatestAtOrBefore(kStamps, 1000, 700), 2);
}

TEST(LatestAtOrBefore, NeverTakesALaterStamp) {
  EXPECT_EQ(LatestAtOrBefore(kStamps, 99, 1000), -1);
}

TEST(LatestAtOrBefore, OutsideToleranceIsMissing) {
  EXPECT_EQ(LatestAtOrBefore(kStamps, 251, 50), -1);
  EXPECT_EQ(LatestAtOrBefore({}, 5, 5), -1);
}

TEST(StepTimes, OnePerCommandWithoutAPeriod) {
  const std::vector<int64_t> commands = {5, 10, 20, 30, 40};
  const auto steps = StepTimes(commands, 10, 40, 0);  // [10, 40)
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[0], std::make_pair(int64_t{10}, int64_t{1}));
  EXPECT_EQ(steps[2], std::make_pair(int64_t{30}, int64_t{3}));
}

TEST(StepTimes, RepeatedStampsAreOneStepWithTheFirstCommand) {
  // A lockstep episode's last step answered, then the policy node's
  // watchdog zeros stamped like it until the launch ends.
  const std::vector<int64_t> commands = {10, 20, 30, 30, 30};
  const auto steps = StepTimes(commands, 10, 40, 0);
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[2], std::make_pair(int64_t{30}, int64_t{2}));
}

TEST(StepTimes, AFastCommandStreamGivesStepsAtThePeriodHoldingTheLatest) {
  // Commands at 100 Hz for 1 s [ms as ns units], steps every 50.
  std::vector<int64_t> commands;
  for (int64_t t = 0; t < 1000; t += 10) commands.push_back(t);
  const auto steps = StepTimes(commands, 0, 2000, 50);
  ASSERT_EQ(steps.size(), 20u) << "0, 50, .., 950: 20 Hz, not 100";
  for (size_t k = 0; k < steps.size(); ++k) {
    EXPECT_EQ(steps[k].first, static_cast<int64_t>(50 * k));
    EXPECT_EQ(commands[static_cast<size_t>(steps[k].second)], steps[k].first)
        << "the command at the step";
  }
  // Commands slower than the steps are held; a pause longer than a period
  // leaves a step without one.
  const std::vector<int64_t> slow = {0, 30, 200};
  const auto held = StepTimes(slow, 0, 1000, 50);
  ASSERT_EQ(held.size(), 5u);  // 0, 50, 100, 150, 200
  EXPECT_EQ(held[1].second, 1) << "50 holds the command of 30";
  EXPECT_EQ(held[2].second, -1) << "100: none in (50, 100]";
  EXPECT_EQ(held[4].second, 2);
  EXPECT_TRUE(StepTimes(slow, 300, 400, 50).empty()) << "no command: no step";
}

}  // namespace
}  // namespace oril_learning
